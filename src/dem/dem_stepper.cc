#include <softgrains/core/parallel.h>
#include <softgrains/dem/contact_loop.h>
#include <softgrains/dem/dem_stepper.h>
#include <softgrains/io/binary_stream.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <utility>

namespace softgrains
{
namespace
{
/// Bodies per chunk of the force split: small enough to balance a few thousand bodies over a
/// dozen processes, large enough that the per-chunk sums cost nothing.
constexpr unsigned chunk_size = 32;

/// 10 bits of each of u's coordinates in [0, 1), interleaved (a Morton code).
std::uint32_t morton(const Vec3 &u)
{
  std::uint32_t code = 0;
  unsigned      c[3];
  for (int k = 0; k < 3; ++k)
    c[k] = static_cast<unsigned>(std::clamp(u[k], 0., 1.) * 1023.);
  for (int bit = 9; bit >= 0; --bit)
    for (int k = 0; k < 3; ++k)
      code = (code << 1) | ((c[k] >> bit) & 1u);
  return code;
}
} // namespace

DemStepper::DemStepper(Particles &particles, Domain &domain, Walls &walls, const ContactLaws &laws, const DemSettings &s)
  : p_(particles), d_(domain), w_(walls), laws_(&laws), s_(s)
{
  if (!(s_.dt > 0.) || !(s_.skin > 0.))
    throw std::invalid_argument("DemStepper: the time step and the skin must be > 0");
  force_.assign(p_.n_bodies(), Vec3::Zero());
  torque_.assign(p_.n_bodies(), Vec3::Zero());
  wall_xi_.assign(w_.size(), std::vector<Vec3>(p_.n_spheres(), Vec3::Zero()));
  w_.force.assign(w_.size(), Vec3::Zero());
  if (!p_.all_single_spheres())
    {
      L_world_.resize(p_.n_bodies());
      for (unsigned b = 0; b < p_.n_bodies(); ++b)
        L_world_[b] = p_.world_inertia(b) * p_.omega[b];
    }
  partition();
  rebuild();
  compute_forces(false);
}

void DemStepper::partition(std::vector<unsigned> order)
{
  // Chunks of neighbours: the bodies in the Morton order of their positions in the box (a
  // bounded axis: the bodies' extent along it), cut into runs of chunk_size. The chunks depend on
  // the scene only, not on the process count.
  const unsigned nb = p_.n_bodies();
  if (order.empty())
    {
      Vec3 lo = d_.lo, len = d_.L;
      if (nb > 0)
        for (int k = 0; k < 3; ++k)
          if (!d_.periodic[k])
            {
              double a = p_.x[0][k], b = a;
              for (const Vec3 &x : p_.x)
                a = std::min(a, x[k]), b = std::max(b, x[k]);
              lo[k]  = a;
              len[k] = b > a ? b - a : 1.;
            }
      std::vector<std::pair<std::uint32_t, unsigned>> key(nb);
      for (unsigned b = 0; b < nb; ++b)
        key[b] = {morton((d_.wrap(p_.x[b]) - lo).cwiseQuotient(len)), b};
      std::sort(key.begin(), key.end());
      for (const auto &k : key)
        order.push_back(k.second);
    }
  const unsigned nc = (nb + chunk_size - 1) / chunk_size;
  chunk_bodies_     = std::move(order);
  chunk_of_.resize(nb);
  chunk_start_.resize(nc + 1);
  for (unsigned k = 0; k < nb; ++k)
    chunk_of_[chunk_bodies_[k]] = k / chunk_size;
  for (unsigned c = 0; c <= nc; ++c)
    chunk_start_[c] = std::min(nb, c * chunk_size);
  // Process r owns the chunks [rank_begin_[r], rank_begin_[r + 1]) (parallel::owner's blocks).
  const unsigned np = parallel::size();
  rank_begin_.assign(np + 1, nc);
  for (unsigned c = nc; c-- > 0;)
    rank_begin_[parallel::owner(c, nc)] = c;
  for (unsigned r = np; r-- > 0;)
    rank_begin_[r] = std::min(rank_begin_[r], rank_begin_[r + 1]);
  my_begin_ = rank_begin_[parallel::rank()];
  my_end_   = rank_begin_[parallel::rank() + 1];
  chunk_owner_.resize(nc);
  for (unsigned r = 0; r < np; ++r)
    std::fill(chunk_owner_.begin() + rank_begin_[r], chunk_owner_.begin() + rank_begin_[r + 1], r);
  mine_.assign(nb, 0);
  for (unsigned k = chunk_start_[my_begin_]; k < chunk_start_[my_end_]; ++k)
    mine_[chunk_bodies_[k]] = 1;
  chunk_virial_.assign(nc, Mat3::Zero());
  chunk_wall_.assign(std::size_t(nc) * w_.size(), Vec3::Zero());
  counts_.assign(np, 0);
}

void DemStepper::save_state(BinaryOut &out) const
{
  const NeighbourList &list = pairs(); // with every process's histories
  out.put(p_.n_bodies()), out.put(p_.n_spheres()), out.put(w_.size());
  out.put(p_.x), out.put(p_.v), out.put(p_.omega), out.put(p_.sphere_x);
  out.put(std::uint64_t(p_.q.size()));
  for (const Quat &q : p_.q)
    out.put(Eigen::Vector4d(q.coeffs()));
  out.put(d_.lo), out.put(d_.L), out.put(d_.rate);
  for (const PlaneWall &w : w_.planes)
    out.put(w.point), out.put(w.velocity);
  out.put(w_.force);
  list.save_state(out);
  out.put(chunk_bodies_);
  out.put(force_), out.put(torque_), out.put(L_world_);
  for (const auto &xi : wall_xi_)
    out.put(xi);
  out.put(virial_), out.put(wall_w2max_), out.put(wall_overlap_), out.put(time_), out.put(std::uint64_t(steps_));
}

void DemStepper::load_state(BinaryIn &in)
{
  const unsigned nb = in.get<unsigned>(), ns = in.get<unsigned>(), nw = in.get<unsigned>();
  if (nb != p_.n_bodies() || ns != p_.n_spheres() || nw != w_.size())
    throw InputError(in.source() + ": written for " + std::to_string(nb) + " bodies, " + std::to_string(ns) + " spheres and " +
                     std::to_string(nw) + " walls, the case has " + std::to_string(p_.n_bodies()) + ", " +
                     std::to_string(p_.n_spheres()) + " and " + std::to_string(w_.size()));
  auto sized = [&](auto &v, std::size_t n, const char *what) {
    in.get(v);
    if (v.size() != n)
      throw InputError(in.source() + ": corrupt (" + what + ")");
  };
  sized(p_.x, nb, "positions"), sized(p_.v, nb, "velocities"), sized(p_.omega, nb, "angular velocities");
  sized(p_.sphere_x, ns, "sphere positions");
  if (in.count(32) != nb)
    throw InputError(in.source() + ": corrupt (orientations)");
  for (Quat &q : p_.q)
    {
      Eigen::Vector4d c;
      in.get(c);
      q.coeffs() = c;
    }
  in.get(d_.lo), in.get(d_.L), in.get(d_.rate);
  for (PlaneWall &w : w_.planes)
    in.get(w.point), in.get(w.velocity);
  sized(w_.force, nw, "wall forces");
  list_.load_state(in);
  std::vector<unsigned> order;
  sized(order, nb, "chunks");
  partition(std::move(order));
  sized(force_, nb, "forces"), sized(torque_, nb, "torques");
  sized(L_world_, p_.all_single_spheres() ? 0 : nb, "angular momenta");
  for (auto &xi : wall_xi_)
    sized(xi, ns, "wall springs");
  in.get(virial_), in.get(wall_w2max_), in.get(wall_overlap_), in.get(time_);
  steps_ = static_cast<unsigned long>(in.get<std::uint64_t>());
  if (parallel::size() > 1)
    select_local_pairs(); // this process's copies, with the histories just read
  find_wall_candidates();
  pairs_shared_ = true;
}

void DemStepper::select_local_pairs()
{
  const std::size_t nl = list_.by_law.size();
  local_.assign(nl, {});
  local_index_.assign(nl, {});
  for (std::size_t k = 0; k < nl; ++k)
    for (std::size_t m = 0; m < list_.by_law[k].size(); ++m)
      {
        const PairEntry &e = list_.by_law[k][m];
        if (mine_[p_.body[e.i]] || mine_[p_.body[e.j]])
          {
            local_[k].push_back(e);
            local_index_[k].push_back(m);
          }
      }
}

void DemStepper::save_local_pairs() const
{
  for (std::size_t k = 0; k < local_.size(); ++k)
    for (std::size_t m = 0; m < local_[k].size(); ++m)
      {
        PairEntry &e = list_.by_law[k][local_index_[k][m]];
        e.xi         = local_[k][m].xi;
        e.sliding    = local_[k][m].sliding;
      }
}

double DemStepper::pair_share() const
{
  const std::size_t n = list_.n_pairs();
  if (parallel::size() == 1 || n == 0)
    return 1.;
  std::size_t m = 0;
  for (const auto &l : local_)
    m += l.size();
  return parallel::max(double(m) / double(n));
}

const NeighbourList &DemStepper::pairs() const
{
  if (pairs_shared_)
    return list_;
  // Each pair from the process of its first sphere's body (which computes it: the pair touches
  // that body), in the list's order: xi and the sliding flag.
  save_local_pairs();
  const unsigned   np = parallel::size(), me = parallel::rank();
  std::vector<int> counts(np, 0);
  send_.clear();
  for (const auto &list : list_.by_law)
    for (const PairEntry &e : list)
      {
        const unsigned r = chunk_owner_[chunk_of_[p_.body[e.i]]];
        counts[r] += 4;
        if (r == me)
          send_.insert(send_.end(), {e.xi.x(), e.xi.y(), e.xi.z(), double(e.sliding)});
      }
  parallel::all_gather(send_, counts, receive_);
  std::vector<std::size_t> at(np, 0);
  for (unsigned r = 1; r < np; ++r)
    at[r] = at[r - 1] + counts[r - 1];
  for (auto &list : list_.by_law)
    for (PairEntry &e : list)
      {
        std::size_t  &next = at[chunk_owner_[chunk_of_[p_.body[e.i]]]];
        const double *v    = &receive_[next];
        next += 4;
        e.xi      = Vec3(v[0], v[1], v[2]);
        e.sliding = static_cast<std::uint8_t>(v[3]);
      }
  pairs_shared_ = true;
  return list_;
}

double DemStepper::time_step(const Particles &p, const ContactLaws &laws, double steps_per_contact, bool walls)
{
  const unsigned      n = laws.n_materials;
  std::vector<double> mmin(n, 1e300), rmin(n, 1e300);
  for (unsigned s = 0; s < p.n_spheres(); ++s)
    {
      const unsigned a = p.material[s];
      mmin[a]          = std::min(mmin[a], p.mass[p.body[s]]);
      rmin[a]          = std::min(rmin[a], p.radius[s]);
    }
  double tc = 1e300;
  for (unsigned a = 0; a < n; ++a)
    {
      if (mmin[a] == 1e300)
        continue;
      for (unsigned b = 0; b < n; ++b)
        if (mmin[b] < 1e300)
          tc = std::min(tc, laws.of(a, b).contact_time(laws.pair(a, b), mmin[a] * mmin[b] / (mmin[a] + mmin[b]),
                                                       rmin[a] * rmin[b] / (rmin[a] + rmin[b])));
      if (walls)
        tc = std::min(tc, laws.of(a, n).contact_time(laws.wall_pair(a), mmin[a], rmin[a]));
    }
  return tc / steps_per_contact;
}

void DemStepper::rebuild()
{
  // Bodies back into the box: the pairs' images are fixed at the build, and bounded coordinates
  // keep their precision.
  const bool split = parallel::size() > 1;
  if (split && list_.builds() > 0)
    save_local_pairs(); // the histories the new list takes over
  for (unsigned b = 0; b < p_.n_bodies(); ++b)
    p_.x[b] = d_.wrap(p_.x[b]);
  p_.update_sphere_positions();
  list_.build(p_, d_, s_.skin, laws_->of_pair, laws_->n_materials, static_cast<unsigned>(laws_->laws.size()));
  if (split)
    select_local_pairs();
  find_wall_candidates();
  check_contacts();
}

void DemStepper::find_wall_candidates()
{
  const unsigned nw = w_.size(), nc = static_cast<unsigned>(chunk_start_.size() - 1);
  wall_candidates_.assign(nc, {});
  wall_travel_.assign(w_.planes.size(), 0.);
  if (nw == 0)
    return;
  // Along a periodic axis the box's affine strain and the wrap move the spheres relative to a
  // wall that is not normal to it: no candidate list then (every pair is tested), as for a
  // cylinder in a box with a periodic axis.
  bool all = false;
  for (int k = 0; k < 3; ++k)
    if (d_.periodic[k])
      {
        all = all || !w_.cylinders.empty();
        for (const PlaneWall &pl : w_.planes)
          all = all || pl.normal[k] != 0.;
      }
  const double   margin = 2. * s_.skin;
  const unsigned np     = static_cast<unsigned>(w_.planes.size());
  for (unsigned ch = my_begin_; ch < my_end_; ++ch)
    for (unsigned k = chunk_start_[ch]; k < chunk_start_[ch + 1]; ++k)
      {
        const unsigned b = chunk_bodies_[k];
        for (unsigned s = p_.first_sphere[b]; s < p_.first_sphere[b] + p_.sphere_count[b]; ++s)
          for (unsigned w = 0; w < nw; ++w)
            {
              const Vec3  &x = p_.sphere_x[s];
              const double R = p_.radius[s];
              double       gap;
              if (w < np)
                gap = (x - w_.planes[w].point).dot(w_.planes[w].normal) - R;
              else
                {
                  const CylinderWall &cy = w_.cylinders[w - np];
                  Vec3                rp = x - cy.point;
                  rp -= rp.dot(cy.axis) * cy.axis;
                  gap = cy.radius - rp.norm() - R;
                }
              if (all || gap < margin)
                wall_candidates_[ch].push_back({s, w});
            }
      }
}

void DemStepper::step(bool want_virial)
{
  const double h = s_.dt;
  kick(0.5 * h);
  // Drift, with the box's affine strain and the walls' motion.
  for (unsigned b = 0; b < p_.n_bodies(); ++b)
    p_.x[b] += h * p_.v[b];
  if (!p_.all_single_spheres())
    for (unsigned b = 0; b < p_.n_bodies(); ++b)
      {
        const double w = p_.omega[b].norm();
        if (w > 0.)
          p_.q[b] = (Quat(Eigen::AngleAxisd(w * h, p_.omega[b] / w)) * p_.q[b]).normalized();
        p_.omega[b] = p_.world_inertia(b).ldlt().solve(L_world_[b]);
      }
  if (d_.deforming())
    {
      Vec3 scale = Vec3::Ones();
      for (int k = 0; k < 3; ++k)
        if (d_.periodic[k])
          scale[k] = std::exp(d_.rate[k] * h);
      for (unsigned b = 0; b < p_.n_bodies(); ++b)
        p_.x[b] = d_.lo + (p_.x[b] - d_.lo).cwiseProduct(scale);
      d_.L = d_.L.cwiseProduct(scale);
    }
  bool walls_travelled = false;
  for (std::size_t w = 0; w < w_.planes.size(); ++w)
    {
      PlaneWall &pl = w_.planes[w];
      pl.point += h * pl.velocity;
      wall_travel_[w] += h * std::abs(pl.velocity.dot(pl.normal));
      walls_travelled = walls_travelled || wall_travel_[w] >= 0.5 * s_.skin;
    }
  time_ += h;
  ++steps_;
  p_.update_sphere_positions();
  if (list_.needs_rebuild(p_, d_))
    rebuild();
  else
    {
      if (walls_travelled)
        find_wall_candidates(); // a sphere may be a skin from here now, the wall half a skin more
      if (steps_ % 1000 == 0) // a static packing rebuilds rarely: its contacts are checked anyway
        check_contacts();
    }
  compute_forces(want_virial);
  kick(0.5 * h);
}

void DemStepper::kick(double h)
{
  const unsigned nb = p_.n_bodies();
  for (unsigned b = 0; b < nb; ++b)
    p_.v[b] += (h * p_.inv_mass[b]) * force_[b];
  if (p_.all_single_spheres())
    for (unsigned b = 0; b < nb; ++b)
      p_.omega[b] += (h / p_.inertia[b][0]) * torque_[b];
  else
    for (unsigned b = 0; b < nb; ++b)
      {
        L_world_[b] += h * torque_[b];
        p_.omega[b] = p_.world_inertia(b).ldlt().solve(L_world_[b]);
      }
}

void DemStepper::compute_forces(bool want_virial)
{
  // The body forces of this process's bodies (all of them with one process; the others' come
  // from share_forces).
  const bool     split = parallel::size() > 1;
  const unsigned nb = split ? chunk_start_[my_end_] - chunk_start_[my_begin_] : p_.n_bodies();
  const unsigned *body = split ? &chunk_bodies_[chunk_start_[my_begin_]] : nullptr;
  const bool      gravity = s_.gravity.squaredNorm() > 0.;
  for (unsigned k = 0; k < nb; ++k)
    {
      const unsigned b = split ? body[k] : k;
      force_[b]        = gravity ? Vec3(p_.mass[b] * s_.gravity) : Vec3::Zero();
      torque_[b].setZero();
      if (s_.translational_damping > 0.)
        force_[b] -= s_.translational_damping * p_.v[b];
      if (s_.rotational_damping > 0.)
        {
          const double r = p_.radius[p_.first_sphere[b]];
          torque_[b] -= s_.rotational_damping * r * r * p_.omega[b];
        }
    }
  virial_.setZero();
  if (want_virial)
    std::fill(chunk_virial_.begin(), chunk_virial_.end(), Mat3::Zero());
  PairForceTarget t;
  t.particles = &p_;
  t.domain    = &d_;
  t.dt        = s_.dt;
  t.force     = &force_;
  t.torque    = &torque_;
  t.virial    = want_virial ? &chunk_virial_ : nullptr;
  t.chunk_of  = chunk_of_.data();
  for (std::size_t k = 0; k < laws_->laws.size(); ++k)
    laws_->laws[k]->add_pair_forces(split ? local_[k] : list_.by_law[k], t);
  if (!w_.empty())
    wall_forces();
  share_forces(want_virial);
  pairs_shared_ = !split;
}

void DemStepper::share_forces(bool want_virial)
{
  const unsigned nw = w_.size(), nc = static_cast<unsigned>(chunk_start_.size() - 1);
  const unsigned extra = (want_virial ? 9 : 0) + 3 * nw; // per chunk, after its bodies' 6 numbers each
  if (parallel::size() > 1)
    {
      for (unsigned r = 0; r + 1 < rank_begin_.size(); ++r)
        counts_[r] = int(6 * (chunk_start_[rank_begin_[r + 1]] - chunk_start_[rank_begin_[r]]) +
                         extra * (rank_begin_[r + 1] - rank_begin_[r]));
      send_.resize(counts_[parallel::rank()]);
      double *o = send_.data();
      for (unsigned c = my_begin_; c < my_end_; ++c)
        {
          for (unsigned k = chunk_start_[c]; k < chunk_start_[c + 1]; ++k, o += 6)
            {
              const unsigned b = chunk_bodies_[k];
              Eigen::Map<Vec3>{o}     = force_[b];
              Eigen::Map<Vec3>{o + 3} = torque_[b];
            }
          if (want_virial)
            {
              Eigen::Map<Mat3>{o} = chunk_virial_[c];
              o += 9;
            }
          for (unsigned w = 0; w < nw; ++w, o += 3)
            Eigen::Map<Vec3>{o} = chunk_wall_[c * nw + w];
        }
      parallel::all_gather(send_, counts_, receive_);
      const double *v = receive_.data();
      for (unsigned c = 0; c < nc; ++c)
        {
          for (unsigned k = chunk_start_[c]; k < chunk_start_[c + 1]; ++k, v += 6)
            {
              const unsigned b = chunk_bodies_[k];
              force_[b]        = Vec3(v[0], v[1], v[2]);
              torque_[b]       = Vec3(v[3], v[4], v[5]);
            }
          if (want_virial)
            {
              chunk_virial_[c] = Eigen::Map<const Mat3>(v);
              v += 9;
            }
          for (unsigned w = 0; w < nw; ++w, v += 3)
            chunk_wall_[c * nw + w] = Vec3(v[0], v[1], v[2]);
        }
    }
  // The sums over bodies, chunk by chunk in order.
  if (want_virial)
    for (unsigned c = 0; c < nc; ++c)
      virial_ += chunk_virial_[c];
  for (unsigned w = 0; w < nw; ++w)
    {
      Vec3 total = Vec3::Zero();
      for (unsigned c = 0; c < nc; ++c)
        total += chunk_wall_[c * nw + w];
      w_.force[w] = total;
    }
}

bool DemStepper::wall_contact_point(unsigned w, unsigned s, ContactPoint &c, Vec3 &wall_v) const
{
  const unsigned np = static_cast<unsigned>(w_.planes.size());
  const Vec3    &x  = p_.sphere_x[s];
  const double   R  = p_.radius[s];
  if (w < np)
    {
      const PlaneWall &pl   = w_.planes[w];
      const double     dist = (x - pl.point).dot(pl.normal);
      if (dist >= R)
        return false;
      c.delta = R - dist;
      c.n     = -pl.normal;
      c.R_eff = R;
      wall_v  = pl.velocity;
      return true;
    }
  const CylinderWall &cy = w_.cylinders[w - np];
  Vec3                rp = x - cy.point;
  rp -= rp.dot(cy.axis) * cy.axis;
  const double rho = rp.norm();
  if (rho + R <= cy.radius || rho == 0.)
    return false;
  c.delta = rho + R - cy.radius;
  c.n     = rp / rho;
  c.R_eff = R * cy.radius / (cy.radius - R); // concave: 1/R* = 1/R - 1/R_c
  wall_v.setZero();
  return true;
}

void DemStepper::wall_forces()
{
  const unsigned nw = w_.size();
  ContactPoint   c;
  c.dt          = s_.dt;
  wall_w2max_   = 0.;
  wall_overlap_ = 0.;
  // This process's chunks, body by body, sphere by sphere, wall by wall (the candidates, in that
  // order); the force on each wall summed per chunk (share_forces adds the chunks).
  for (unsigned ch = my_begin_; ch < my_end_; ++ch)
    {
      Vec3 *total = &chunk_wall_[std::size_t(ch) * nw];
      std::fill(total, total + nw, Vec3::Zero());
      for (const auto &[s, w] : wall_candidates_[ch])
        {
          Vec3 &xi = wall_xi_[w][s], wall_v;
          if (!wall_contact_point(w, s, c, wall_v))
            {
              xi.setZero();
              continue;
            }
          const unsigned b    = p_.body[s];
          const double   R    = p_.radius[s];
          const Vec3     br   = (p_.sphere_x[s] - p_.x[b]) + (R - 0.5 * c.delta) * c.n;
          const Vec3     vrel = wall_v - p_.v[b] - p_.omega[b].cross(br);
          c.vn                = vrel.dot(c.n);
          c.vt                = vrel - c.vn * c.n;
          c.m_eff             = p_.mass[b];
          rotate_into_tangent_plane(xi, c.n);
          const unsigned     m   = p_.material[s];
          const ContactLaw  &law = laws_->of(m, laws_->n_materials);
          const ContactForce f   = law.force(laws_->wall_pair(m), c, xi);
          wall_w2max_   = std::max(wall_w2max_, law.normal_stiffness(laws_->wall_pair(m), c.delta, c.R_eff) / c.m_eff);
          wall_overlap_ = std::max(wall_overlap_, c.delta / R);
          const Vec3 fw = f.fn * c.n + f.ft; // on the wall
          force_[b] -= fw;
          torque_[b] -= br.cross(fw);
          total[w] += fw;
        }
    }
}

void DemStepper::check_contacts() const
{
  // The walls' contacts as of the last force evaluation, the pairs' now; each process its own
  // (the pairs touching its bodies), the largest of all.
  double w2max = wall_w2max_, worst_overlap = wall_overlap_;
  for (std::size_t k = 0; k < laws_->laws.size(); ++k)
    for (const PairEntry &e : parallel::size() > 1 ? local_[k] : list_.by_law[k])
      {
        const Vec3   d  = separation(p_, d_, e);
        const double Ri = p_.radius[e.i], Rj = p_.radius[e.j], delta = Ri + Rj - d.norm();
        if (delta <= 0.)
          continue;
        const double   R_eff = Ri * Rj / (Ri + Rj);
        const unsigned bi = p_.body[e.i], bj = p_.body[e.j];
        const double   m_eff = p_.mass[bi] * p_.mass[bj] / (p_.mass[bi] + p_.mass[bj]);
        const unsigned pair  = laws_->pair(p_.material[e.i], p_.material[e.j]);
        w2max                = std::max(w2max, laws_->laws[k]->normal_stiffness(pair, delta, R_eff) / m_eff);
        worst_overlap        = std::max(worst_overlap, delta / std::min(Ri, Rj));
      }
  w2max         = parallel::max(w2max);
  worst_overlap = parallel::max(worst_overlap);
  const double wdt = std::sqrt(w2max) * s_.dt;
  if (wdt > 0.5)
    {
      std::ostringstream m;
      m << "DEM: the time step " << s_.dt << " s does not resolve the stiffest contact (omega dt = " << wdt
        << " > 0.5, omega^2 = k_n(delta)/m_eff): set subsection DEM, parameter 'Time step' below "
        << 0.5 / std::sqrt(w2max) << " s (or raise 'Steps per contact time')";
      throw NumericalError(m.str());
    }
  if (worst_overlap > 1.)
    {
      std::ostringstream m;
      m << "DEM: a contact overlaps by " << worst_overlap
        << " times the smaller sphere's radius (> 1: its centre is inside the other sphere or beyond a wall): the contact stiffness "
           "is too small for the load (raise the law's stiffness or lower the pressure/strain)";
      throw NumericalError(m.str());
    }
}
} // namespace softgrains
