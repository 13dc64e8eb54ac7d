#include <softgrains/io/binary_stream.h>
#include <softgrains/nscd/moreau_jean.h>
#include <softgrains/core/parallel.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <new>
#include <numeric>
#include <stdexcept>
#include <string>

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
            s.v[b].head<2>() += h * wall.force / s.mass[b] * wall.normal; // mass[b]: with the mass scale
            break;
        }
    }
}

void RigidBodyGroup::rows(unsigned body, const Vec2 &point, const Vec2 &n, const Vec2 &t, double sign, Vec3 &hn,
                          Vec3 &ht, Vec3 &gn, Vec3 &gt) const
{
  // Velocity of a body point x_c: v + omega k x (x_c - x_body), so the rows of H are
  // (n_x, n_y, r x n) and (t_x, t_y, r x t) with r = x_c - x_body.
  const Vec2 r = point - scene_.position(body);
  hn           = sign * Vec3(n.x(), n.y(), cross(r, n));
  ht           = sign * Vec3(t.x(), t.y(), cross(r, t));
  gn           = scene_.inv_mass[body] * hn;
  gt           = scene_.inv_mass[body] * ht;
}

void RigidBodyGroup::relation(Contact &c, bool side_a) const
{
  if (side_a)
    rows(c.a, c.point, c.n, c.t, 1., c.hn_a, c.ht_a, c.gn_a, c.gt_a);
  else
    rows(c.b, c.point, c.n, c.t, -1., c.hn_b, c.ht_b, c.gn_b, c.gt_b);
}

void RigidBodyGroup::update_positions(double h, double theta)
{
  Scene &s = scene_;
  for (unsigned b = 0; b < s.n_bodies(); ++b)
    s.q[b] += h * ((1. - theta) * v_prev_[b] + theta * s.v[b]);
}

MoreauJean::MoreauJean(Scene &scene, const TimeSettings &time, std::shared_ptr<const ContactSolver> solver,
                       const NewtonSettings &newton)
  : scene_(scene), time_(time), solver_(std::move(solver)), newton_(newton), effects_(scene.effects()), rigid_(scene),
    detector_(time.alert)
{
  if (!(time.h > 0.) || time.theta < 0.5 || time.theta > 1.)
    throw InputError("time step must be > 0 and theta in [0.5, 1]");
  if (!solver_)
    throw std::logic_error("MoreauJean: no contact solver");
  blocks_.resize(scene.deformable.size());
  boost_.assign(scene.deformable.size(), 1.);
  fe_owner_ = fe_owners(); // contiguous blocks: no partition yet
  for (DeformableGrain &g : scene.deformable)
    g.set_max_shift(newton_.max_shift);
}

namespace
{
/// f(g) for g = 0 .. n-1, spread over the OpenMP threads (one grain per call, dynamic
/// schedule: grains in contact cost more). An exception is rethrown after the loop, that of
/// the lowest g, so that the message does not depend on the threads.
template <class F>
void for_each_grain(unsigned n, const F &f)
{
  std::vector<std::exception_ptr> errors(n);
  bool                            failed = false;
#pragma omp parallel for schedule(dynamic, 2) if (n >= 8) reduction(|| : failed)
  for (int g = 0; g < int(n); ++g)
    try
      {
        f(unsigned(g));
      }
    catch (...)
      {
        errors[g] = std::current_exception();
        failed    = true;
      }
  if (failed)
    for (const std::exception_ptr &e : errors)
      if (e)
        std::rethrow_exception(e);
}

/// The grains this process does the finite-element work of (`owner`: each grain's process), in
/// index order: its own, and the distributed grains (DeformableGrain::distributed()), which
/// every process works on together and so has as they are: they are never exchanged.
std::vector<unsigned> owned_grains(const std::vector<DeformableGrain> &d, const std::vector<unsigned> &owner)
{
  std::vector<unsigned> own;
  for (unsigned g = 0; g < d.size(); ++g)
    if (d[g].distributed() || owner[g] == parallel::rank())
      own.push_back(g);
  return own;
}

/// The order of an all-gather of the grains' results: by owner (the gather's rank order), each
/// owner's grains in index order; no distributed grain. The same list on every process.
std::vector<unsigned> gather_order(const std::vector<DeformableGrain> &d, const std::vector<unsigned> &owner)
{
  std::vector<unsigned> order;
  for (unsigned g = 0; g < d.size(); ++g)
    if (!d[g].distributed())
      order.push_back(g);
  std::stable_sort(order.begin(), order.end(), [&](unsigned a, unsigned b) { return owner[a] < owner[b]; });
  return order;
}

/// Of `own`, the grains this process alone works on (exchanged with the others).
std::vector<unsigned> exchanged(const std::vector<unsigned> &own, const std::vector<DeformableGrain> &d)
{
  std::vector<unsigned> out;
  for (unsigned g : own)
    if (!d[g].distributed())
      out.push_back(g);
  return out;
}

/// A kept matrix for an all-gather: [h, theta, u if h > 0] ...
void pack_kept(const DeformableGrain::KeptMatrix &k, std::vector<double> &out)
{
  out.push_back(k.h), out.push_back(k.theta);
  if (k.h > 0.)
    out.insert(out.end(), k.u.data(), k.u.data() + k.u.size());
}

/// ... and back, from all[i] on (i moves past it); n: the grain's DOFs.
DeformableGrain::KeptMatrix unpack_kept(const std::vector<double> &all, std::size_t &i, unsigned n)
{
  DeformableGrain::KeptMatrix k;
  k.h = all[i], k.theta = all[i + 1];
  i += 2;
  if (k.h > 0.)
    {
      k.u = Eigen::Map<const Eigen::VectorXd>(all.data() + i, n);
      i += n;
    }
  return k;
}

/// f(g) for the grains of `own` (for_each_grain). Under MPI every process stops with the
/// failure of the lowest grain that failed on any of them (its type and message sent by its
/// owner), so that they all take the same step cut or stop with the same message.
/// The distributed grains' calls are collective: they run after the threads' loop, in index
/// order, on every process, whatever failed before.
template <class F>
void for_owned_grains(const std::vector<unsigned> &own, const std::vector<DeformableGrain> &d,
                      const std::vector<unsigned> &owner, const F &f)
{
  std::vector<std::exception_ptr> errors(own.size());
  auto                            run    = [&](int k) {
    try
      {
        f(own[k]);
      }
    catch (...)
      {
        errors[k] = std::current_exception();
      }
  };
#pragma omp parallel for schedule(dynamic, 2) if (own.size() >= 8)
  for (int k = 0; k < int(own.size()); ++k)
    if (!d[own[k]].distributed())
      run(k);
  for (int k = 0; k < int(own.size()); ++k)
    if (d[own[k]].distributed())
      run(k);
  std::uint64_t first = UINT64_MAX;
  std::size_t   at    = 0;
  for (std::size_t k = 0; k < own.size() && first == UINT64_MAX; ++k)
    if (errors[k])
      first = own[k], at = k;
  if (parallel::size() == 1)
    {
      if (first != UINT64_MAX)
        std::rethrow_exception(errors[at]);
      return;
    }
  const std::uint64_t lowest = parallel::min(first);
  if (lowest == UINT64_MAX)
    return;
  // "<kind> <grain id>\n<message>": kind 0 NumericalError, 1 IndefiniteIterationMatrix, 2 out
  // of memory, 3 anything else (a bug).
  std::string text;
  if (lowest == first)
    try
      {
        std::rethrow_exception(errors[at]);
      }
    catch (const IndefiniteIterationMatrix &e)
      {
        text = "1 " + std::to_string(e.grain) + "\n" + e.what();
      }
    catch (const NumericalError &e)
      {
        text = "0 0\n" + std::string(e.what());
      }
    catch (const std::bad_alloc &)
      {
        text = "2 0\n";
      }
    catch (const std::exception &e)
      {
        text = "3 0\n" + std::string(e.what());
      }
  parallel::broadcast(text, owner[lowest]);
  if (lowest == first)
    std::rethrow_exception(errors[at]);
  const std::size_t   eol  = text.find('\n');
  const std::string   what = text.substr(eol + 1);
  int                 kind = 3;
  unsigned long long  id   = 0;
  std::sscanf(text.c_str(), "%d %llu", &kind, &id);
  if (kind == 1)
    throw IndefiniteIterationMatrix(what, id);
  if (kind == 0)
    throw NumericalError(what);
  if (kind == 2)
    throw std::bad_alloc();
  throw std::runtime_error(what);
}

/// After each process has changed its own grains' entries: everyone's values of
/// x[g] (vectors of a length every process knows) for every grain.
void share_vectors(std::vector<Eigen::VectorXd> &x, const std::vector<unsigned> &own, const std::vector<DeformableGrain> &d,
                   const std::vector<unsigned> &owner)
{
  if (parallel::size() == 1)
    return;
  std::vector<double> mine;
  for (unsigned g : exchanged(own, d))
    mine.insert(mine.end(), x[g].data(), x[g].data() + x[g].size());
  const std::vector<double> all = parallel::all_gather(mine);
  std::size_t               k   = 0;
  for (unsigned g : gather_order(d, owner))
    {
      std::copy(all.begin() + k, all.begin() + k + x[g].size(), x[g].data());
      k += x[g].size();
    }
}

/// After each process has condensed its own grains: the u (and W where `fresh_w`: condensed
/// anew rather than updated) of every grain other processes need (`wanted`) on every process,
/// r = 0 as condense/update_free leave it. The rows are built by every process alike
/// (build_node_relations), so their sizes are known. G stays with the owner: only it turns
/// impulses into velocities. The blocks of grains not wanted stay as they were on the other
/// processes (their contacts are swept by the owner alone: the subdomain ordering).
void share_blocks(std::vector<ContactBlock> &blocks, const std::vector<char> &fresh_w, const std::vector<unsigned> &own,
                  const std::vector<DeformableGrain> &d, const std::vector<unsigned> &owner, const std::vector<char> &wanted)
{
  if (parallel::size() == 1)
    return;
  std::vector<double> mine;
  for (unsigned g : exchanged(own, d))
    if (wanted[g])
      {
        const ContactBlock &b = blocks[g];
        const bool          w = fresh_w[g] && !b.rows.empty(); // without rows condense leaves W as it was
        mine.push_back(w ? 1. : 0.);
        if (w)
          mine.insert(mine.end(), b.W.data(), b.W.data() + b.W.size());
        mine.insert(mine.end(), b.u.data(), b.u.data() + b.u.size());
      }
  const std::vector<double> all = parallel::all_gather(mine);
  std::size_t               k   = 0;
  for (unsigned g : gather_order(d, owner))
    if (wanted[g])
      {
        ContactBlock      &b = blocks[g];
        const Eigen::Index m = 2 * Eigen::Index(b.rows.size());
        const bool         w = all[k++] != 0.;
        if (w)
          {
            b.W = Eigen::Map<const Eigen::MatrixXd>(all.data() + k, m, m);
            k += std::size_t(m * m);
          }
        b.u = Eigen::Map<const Eigen::VectorXd>(all.data() + k, m);
        k += std::size_t(m);
        b.r = Eigen::VectorXd::Zero(m);
      }
}

/// IterationMatrix::kept_across_steps: a grain's kept K^ is refreshed when one Newton iteration
/// reduces its velocity change by less than this factor (measured in docs/accuracy_vs_cost.md).
constexpr double kStaleRate = 0.25;

/// The gap term g~/(h theta), g~ = g_n + h (1 - theta) u_n(v_n). With theta < 1 a contact
/// predicted closed (g~ <= 0) gets the plain velocity Signorini condition u_n >= 0 (perfectly
/// inelastic impact, Moreau 1988): a negative g~ there comes from the approach velocity, and
/// removing it would push the grains apart with e = (1 - theta)/theta (a spurious
/// restitution). With theta = 1, g~ = g_n and a negative value is a penetration left by the
/// solver tolerance: it is removed.
double gap_term(double gap, double un_prev, double h, double theta)
{
  const double g_pred = gap + h * (1. - theta) * un_prev;
  return (g_pred > 0. || theta == 1. ? g_pred : 0.) / (h * theta);
}
} // namespace

void MoreauJean::build_relations(double h)
{
  const std::vector<Vec3> &vn = rigid_.previous_velocity();
  for (Contact &c : contacts_)
    {
      rigid_.relation(c, true);
      rigid_.relation(c, false);
      c.w_nn     = c.hn_a.dot(c.gn_a) + c.hn_b.dot(c.gn_b);
      c.w_nt     = c.hn_a.dot(c.gt_a) + c.hn_b.dot(c.gt_b);
      c.w_tt     = c.ht_a.dot(c.gt_a) + c.ht_b.dot(c.gt_b);
      c.gap_term = gap_term(c.gap, c.hn_a.dot(vn[c.a]) + c.hn_b.dot(vn[c.b]), h, time_.theta);
    }
}

void MoreauJean::build_node_relations(double h, const std::vector<Eigen::VectorXd> &v_n)
{
  for (ContactBlock &b : blocks_)
    b.clear();
  const std::vector<Vec3> &vn_rigid = rigid_.previous_velocity();
  for (NodeContact &c : node_contacts_)
    {
      ContactBlock::Row ra;
      ra.node[0] = c.node;
      ra.n       = c.n;
      ra.t       = c.t;
      c.row_a    = blocks_[c.ga].add_row(ra);
      double un_prev = c.n.dot(v_n[c.ga].segment<2>(2 * c.node));
      if (c.target == NodeContact::Target::rigid)
        {
          rigid_.rows(c.b, c.point, c.n, c.t, -1., c.hn_b, c.ht_b, c.gn_b, c.gt_b);
          un_prev += c.hn_b.dot(vn_rigid[c.b]);
        }
      else
        {
          ContactBlock::Row rb;
          rb.n_nodes   = 2;
          rb.node[0]   = c.node0;
          rb.node[1]   = c.node1;
          rb.weight[0] = -(1. - c.xi);
          rb.weight[1] = -c.xi;
          rb.n         = c.n;
          rb.t         = c.t;
          c.row_b      = blocks_[c.b].add_row(rb);
          un_prev += rb.weight[0] * c.n.dot(v_n[c.b].segment<2>(2 * c.node0)) +
                     rb.weight[1] * c.n.dot(v_n[c.b].segment<2>(2 * c.node1));
        }
      c.gap_term = gap_term(c.gap, un_prev, h, time_.theta);
    }
}

void MoreauJean::update_segment_frames(const std::vector<Eigen::VectorXd> &v, double h, double fraction)
{
  // A segment's normal turns with its grain. Taken at q_n, it lags a grain turning at omega by
  // h omega over the step, and the contact force gets a tangential part r h omega along the
  // surface velocity: it does positive work on the rotation (anti-damping; growth rate about
  // f h R / I per contact), and the rotation, which nothing else damps in a frictionless
  // packing, grew until the grains spun: 95 % of the kinetic energy of a 12-grain sample was
  // rigid rotation at 10-365 rad/s, all in one sense (the tangential parts turn both grains of
  // a pair the same way). Normal, tangent and xi are therefore taken at the predicted mid-step
  // positions u_n + fraction h v (fraction = 1/2, v = v_n): the lag cancels to first order and
  // the kinetic energy of that sample at rest fell from 2e-5 to 2e-11 J/m. Taking them at the
  // end-of-step positions of every Newton iterate also removes it, but makes the loop a slow
  // fixed point (10 iterations instead of 1-2 per step, docs/design.md). The gap stays the
  // detected one.
  std::vector<char>            moved(scene_.deformable.size(), 0);
  std::vector<Eigen::VectorXd> u_k(scene_.deformable.size());
  auto                         position = [&](unsigned g, unsigned a) {
    if (!moved[g])
      u_k[g] = scene_.deformable[g].u + fraction * h * v[g], moved[g] = 1;
    return Vec2(scene_.deformable[g].reference(a) + u_k[g].segment<2>(2 * a));
  };
  for (NodeContact &c : node_contacts_)
    {
      if (c.target != NodeContact::Target::segment)
        continue;
      const Vec2   q0 = position(c.b, c.node0), q1 = position(c.b, c.node1), p = position(c.ga, c.node);
      const Vec2   e  = q1 - q0;
      const double L  = e.norm();
      if (!(L > 0.))
        continue;
      c.n  = Vec2(e.y(), -e.x()) / L;
      c.t  = Vec2(-c.n.y(), c.n.x());
      c.xi = std::clamp((p - q0).dot(e) / (L * L), 0., 1.);
    }
}

namespace
{
/// Both lists are sorted by key(): one merge pairs each contact of `now` with its
/// predecessor in `before`, f(contact, predecessor or nullptr).
template <class C, class F>
void match_previous(std::vector<C> &now, const std::vector<C> &before, F &&f)
{
  auto p = before.begin();
  for (C &c : now)
    {
      while (p != before.end() && p->key() < c.key())
        ++p;
      f(c, p != before.end() && p->key() == c.key() ? &*p : nullptr);
    }
}
template <class C>
void carry_impulses(std::vector<C> &now, const std::vector<C> &before, bool friction)
{
  match_previous(now, before, [&](C &c, const C *prev) {
    if (prev)
      c.rn = prev->rn, c.rt = friction ? prev->rt : 0.;
  });
}
/// Contacts of `now` with a negative gap that `before` did not have; the deepest penetration
/// among them goes into depth.
template <class C>
unsigned long count_missed(std::vector<C> &now, const std::vector<C> &before, double &depth)
{
  unsigned long n = 0;
  match_previous(now, before, [&](const C &c, const C *prev) {
    if (!prev && c.gap < 0.)
      ++n, depth = std::max(depth, -c.gap);
  });
  return n;
}
} // namespace

void MoreauJean::warm_start()
{
  carry_impulses(contacts_, previous_, effects_.friction);
  carry_impulses(node_contacts_, node_previous_, effects_.friction);
}

SolverReport MoreauJean::attempt(double h)
{
  const double theta = time_.theta;
  const auto   t0    = Clock::now();
  rigid_.free_velocity(h, theta);
  const std::vector<Vec3> v_free_rigid = scene_.v;
  const unsigned          G            = scene_.deformable.size();
  std::vector<Eigen::VectorXd> v_n(G), v_k(G), v_free(G);
  for_each_grain(G, [&](unsigned g) {
    DeformableGrain &grain = scene_.deformable[g];
    v_n[g] = v_k[g] = grain.v;
    grain.start_step(h, theta); // the forces by the grain's FE owner, below
  });

  const auto t1 = Clock::now();
  // The alert distance of this step: at least what two bodies can close within it.
  double alert = time_.alert;
  if (time_.adaptive_alert && alert > 0.)
    {
      double v2 = 0.;
      for (const Vec3 &vb : scene_.v) // the free velocity
        v2 = std::max(v2, vb.head<2>().squaredNorm());
      for (const Vec3 &vb : rigid_.previous_velocity()) // the step's start
        v2 = std::max(v2, vb.head<2>().squaredNorm());
      for (const DeformableGrain &g : scene_.deformable)
        for (Eigen::Index a = 0; a + 1 < g.v.size(); a += 2)
          v2 = std::max(v2, g.v(a) * g.v(a) + g.v(a + 1) * g.v(a + 1));
      const double closing = 2. * h * std::sqrt(v2);
      if (closing > alert)
        alert = closing, ++detection_diag_.steps_widened;
    }
  detection_diag_.max_alert = std::max(detection_diag_.max_alert, alert);
  detector_.set_alert_distance(alert);
  previous_.swap(contacts_);
  detector_.detect(scene_, contacts_);
  node_previous_.swap(node_contacts_);
  if (G > 0)
    detect_node_contacts(scene_, alert, node_contacts_);
  else
    node_contacts_.clear();
  timings_.detection += seconds_since(t1);
  {
    // Contacts penetrating when first detected: the last step did not have them (DetectionDiagnostics).
    unsigned long missed = 0;
    missed += count_missed(contacts_, previous_, detection_diag_.max_missed_depth);
    missed += count_missed(node_contacts_, node_previous_, detection_diag_.max_missed_depth);
    detection_diag_.missed_contacts += missed;
    detection_diag_.steps_missed += missed > 0;
  }

  if (G > 0)
    update_segment_frames(v_n, h, 0.5);
  build_relations(h);
  build_node_relations(h, v_n);
  warm_start();
  // The carried values are impulses (force x step): after a step cut or the return to the
  // longer step they are scaled to this step's length, so that the warm start has the right
  // size (unscaled, the first contact solve after a return to h started from half the
  // impulses). It changed little on its own (docs/design.md, "Step cuts").
  if (last_h_ > 0. && h != last_h_)
    {
      const double s = h / last_h_;
      for (Contact &c : contacts_)
        c.rn *= s, c.rt *= s;
      for (NodeContact &c : node_contacts_)
        c.rn *= s, c.rt *= s;
    }

  // Ordering = subdomains: this step's contacts in parts (contact_partition.h), computed alike
  // on every process from the replicated lists; under MPI each process sweeps its block of parts.
  // The bodies' parts (METIS) are computed anew every `Repartition interval` steps, or while
  // the problem is too small to cut; in between this step's contacts are classified under them.
  // Both the parts and the next step to compute them are checkpointed (exact restarts).
  if (solver_->subdomains() > 0)
    {
      const auto tp    = Clock::now();
      const bool fresh = partition_.parts < 2 || partition_.parts != solver_->subdomains() ||
                         partition_.body_part.size() != scene_.v.size() ||
                         partition_.grain_part.size() != blocks_.size() || n_steps_ >= next_partition_step_;
      if (fresh)
        {
          std::vector<std::uint32_t> fe_work; // the grains' DOFs: the FE work to balance between the parts
          for (const DeformableGrain &g : scene_.deformable)
            fe_work.push_back(g.distributed() ? 0u : g.n_dofs());
          partition_ = partition_contacts(contacts_, node_contacts_, scene_.v.size(), blocks_, solver_->subdomains(),
                                          effects_.friction, fe_work, &partition_);
          next_partition_step_ = n_steps_ + solver_->repartition_interval();
        }
      else
        classify_contacts(partition_, contacts_, node_contacts_);
      partition_seconds_ += seconds_since(tp);
      if (partition_.parts > 1)
        interface_sum_ += partition_.interface_fraction(), ++partitioned_steps_;
    }
  else
    partition_.parts = 1;
  // Under MPI with the contact solve split, the FE work of a grain is done by the process that
  // sweeps its part: only the interface's grains then need their blocks on other processes
  // (`wanted`), and each process warm-starts and builds the local compliances of the node
  // contacts it sweeps only (`swept`, in list order: each grain's u sums its contacts in the
  // same order at any process count). Otherwise every process has every block.
  const bool                 split = fe_follows_parts();
  std::vector<char>          wanted(G, 1);
  std::vector<std::uint32_t> swept;
  if (split)
    {
      const auto tm = Clock::now();
      follow_parts();
      fe_move_seconds_ += seconds_since(tm);
      timings_.fe += seconds_since(tm);
      wanted.assign(G, 0);
      for (const std::vector<std::uint32_t> &part : partition_.boundary_grains)
        for (const std::uint32_t g : part)
          wanted[g] = 1;
      for (unsigned q = 0; q < partition_.parts; ++q)
        if (part_process(q, partition_.parts) == parallel::rank())
          for (const auto *list : {&partition_.node[q], &partition_.node_passive[q]})
            swept.insert(swept.end(), list->begin(), list->end());
      swept.insert(swept.end(), partition_.node_interface.begin(), partition_.node_interface.end());
      std::sort(swept.begin(), swept.end());
    }
  else
    {
      swept.resize(node_contacts_.size());
      std::iota(swept.begin(), swept.end(), 0u);
    }

  SolverReport rep;
  newton_its_     = 0;
  newton_history_.clear();
  bool converged  = G == 0;
  const bool kept = newton_.matrix == IterationMatrix::kept_across_steps;
  // kept_across_steps: grains whose K^ is to be refreshed at the next iteration, and each
  // grain's velocity change of the previous iteration (to see whether it contracts).
  std::vector<char>   stale(G, 0);
  std::vector<double> last_change(G, 0.);
  std::vector<char>   fresh(G, 0);   // refreshed at this iteration
  std::vector<char>   fresh_w(G, 0); // W condensed anew at this iteration (shared under MPI)
  // Under MPI this process does the finite-element work of its own grains only (fe_owner_).
  const std::vector<unsigned> own = owned_grains(scene_.deformable, fe_owner_);
  auto exchange = [&](auto &&f) { // timed: the MPI share of the FE time
    const auto te = Clock::now();
    f();
    exchange_seconds_ += seconds_since(te);
  };
  // Factorisations of this attempt, by this process; the total adds every process's, also
  // when the attempt fails (all processes leave it together: for_owned_grains).
  unsigned long factorised = 0;
  struct AddOnExit
  {
    unsigned long &local, &total;
    ~AddOnExit() { total += parallel::sum(local); }
  } add_factorisations{factorised, total_factorisations_};
  {
    const auto tf      = Clock::now();
    const Vec2 gravity = effects_.gravity ? scene_.gravity : Vec2::Zero();
    // No collective: nothing here can fail but memory (a process that throws stops the job).
    for_each_grain(unsigned(own.size()), [&](unsigned k) { scene_.deformable[own[k]].step_forces(gravity); });
    timings_.fe += seconds_since(tf);
  }
  if (kept)
    for (unsigned g : own)
      stale[g] = !scene_.deformable[g].has_iteration_matrix(h);
  for (unsigned it = 0; it < std::max(1u, newton_.max_iterations); ++it)
    {
      ++newton_its_;
      ++total_newton_its_;
      const auto tf = Clock::now();
      // A distributed grain's factorisation is counted once, by the root.
      const auto counted = [&](unsigned g) { return !scene_.deformable[g].distributed() || parallel::is_root(); };
      if (kept)
        {
          for (unsigned g : own)
            factorised += stale[g] && counted(g);
        }
      else if (it == 0 || newton_.matrix == IterationMatrix::every_iteration)
        factorised += std::count_if(own.begin(), own.end(), counted);
      for_owned_grains(own, scene_.deformable, fe_owner_, [&](unsigned g) {
          DeformableGrain &grain = scene_.deformable[g];
          fresh_w[g]             = 0;
          if (kept)
            {
              if (stale[g])
                {
                  v_free[g] = grain.newton_free_velocity(v_k[g]);
                  grain.keep_iteration_matrix();
                }
              else
                {
                  if (it == 0) // turned with the grain to its predicted position (u at v_n)
                    grain.orient_kept_matrix(grain.displacement_for(v_n[g]));
                  v_free[g] = grain.chord_free_velocity(v_k[g]);
                }
              if (it == 0 || stale[g]) // new rows (a new step) or a new matrix
                blocks_[g].condense_boundary(grain, v_free[g]), fresh_w[g] = 1;
              else
                blocks_[g].update_free(v_free[g]);
              fresh[g] = stale[g];
              stale[g] = 0;
            }
          else if (it == 0 || newton_.matrix == IterationMatrix::every_iteration)
            {
              v_free[g] = grain.newton_free_velocity(v_k[g]);
              blocks_[g].condense(grain, v_free[g]);
              fresh_w[g] = 1;
            }
          else
            {
              v_free[g] = grain.chord_free_velocity(v_k[g]);
              blocks_[g].update_free(v_free[g]);
            }
        });
      exchange([&] { share_blocks(blocks_, fresh_w, own, scene_.deformable, fe_owner_, wanted); });
      for (const std::uint32_t k : swept)
        {
          NodeContact        &c = node_contacts_[k];
          const ContactBlock &A = blocks_[c.ga];
          const unsigned      i = 2 * c.row_a;
          c.w_nn = A.W(i, i), c.w_nt = A.W(i, i + 1), c.w_tt = A.W(i + 1, i + 1);
          if (c.target == NodeContact::Target::rigid)
            {
              c.w_nn += c.hn_b.dot(c.gn_b), c.w_nt += c.hn_b.dot(c.gt_b), c.w_tt += c.ht_b.dot(c.gt_b);
            }
          else
            {
              const ContactBlock &B = blocks_[c.b];
              const unsigned      j = 2 * c.row_b;
              c.w_nn += B.W(j, j), c.w_nt += B.W(j, j + 1), c.w_tt += B.W(j + 1, j + 1);
              // The first of a mutual pair holds the coupling (the NLGS solves the pair there);
              // the mate is B's node on A's segment.
              if (c.mate != 0 && &c < &node_contacts_[c.mate - 1])
                {
                  const NodeContact &m = node_contacts_[c.mate - 1];
                  c.w_pair             = A.W(i, 2 * m.row_b) + B.W(j, 2 * m.row_a);
                }
            }
        }
      timings_.fe += seconds_since(tf);

      // Velocities = free velocities + the current impulses (warm start).
      scene_.v = v_free_rigid;
      for (const Contact &c : contacts_)
        {
          scene_.v[c.a] += c.gn_a * c.rn + c.gt_a * c.rt;
          scene_.v[c.b] += c.gn_b * c.rn + c.gt_b * c.rt;
        }
      for (const NodeContact &c : node_contacts_)
        if (c.target == NodeContact::Target::rigid)
          scene_.v[c.b] += c.gn_b * c.rn + c.gt_b * c.rt;
      for (const std::uint32_t k : swept)
        {
          const NodeContact &c = node_contacts_[k];
          blocks_[c.ga].apply(c.row_a, c.rn, c.rt);
          if (c.target == NodeContact::Target::segment)
            blocks_[c.b].apply(c.row_b, c.rn, c.rt);
        }

      // Residual of the dynamics at (v_k, r_{k-1}): v_free(v_k) + G r_{k-1} - v_k. r_{k-1}
      // already satisfies the contact law at v_k (the previous NLGS solved it on the
      // linearisation that produced v_k), so when this residual is below the tolerance the
      // step is converged without another contact solve. Without this test the loop would wait
      // for the NLGS to drift below the Newton tolerance within its own tolerance, which it may
      // never do (each call stops after one sweep).
      if (G > 0 && it > 0)
        {
          double residual = 0.;
          std::vector<Eigen::VectorXd> v_fe(v_k); // the sizes; this process fills its own grains
          std::vector<double>          r(G, 0.);
          for_owned_grains(own, scene_.deformable, fe_owner_, [&](unsigned g) {
            v_fe[g] = blocks_[g].velocity(v_free[g]);
            r[g]    = h * theta * (v_fe[g] - v_k[g]).cwiseAbs().maxCoeff() / (2. * scene_.deformable[g].radius());
          });
          for (unsigned g : own)
            {
              const double r_g = r[g];
              residual         = std::max(residual, r_g);
              // r_g is the correction the grain's dynamics asks for at fixed impulses: the
              // linearisation error left by the previous iteration's update (of size
              // last_change). A kept K^ that leaves more than kStaleRate of it is refreshed at
              // this iterate (full Newton leaves far less; more means the grain's tangent moved
              // away from the kept one). The contact impulses' own changes between NLGS calls
              // do not count here, unlike in the change of the whole iteration.
              if (kept && !fresh[g] && r_g > newton_.tolerance && r_g > kStaleRate * last_change[g])
                {
                  stale[g] = 1;
                  if (std::getenv("SOFTGRAINS_DEBUG_STALE"))
                    std::fprintf(stderr, "stale t %.5e it %u grain %u rows %zu residual %.3e last change %.3e\n", t_, it, g,
                                 blocks_[g].rows.size(), r_g, last_change[g]);
                }
            }
          exchange([&] { residual = parallel::max(residual); });
          if (residual <= newton_.tolerance && rep.converged)
            {
              newton_history_.push_back(residual);
              v_k.swap(v_fe);
              exchange([&] { share_vectors(v_k, own, scene_.deformable, fe_owner_); });
              converged = true;
              break;
            }
        }

      const auto t2 = Clock::now();
      ContactProblem problem{contacts_, node_contacts_, scene_.v, blocks_, effects_.friction, &partition_};
      rep = solver_->solve(problem);
      timings_.nlgs += seconds_since(t2);
      nlgs_exchange_seconds_ += rep.exchange_seconds;
      total_sweeps_ += rep.sweeps;
      total_updates_ += std::uint64_t(rep.sweeps) * (contacts_.size() + node_contacts_.size());
      if (G == 0)
        break;

      for_owned_grains(own, scene_.deformable, fe_owner_, [&](unsigned g) {
        const Eigen::VectorXd v_new = blocks_[g].velocity(v_free[g]);
        last_change[g] = h * theta * (v_new - v_k[g]).cwiseAbs().maxCoeff() / (2. * scene_.deformable[g].radius());
        v_k[g]         = v_new;
      });
      double change = 0.;
      for (unsigned g : own)
        {
          const double c_g = last_change[g];
          change = std::isnan(c_g) ? c_g : std::max(change, c_g); // a NaN must not be lost in the max
        }
      if (parallel::size() > 1) // MPI_MAX drops a NaN: send it as infinity
        exchange([&] { change = parallel::max(std::isnan(change) ? HUGE_VAL : change); });
      if (!std::isfinite(change))
        throw NumericalError("Newton: non-finite velocity");
      newton_history_.push_back(change);
      if (std::getenv("SOFTGRAINS_DEBUG_NEWTON"))
        std::fprintf(stderr, "t %.4e it %u change %.3e sweeps %u node contacts %zu (mutual pairs %zu) quad %.2e max %.2e\n",
                     t_, it, change, rep.sweeps, node_contacts_.size(),
                     std::size_t(std::count_if(node_contacts_.begin(), node_contacts_.end(),
                                               [](const NodeContact &c) { return c.mate != 0; })) / 2,
                     rep.quad_norm, rep.max_norm);
      if (change <= newton_.tolerance)
        {
          converged = true;
          exchange([&] { share_vectors(v_k, own, scene_.deformable, fe_owner_); });
          break;
        }
    }
  if (!converged)
    throw NumericalError("Newton did not converge in " + std::to_string(newton_.max_iterations) + " iterations");
  for (unsigned g = 0; g < G; ++g)
    scene_.deformable[g].end_step(v_k[g]);
  if (!rep.converged)
    ++capped_;
  rigid_.update_positions(h, theta);
  t_ += h;
  last_h_ = h;
  timings_.total += seconds_since(t0);
  return rep;
}

SolverReport MoreauJean::step()
{
  // Step cut: a failed attempt (inverted element, Newton not converging, K^ not positive
  // definite) is undone and its interval covered by two half steps, recursively, at most
  // max_cuts deep. The depth that worked is kept for the following steps (no attempt is wasted
  // on a size that just failed) and relaxed by one level after 20 clean steps.
  std::function<SolverReport(double, unsigned)> advance = [&](double h, unsigned depth) -> SolverReport {
    const std::vector<Vec3> q0 = scene_.q, v0 = scene_.v;
    try
      {
        return attempt(h);
      }
    catch (const NumericalError &e)
      {
        const auto *bad = dynamic_cast<const IndefiniteIterationMatrix *>(&e);
        if (bad)
          for (unsigned g = 0; g < scene_.deformable.size(); ++g)
            if (scene_.deformable[g].id() == bad->grain)
              blocker_ = int(g);
        auto give_up = [&] {
          // std::to_string prints 6 decimals: h/256 of 10 us would read "h = 0.000000 s".
          char where[160];
          std::snprintf(where, sizeof where, " at t = %.6e s after %u step cuts (h = %.3e s; 'Maximum step cuts' = %u)",
                        t_, depth, h, newton_.max_cuts);
          throw NumericalError(std::string(e.what()) + where);
        };
        if (scene_.deformable.empty())
          give_up();
        if (std::getenv("SOFTGRAINS_DEBUG_CUTS"))
          std::fprintf(stderr, "step cut at t = %.6e s, h = %.3e: %s\n", t_, h, e.what());
        scene_.q = q0;
        scene_.v = v0;
        for (DeformableGrain &g : scene_.deformable)
          g.restore_step();
        contacts_.swap(previous_);
        node_contacts_.swap(node_previous_);
        if (bad && boost_blocker())
          return advance(h, depth);
        if (depth >= newton_.max_cuts)
          give_up();
        ++cuts_;
        clean_steps_ = 0;
        level_       = std::max(level_, depth + 1);
        advance(0.5 * h, depth + 1);
        return advance(0.5 * h, depth + 1);
      }
  };
  const unsigned level = level_, n = 1u << level;
  SolverReport     rep;
  for (unsigned k = 0; k < n; ++k)
    rep = advance(time_.h / n, level);
  if (level_ > 0 && ++clean_steps_ >= 20)
    {
      // Back to the longer step, unless the grain whose K^ was not positive definite at it
      // still has an indefinite K^ there: the rotation mode of a grain under dead contact
      // loads has the stiffness -sum_i F_i.x_i (about -2 P A), which beats I / h^2 when
      // h > ~R sqrt(rho / (4 P)) (docs/design.md, "Step cuts"). Without the probe each
      // return failed and cost every grain's factorisation twice, every 20 steps.
      const double h_up = time_.h / double(1u << (level_ - 1));
      clean_steps_      = 0;
      if (blocker_ < 0 || scene_.deformable[blocker_].iteration_matrix_positive_definite(h_up, time_.theta))
        {
          --level_;
          blocker_ = -1;
        }
      else if (std::getenv("SOFTGRAINS_DEBUG_CUTS"))
        std::fprintf(stderr, "t = %.6e s: grain %d keeps h = %.3e\n", t_, blocker_, time_.h / double(1u << level_));
    }
  ++n_steps_;
  return rep;
}

bool MoreauJean::boost_blocker()
{
  // A heavier grain instead of a shorter step (docs/design.md, "Mass boost"): M + h^2 K_t turns
  // positive definite once M outweighs the negative part of h^2 K_t, local or the rotation mode.
  // The velocity is divided by the same factor, so the grain's momentum is kept and its kinetic
  // energy falls: raising the mass at fixed velocity added energy, and the packing never
  // settled (tried first, 2026-12-21). The stable states are static: masses do not enter them.
  if (!(newton_.max_boost > 1.) || blocker_ < 0)
    return false;
  double &f = boost_[blocker_];
  if (4. * f > newton_.max_boost)
    return false;
  f *= 4.;
  DeformableGrain &g = scene_.deformable[blocker_];
  g.set_mass_scale(scene_.mass_scale() * f);
  g.v *= 0.25;
  ++boosts_;
  if (std::getenv("SOFTGRAINS_DEBUG_CUTS"))
    std::fprintf(stderr, "t = %.6e s: grain %d mass x %g\n", t_, blocker_, f);
  blocker_ = -1;
  return true;
}

void MoreauJean::reset_mass_boosts()
{
  for (unsigned g = 0; g < boost_.size(); ++g)
    if (boost_[g] != 1.)
      {
        scene_.deformable[g].set_mass_scale(scene_.mass_scale());
        boost_[g] = 1.;
      }
}

bool MoreauJean::fe_follows_parts() const
{
  return parallel::size() > 1 && partition_.parts > 1 && partition_.grain_part.size() == scene_.deformable.size() &&
         !scene_.deformable.empty();
}

std::vector<unsigned> MoreauJean::fe_owners() const
{
  const unsigned        G = scene_.deformable.size();
  std::vector<unsigned> owner(G);
  for (unsigned g = 0; g < G; ++g)
    owner[g] = fe_follows_parts() ? part_process(partition_.grain_part[g], partition_.parts) : parallel::owner(g, G);
  return owner;
}

void MoreauJean::follow_parts()
{
  std::vector<unsigned> to = fe_owners(), moving;
  for (unsigned g = 0; g < to.size(); ++g)
    if (!scene_.deformable[g].distributed() && to[g] != fe_owner_[g])
      moving.push_back(g);
  if (moving.empty()) // the same on every process: the partition is
    return;
  fe_moves_ += moving.size();
  if (newton_.matrix == IterationMatrix::kept_across_steps)
    {
      // [h, theta, u if h > 0] of each moving grain from its old process, in gather order.
      std::stable_sort(moving.begin(), moving.end(), [&](unsigned a, unsigned b) { return fe_owner_[a] < fe_owner_[b]; });
      std::vector<double> mine;
      for (const unsigned g : moving)
        if (fe_owner_[g] == parallel::rank())
          pack_kept(scene_.deformable[g].kept_matrix(), mine);
      const std::vector<double> all = parallel::all_gather(mine);
      std::size_t               i   = 0;
      std::vector<std::pair<unsigned, DeformableGrain::KeptMatrix>> arriving;
      for (const unsigned g : moving)
        {
          DeformableGrain::KeptMatrix k = unpack_kept(all, i, scene_.deformable[g].n_dofs());
          if (to[g] == parallel::rank())
            arriving.emplace_back(g, std::move(k));
        }
      // The factorisations on the threads; at the same u and mass as on the old process, they
      // cannot fail where the old one did not (a failure is a bug: for_each_grain rethrows it).
      for_each_grain(unsigned(arriving.size()), [&](unsigned a) {
        scene_.deformable[arriving[a].first].restore_kept_matrix(arriving[a].second);
      });
    }
  fe_owner_.swap(to);
}

std::vector<DeformableGrain::KeptMatrix> MoreauJean::kept_matrices() const
{
  const unsigned                           G = scene_.deformable.size();
  std::vector<DeformableGrain::KeptMatrix> k(G);
  for (unsigned g = 0; g < G; ++g)
    k[g] = scene_.deformable[g].kept_matrix();
  if (parallel::size() == 1)
    return k;
  // Each grain's from its owner, the only process that factorises it.
  std::vector<double> mine;
  for (unsigned g : exchanged(owned_grains(scene_.deformable, fe_owner_), scene_.deformable))
    pack_kept(k[g], mine);
  const std::vector<double> all = parallel::all_gather(mine);
  std::size_t               i   = 0;
  for (unsigned g : gather_order(scene_.deformable, fe_owner_)) // the distributed: every process has them as they are
    k[g] = unpack_kept(all, i, scene_.deformable[g].n_dofs());
  return k;
}

void MoreauJean::save_state(BinaryOut &out) const
{
  out.put(std::uint32_t(scene_.n_bodies())), out.put(std::uint32_t(scene_.deformable.size()));
  out.put(scene_.q), out.put(scene_.v);
  out.put(scene_.mass_scale()); // format 5: before the grains, whose kept matrices hold M
  out.put(boost_), out.put(boosts_); // format 9: the grains' mass boosts, the same reason
  const std::vector<DeformableGrain::KeptMatrix> kept = kept_matrices();
  for (unsigned g = 0; g < scene_.deformable.size(); ++g)
    {
      const DeformableGrain &grain = scene_.deformable[g];
      out.put(grain.reference(0)), out.put(grain.u), out.put(grain.v);
      // Format 3: the kept iteration matrix (kept_across_steps), rebuilt on load.
      const DeformableGrain::KeptMatrix &k = kept[g];
      out.put(k.h), out.put(k.theta), out.put(k.h > 0. ? k.u : Eigen::VectorXd());
    }
  out.put(t_), out.put(n_steps_), out.put(level_), out.put(clean_steps_), out.put(cuts_), out.put(capped_);
  out.put(total_sweeps_), out.put(total_updates_), out.put(total_newton_its_), out.put(total_factorisations_),
    out.put(timings_);
  out.put(last_h_); // format 4: the warm start's impulses are of a step of this length
  out.put(std::int32_t(blocker_));
  out.put(detection_diag_); // format 7
  // The warm start of the next step needs the keys and impulses of this step's contacts only.
  out.put(std::uint64_t(contacts_.size()));
  for (const Contact &c : contacts_)
    out.put(c.a), out.put(c.b), out.put(c.rn), out.put(c.rt), out.put(c.status);
  out.put(std::uint64_t(node_contacts_.size()));
  for (const NodeContact &c : node_contacts_)
    out.put(c.ga), out.put(c.node), out.put(c.target), out.put(c.b), out.put(c.rn), out.put(c.rt), out.put(c.status);
  // Format 10: the subdomain ordering's parts of the bodies and the step of the next partition.
  out.put(std::uint32_t(partition_.parts)), out.put(partition_.body_part), out.put(partition_.grain_part);
  out.put(next_partition_step_);
}

void MoreauJean::load_state(BinaryIn &in)
{
  const auto n_bodies = in.get<std::uint32_t>(), n_deformable = in.get<std::uint32_t>();
  if (n_bodies != scene_.n_bodies() || n_deformable != scene_.deformable.size())
    throw InputError(in.source() + ": the checkpoint has " + std::to_string(n_bodies) + " bodies (" +
                     std::to_string(n_deformable) + " deformable), the case " + std::to_string(scene_.n_bodies()) +
                     " (" + std::to_string(scene_.deformable.size()) + ")");
  in.get(scene_.q), in.get(scene_.v);
  {
    const double s = in.get<double>();
    if (!(s >= 1.) || !std::isfinite(s))
      throw InputError(in.source() + ": corrupt mass scale");
    scene_.set_mass_scale(s); // before the kept matrices are rebuilt with it
    in.get(boost_), in.get(boosts_);
    if (boost_.size() != scene_.deformable.size())
      throw InputError(in.source() + ": corrupt mass boosts");
    for (unsigned g = 0; g < boost_.size(); ++g)
      {
        if (!(boost_[g] >= 1.) || !std::isfinite(boost_[g]))
          throw InputError(in.source() + ": corrupt mass boost");
        scene_.deformable[g].set_mass_scale(s * boost_[g]);
      }
  }
  // The kept matrices are rebuilt at the end, by their grains' owners only (fe_owner_ depends on
  // the checkpoint's contact parts, read last).
  std::vector<DeformableGrain::KeptMatrix> kept(scene_.deformable.size());
  for (unsigned i = 0; i < scene_.deformable.size(); ++i)
    {
      DeformableGrain &g = scene_.deformable[i];
      // u is measured from the reference configuration: it must be the one the checkpoint's
      // run was built with (the same sample, the same preparation).
      if (in.get<Vec2>() != g.reference(0))
        throw InputError(in.source() + ": grain " + std::to_string(g.id()) +
                         " was built at another reference position (another sample or preparation)");
      in.get(g.u), in.get(g.v);
      if (g.u.size() != g.n_dofs() || g.v.size() != g.n_dofs())
        throw InputError(in.source() + ": a grain's DOF count differs from the case's mesh");
      DeformableGrain::KeptMatrix &k = kept[i];
      in.get(k.h), in.get(k.theta), in.get(k.u);
      if (k.h > 0. && k.u.size() != g.n_dofs())
        throw InputError(in.source() + ": corrupt kept iteration matrix");
    }
  if (scene_.q.size() != n_bodies || scene_.v.size() != n_bodies)
    throw InputError(in.source() + ": corrupt body state");
  in.get(t_), in.get(n_steps_), in.get(level_), in.get(clean_steps_), in.get(cuts_), in.get(capped_);
  in.get(total_sweeps_), in.get(total_updates_);
  in.get(total_newton_its_);
  in.get(total_factorisations_);
  in.get(timings_);
  in.get(last_h_);
  blocker_ = in.get<std::int32_t>();
  in.get(detection_diag_);
  if (blocker_ < -1 || blocker_ >= int(scene_.deformable.size()))
    throw InputError(in.source() + ": corrupt step state");
  contacts_.resize(in.count(8));
  for (Contact &c : contacts_)
    in.get(c.a), in.get(c.b), in.get(c.rn), in.get(c.rt), in.get(c.status);
  node_contacts_.resize(in.count(8));
  for (NodeContact &c : node_contacts_)
    in.get(c.ga), in.get(c.node), in.get(c.target), in.get(c.b), in.get(c.rn), in.get(c.rt), in.get(c.status);
  partition_        = ContactPartition();
  partition_.parts  = in.get<std::uint32_t>();
  in.get(partition_.body_part), in.get(partition_.grain_part);
  in.get(next_partition_step_);
  const bool parts_ok = partition_.parts < 2 || (partition_.body_part.size() == scene_.v.size() &&
                                                 partition_.grain_part.size() == scene_.deformable.size());
  for (const std::uint32_t q : partition_.body_part)
    if (q >= partition_.parts)
      throw InputError(in.source() + ": corrupt contact partition");
  for (const std::uint32_t q : partition_.grain_part)
    if (q >= partition_.parts)
      throw InputError(in.source() + ": corrupt contact partition");
  if (!parts_ok)
    throw InputError(in.source() + ": corrupt contact partition");
  // The FE owners: those of the partition's parts when the contact solve is split (follow_parts),
  // contiguous blocks otherwise; each rebuilds its grains' kept matrices (the same numbers as
  // when they were kept), the distributed grains' on every process together, in index order.
  const unsigned G = scene_.deformable.size();
  fe_owner_        = fe_owners();
  std::vector<unsigned> own;
  for (unsigned g = 0; g < G; ++g)
    if (scene_.deformable[g].distributed())
      scene_.deformable[g].restore_kept_matrix(kept[g]);
    else if (fe_owner_[g] == parallel::rank())
      own.push_back(g);
    else
      scene_.deformable[g].drop_iteration_matrix(); // another's: follow_parts brings it if it moves here
  // A failure (a checkpoint that does not fit the case) stops every process alike.
  std::string failed;
  try
    {
      for_each_grain(unsigned(own.size()), [&](unsigned k) { scene_.deformable[own[k]].restore_kept_matrix(kept[own[k]]); });
    }
  catch (const std::exception &e)
    {
      failed = e.what();
    }
  if (parallel::max(failed.empty() ? 0. : 1.) > 0.)
    throw InputError(in.source() + ": a kept iteration matrix could not be rebuilt" +
                     (failed.empty() ? std::string(" (on another process)") : ": " + failed));
}
} // namespace softgrains
