#include <softgrains/nscd/moreau_jean.h>

#include <chrono>
#include <algorithm>
#include <cmath>

namespace softgrains
{
namespace
{
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0)
{
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
} // namespace

void RigidBodyGroup::free_velocity(double h, double /*theta*/)
{
  Scene &s = scene_;
  v_prev_  = s.v;
  const bool gravity = s.effects().gravity;
  for (unsigned i = 0; i < s.n_grains(); ++i)
    if (gravity)
      s.v[i].head<2>() += h * s.gravity; // M^-1 h m g
  for (unsigned w = 0; w < s.walls.size(); ++w)
    {
      const unsigned b = s.wall_body(w);
      const Wall    &wall = s.walls[w];
      switch (wall.mode)
        {
          case WallMode::fixed:
            s.v[b].setZero();
            break;
          case WallMode::velocity:
            s.v[b].head<2>() = wall.speed * wall.normal;
            break;
          case WallMode::force:
            s.v[b].head<2>() += h * wall.force / wall.mass * wall.normal;
            break;
        }
    }
}

void RigidBodyGroup::relation(Contact &c, bool side_a) const
{
  // Velocity of a body point x_c: v + omega k x (x_c - x_body), so the rows of H are
  // (n_x, n_y, r x n) and (t_x, t_y, r x t) with r = x_c - x_body.
  const unsigned body = side_a ? c.a : c.b;
  const double   sign = side_a ? 1. : -1.;
  const Vec2     r    = c.point - scene_.position(body);
  Vec3           hn(c.n.x(), c.n.y(), cross(r, c.n));
  Vec3           ht(c.t.x(), c.t.y(), cross(r, c.t));
  hn *= sign;
  ht *= sign;
  const Mat3 &Minv = scene_.inv_mass[body];
  if (side_a)
    {
      c.hn_a = hn, c.ht_a = ht, c.gn_a = Minv * hn, c.gt_a = Minv * ht;
    }
  else
    {
      c.hn_b = hn, c.ht_b = ht, c.gn_b = Minv * hn, c.gt_b = Minv * ht;
    }
}

void RigidBodyGroup::update_positions(double h, double theta)
{
  Scene &s = scene_;
  for (unsigned b = 0; b < s.n_bodies(); ++b)
    s.q[b] += h * ((1. - theta) * v_prev_[b] + theta * s.v[b]);
}

MoreauJean::MoreauJean(Scene &scene, const TimeSettings &time, const NlgsSettings &nlgs)
  : scene_(scene), time_(time), nlgs_(nlgs), effects_(scene.effects()), rigid_(scene),
    detector_(time.alert)
{
  if (!(time.h > 0.) || time.theta < 0.5 || time.theta > 1.)
    throw InputError("time step must be > 0 and theta in [0.5, 1]");
}

void MoreauJean::build_relations()
{
  const double h = time_.h, theta = time_.theta;
  const std::vector<Vec3> &vn = rigid_.previous_velocity();
  for (Contact &c : contacts_)
    {
      rigid_.relation(c, true);
      rigid_.relation(c, false);
      c.w_nn = c.hn_a.dot(c.gn_a) + c.hn_b.dot(c.gn_b);
      c.w_nt = c.hn_a.dot(c.gt_a) + c.hn_b.dot(c.gt_b);
      c.w_tt = c.ht_a.dot(c.gt_a) + c.ht_b.dot(c.gt_b);
      const double un_prev = c.hn_a.dot(vn[c.a]) + c.hn_b.dot(vn[c.b]);
      // With theta < 1 a contact predicted closed (g~ <= 0) gets the plain velocity Signorini
      // condition u_n >= 0 (perfectly inelastic impact, Moreau 1988): a negative g~ there comes
      // from the approach velocity, and removing it would push the grains apart with
      // e = (1 - theta)/theta (a spurious restitution). With theta = 1, g~ = g_n and a
      // negative value is a penetration left by the solver tolerance: it is removed.
      const double g_pred = c.gap + h * (1. - theta) * un_prev;
      c.gap_term = (g_pred > 0. || theta == 1. ? g_pred : 0.) / (h * theta);
    }
}

void MoreauJean::warm_start()
{
  // Both lists are sorted by key: merge, and take the previous step's impulses.
  auto p = previous_.begin();
  for (Contact &c : contacts_)
    {
      while (p != previous_.end() && p->key() < c.key())
        ++p;
      if (p != previous_.end() && p->key() == c.key())
        {
          c.rn = p->rn;
          c.rt = effects_.friction ? p->rt : 0.;
          std::vector<Vec3> &v = scene_.v;
          v[c.a] += c.gn_a * c.rn + c.gt_a * c.rt;
          v[c.b] += c.gn_b * c.rn + c.gt_b * c.rt;
        }
    }
}

NlgsReport MoreauJean::step()
{
  const auto t0 = Clock::now();
  rigid_.free_velocity(time_.h, time_.theta);

  const auto t1 = Clock::now();
  previous_.swap(contacts_);
  detector_.detect(scene_, contacts_);
  timings_.detection += seconds_since(t1);

  build_relations();
  warm_start();

  const auto       t2  = Clock::now();
  const NlgsReport rep = nlgs_.solve(contacts_, scene_.v, effects_.friction);
  timings_.nlgs += seconds_since(t2);
  total_sweeps_ += rep.sweeps;
  total_updates_ += std::uint64_t(rep.sweeps) * contacts_.size();
  if (!rep.converged)
    ++capped_;

  rigid_.update_positions(time_.h, time_.theta);
  t_ += time_.h;
  ++n_steps_;
  timings_.total += seconds_since(t0);
  return rep;
}
} // namespace softgrains
