#include <softgrains/contact/signorini_coulomb.h>
#include <softgrains/core/interrupt.h>
#include <softgrains/core/parallel.h>
#include <softgrains/nscd/contact_partition.h>
#include <softgrains/nscd/nlgs_solver.h>

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>

#include <deal.II/base/parameter_handler.h>

namespace softgrains
{
namespace
{
struct SweepNorms
{
  double sum_dr2 = 0., sum_r2 = 0., sum_r = 0., max_dr = 0.; ///< max_dr holds |dr|^2 until the sweep ends
  unsigned active = 0;

  /// One contact's update (dn, dt) and new impulse (rn, rt).
  void add(double dn, double dt, double rn, double rt)
  {
    const double d2 = dn * dn + dt * dt, r2 = rn * rn + rt * rt;
    sum_dr2 += d2;
    max_dr = std::max(max_dr, d2);
    sum_r2 += r2;
    sum_r += std::sqrt(r2);
    active += (rn > 0.);
  }
  void merge(const SweepNorms &o)
  {
    sum_dr2 += o.sum_dr2, sum_r2 += o.sum_r2, sum_r += o.sum_r, max_dr = std::max(max_dr, o.max_dr);
    active += o.active;
  }
  /// Frictionless update: no tangential part, no square root.
  void add_normal(double dn, double rn)
  {
    sum_dr2 += dn * dn;
    max_dr = std::max(max_dr, dn * dn);
    sum_r2 += rn * rn;
    sum_r += rn;
    active += (rn > 0.);
  }
};

/// r + omega (r_local - r) back in the cone: r_n >= 0, |r_t| <= mu r_n (successive
/// over-relaxation; only compiled into the Relax kernels, so omega = 1 runs the plain update).
inline void relax(double omega, double mu, double rn_old, double rt_old, double &rn, double &rt)
{
  rn = std::max(0., rn_old + omega * (rn - rn_old));
  rt = std::clamp(rt_old + omega * (rt - rt_old), -mu * rn, mu * rn);
}
inline double relax_normal(double omega, double rn_old, double rn)
{
  return std::max(0., rn_old + omega * (rn - rn_old));
}

/// One rigid contact's exact local solve and the bodies' velocity update.
template <bool Friction, bool Relax>
__attribute__((always_inline)) inline void update_rigid(Contact &c, std::vector<Vec3> &v, SweepNorms &s, double omega)
{
  Vec3 &va = v[c.a];
  Vec3 &vb = v[c.b];
  if constexpr (Friction)
    {
      const double un = c.hn_a.dot(va) + c.hn_b.dot(vb) + c.gap_term - (c.w_nn * c.rn + c.w_nt * c.rt);
      const double ut = c.ht_a.dot(va) + c.ht_b.dot(vb) - (c.w_nt * c.rn + c.w_tt * c.rt);
      double rn, rt;
      c.status = solve_signorini_coulomb(un, ut, c.w_nn, c.w_nt, c.w_tt, c.mu, rn, rt);
      if constexpr (Relax)
        relax(omega, c.mu, c.rn, c.rt, rn, rt);
      const double dn = rn - c.rn, dt = rt - c.rt;
      if (dn != 0. || dt != 0.)
        {
          va += c.gn_a * dn + c.gt_a * dt;
          vb += c.gn_b * dn + c.gt_b * dt;
        }
      c.rn = rn;
      c.rt = rt;
      s.add(dn, dt, rn, rt);
    }
  else
    {
      const double un = c.hn_a.dot(va) + c.hn_b.dot(vb) + c.gap_term - c.w_nn * c.rn;
      double rn = solve_signorini(un, c.w_nn);
      if constexpr (Relax)
        rn = relax_normal(omega, c.rn, rn);
      const double dn = rn - c.rn;
      if (dn != 0.)
        {
          va += c.gn_a * dn;
          vb += c.gn_b * dn;
        }
      c.rn     = rn;
      c.status = rn > 0. ? ContactStatus::stick : ContactStatus::open;
      s.add_normal(dn, rn);
    }
}

template <bool Friction, bool Relax>
void sweep_range(Contact *first, Contact *last, std::vector<Vec3> &v, SweepNorms &s, double omega)
{
  for (Contact *it = first; it != last; ++it)
    update_rigid<Friction, Relax>(*it, v, s, omega);
}

/// The contacts at `indices` (a part's or the interface's, ContactPartition), in that order.
template <bool Friction, bool Relax>
void sweep_list(std::vector<Contact> &contacts, const std::vector<std::uint32_t> &indices, std::vector<Vec3> &v,
                SweepNorms &s, double omega)
{
  for (const std::uint32_t i : indices)
    update_rigid<Friction, Relax>(contacts[i], v, s, omega);
}

template <bool Friction, bool Relax>
void sweep(std::vector<Contact> &contacts, std::vector<Vec3> &v, SweepNorms &s, double omega)
{
  sweep_range<Friction, Relax>(contacts.data(), contacts.data() + contacts.size(), v, s, omega);
}

/// Contacts grouped by colour: no two contacts of a colour share a body, so a colour's updates
/// are independent and run in parallel; contacts on a body with many of them (a wall) and any
/// beyond 64 colours form a last group swept serially. Built greedily in detection order.
struct Colouring
{
  std::vector<std::uint32_t> order;  ///< contact indices, colour by colour, the serial group last
  std::vector<std::size_t>   start;  ///< start[k]: first position of colour k; start.back(): the serial group
  std::vector<std::size_t>   chunk0; ///< first chunk of each colour (fixed chunks: thread-independent sums)
  std::size_t                chunks = 0;
};
constexpr std::size_t kChunk         = 256;
constexpr unsigned    kSharedContacts = 16; ///< a body with more contacts than this is swept serially

Colouring colour(const std::vector<Contact> &contacts)
{
  std::uint32_t n_bodies = 0;
  for (const Contact &c : contacts)
    n_bodies = std::max({n_bodies, c.a + 1, c.b + 1});
  std::vector<unsigned> degree(n_bodies, 0);
  for (const Contact &c : contacts)
    ++degree[c.a], ++degree[c.b];
  std::vector<std::uint64_t> used(n_bodies, 0);
  std::vector<int>           col(contacts.size(), -1);
  int                        n_col = 0;
  for (std::size_t i = 0; i < contacts.size(); ++i)
    {
      const Contact &c = contacts[i];
      if (degree[c.a] > kSharedContacts || degree[c.b] > kSharedContacts)
        continue;
      const std::uint64_t taken = used[c.a] | used[c.b];
      if (taken == ~std::uint64_t(0))
        continue;
      const int k = __builtin_ctzll(~taken);
      used[c.a] |= std::uint64_t(1) << k, used[c.b] |= std::uint64_t(1) << k;
      col[i] = k, n_col = std::max(n_col, k + 1);
    }
  Colouring out;
  out.start.assign(n_col + 1, 0);
  for (const int k : col)
    if (k >= 0)
      ++out.start[k + 1];
  for (int k = 0; k < n_col; ++k)
    out.start[k + 1] += out.start[k];
  out.order.resize(contacts.size());
  std::vector<std::size_t> fill(out.start.begin(), out.start.end() - 1);
  std::size_t              serial = out.start.back();
  for (std::size_t i = 0; i < contacts.size(); ++i)
    out.order[col[i] >= 0 ? fill[col[i]]++ : serial++] = std::uint32_t(i);
  out.chunk0.resize(n_col);
  for (int k = 0; k < n_col; ++k)
    out.chunk0[k] = out.chunks, out.chunks += (out.start[k + 1] - out.start[k] + kChunk - 1) / kChunk;
  return out;
}

/// One sweep of contacts stored in colour order (Colouring::order applied): each colour in
/// parallel over fixed chunks, then the serial group. The norms are summed chunk by chunk in
/// a fixed order, so the result does not depend on the number of threads.
template <bool Friction, bool Relax>
void coloured_sweep(std::vector<Contact> &w, const Colouring &col, std::vector<Vec3> &v, SweepNorms &s, double omega,
                    std::vector<SweepNorms> &chunk)
{
  chunk.assign(col.chunks, SweepNorms());
  const std::size_t n_col = col.chunk0.size();
#pragma omp parallel if (w.size() >= 4 * kChunk)
  for (std::size_t k = 0; k < n_col; ++k)
    {
      const std::size_t b = col.start[k], e = col.start[k + 1];
      const long        n = long((e - b + kChunk - 1) / kChunk);
#pragma omp for schedule(static)
      for (long q = 0; q < n; ++q)
        {
          Contact *first = w.data() + b + std::size_t(q) * kChunk;
          sweep_range<Friction, Relax>(first, std::min(first + kChunk, w.data() + e), v, chunk[col.chunk0[k] + q], omega);
        }
    }
  for (const SweepNorms &c : chunk)
    s.merge(c);
  sweep_range<Friction, Relax>(w.data() + col.start.back(), w.data() + w.size(), v, s, omega);
}

/// A frictionless mutual pair (c, m) solved as one 2x2 problem (solve_signorini_pair), so that
/// Gauss-Seidel does not have to find the split of two nearly identical rows one contact at a
/// time (docs/design.md, "Mutual node-to-segment pairs").
template <bool Relax>
void solve_pair(NodeContact &c, NodeContact &m, std::vector<ContactBlock> &blocks, SweepNorms &s, double omega)
{
  ContactBlock &A = blocks[c.ga], &B = blocks[c.b]; // m is B's node on A's segment
  const double  q1 = A.u(2 * c.row_a) + B.u(2 * c.row_b) + c.gap_term - c.w_nn * c.rn - c.w_pair * m.rn;
  const double  q2 = B.u(2 * m.row_a) + A.u(2 * m.row_b) + m.gap_term - c.w_pair * c.rn - m.w_nn * m.rn;
  double        r1, r2;
  solve_signorini_pair(q1, q2, c.w_nn, c.w_pair, m.w_nn, r1, r2);
  if constexpr (Relax)
    r1 = relax_normal(omega, c.rn, r1), r2 = relax_normal(omega, m.rn, r2);
  const double d1 = r1 - c.rn, d2 = r2 - m.rn;
  if (d1 != 0.)
    A.apply_normal(c.row_a, d1), B.apply_normal(c.row_b, d1);
  if (d2 != 0.)
    B.apply_normal(m.row_a, d2), A.apply_normal(m.row_b, d2);
  c.rn = r1, m.rn = r2;
  c.status = r1 > 0. ? ContactStatus::stick : ContactStatus::open;
  m.status = r2 > 0. ? ContactStatus::stick : ContactStatus::open;
  s.add_normal(d1, r1);
  s.add_normal(d2, r2);
}

/// Node contact i's exact local solve (with its mate's, a mutual pair) and the blocks' update.
template <bool Friction, bool Relax>
__attribute__((always_inline)) inline void update_node(std::vector<NodeContact> &contacts, std::size_t i,
                                                      std::vector<Vec3> &v,
                        std::vector<ContactBlock> &blocks, SweepNorms &s, bool mutual_pairs, double omega)
{
  NodeContact &c = contacts[i];
  if constexpr (!Friction)
    if (mutual_pairs && c.mate != 0)
      {
        if (c.mate - 1 > i) // the second of the pair is solved with the first
          solve_pair<Relax>(c, contacts[c.mate - 1], blocks, s, omega);
        return;
      }
  ContactBlock &A  = blocks[c.ga];
  const bool    rb = c.target == NodeContact::Target::rigid;
  double        un = A.u(2 * c.row_a) + c.gap_term - (c.w_nn * c.rn + c.w_nt * c.rt);
  double        ut = A.u(2 * c.row_a + 1) - (c.w_nt * c.rn + c.w_tt * c.rt);
  if (rb)
    {
      un += c.hn_b.dot(v[c.b]);
      ut += c.ht_b.dot(v[c.b]);
    }
  else
    {
      un += blocks[c.b].u(2 * c.row_b);
      ut += blocks[c.b].u(2 * c.row_b + 1);
    }
  double rn, rt = 0.;
  if constexpr (Friction)
    {
      c.status = solve_signorini_coulomb(un, ut, c.w_nn, c.w_nt, c.w_tt, c.mu, rn, rt);
      if constexpr (Relax)
        relax(omega, c.mu, c.rn, c.rt, rn, rt);
    }
  else
    {
      rn = solve_signorini(un, c.w_nn);
      if constexpr (Relax)
        rn = relax_normal(omega, c.rn, rn);
      c.status = rn > 0. ? ContactStatus::stick : ContactStatus::open;
    }
  const double dn = rn - c.rn, dt = rt - c.rt;
  if (dn != 0. || dt != 0.)
    {
      if constexpr (Friction)
        A.apply(c.row_a, dn, dt);
      else
        A.apply_normal(c.row_a, dn);
      if (rb)
        v[c.b] += c.gn_b * dn + c.gt_b * dt;
      else if constexpr (Friction)
        blocks[c.b].apply(c.row_b, dn, dt);
      else
        blocks[c.b].apply_normal(c.row_b, dn);
    }
  c.rn = rn;
  c.rt = rt;
  s.add(dn, dt, rn, rt);
}

template <bool Friction, bool Relax>
void sweep(std::vector<NodeContact> &contacts, std::vector<Vec3> &v, std::vector<ContactBlock> &blocks, SweepNorms &s,
           bool mutual_pairs, double omega)
{
  for (std::size_t i = 0; i < contacts.size(); ++i)
    update_node<Friction, Relax>(contacts, i, v, blocks, s, mutual_pairs, omega);
}

/// The node contacts at `indices`, in that order (the two of a mutual pair join the same two
/// grains: they are in the same list).
template <bool Friction, bool Relax>
void sweep_list(std::vector<NodeContact> &contacts, const std::vector<std::uint32_t> &indices, std::vector<Vec3> &v,
                std::vector<ContactBlock> &blocks, SweepNorms &s, bool mutual_pairs, double omega)
{
  for (const std::uint32_t i : indices)
    update_node<Friction, Relax>(contacts, i, v, blocks, s, mutual_pairs, omega);
}
/// Whether this process sweeps part q of K: contiguous blocks of parts in rank order.
inline bool owns_part(unsigned q, unsigned K) { return part_process(q, K) == parallel::rank(); }

/// A solve's working copy in the subdomain ordering: this process's parts' rigid contacts
/// stored part by part in sweep order (each part's interior contacts, then its contacts with
/// walls), then the interface's; the rigid velocities laid out by ContactPartition::velocity_slot.
/// Each part's contacts and bodies are then contiguous in memory: sequential reads, and threads
/// sweeping different parts write to different cache lines (the global lists interleave the
/// parts' bodies and contacts: two threads sweeping them in place slowed the 1000-disk
/// quickstart 2.2x against one). The node contacts stay in place (they touch grains' blocks
/// and walls, which keep their indices). Built once per solve, copied back at the end.
struct SubdomainWork
{
  const ContactPartition     &P;
  std::vector<unsigned>       mine;     ///< this process's parts
  std::size_t                 work = 0; ///< its interior contacts
  std::vector<Contact>        rigid;    ///< the copy, a and b in velocity slots
  std::vector<std::uint32_t>  source;   ///< rigid[k] is contacts[source[k]]
  std::vector<std::size_t>    interior_end, passive_end; ///< per own part (index into mine): ends in rigid
  std::size_t                 interface_begin = 0;
  std::vector<Vec3>           v;        ///< velocities by slot
  std::vector<SweepNorms>     norms;    ///< per part, one sweep's
  std::size_t                 expected = 0; ///< values of a sweep's all-gather
  std::vector<double>         send;

  SubdomainWork(const ContactPartition &P_, const std::vector<Contact> &contacts, const std::vector<Vec3> &v_global,
                const std::vector<ContactBlock> &blocks)
    : P(P_), norms(P_.parts)
  {
    const unsigned K = P.parts;
    for (unsigned q = 0; q < K; ++q)
      if (owns_part(q, K))
        mine.push_back(q), work += P.rigid[q].size() + P.node[q].size();
    const std::vector<std::uint32_t> &slot = P.velocity_slot;
    auto copy = [&](const std::vector<std::uint32_t> &list) {
      for (const std::uint32_t i : list)
        {
          Contact c = contacts[i];
          c.a = slot[c.a], c.b = slot[c.b];
          rigid.push_back(c), source.push_back(i);
        }
    };
    for (const unsigned q : mine)
      {
        copy(P.rigid[q]);
        interior_end.push_back(rigid.size());
        copy(P.rigid_passive[q]);
        passive_end.push_back(rigid.size());
      }
    interface_begin = rigid.size();
    copy(P.rigid_interface);
    v.resize(v_global.size());
    for (std::size_t b = 0; b < v_global.size(); ++b)
      v[slot[b]] = v_global[b];
    for (unsigned q = 0; q < K; ++q)
      {
        expected += 5 + 3 * P.boundary_bodies[q].size();
        for (const std::uint32_t g : P.boundary_grains[q])
          expected += 4 * blocks[g].rows.size();
      }
  }

  /// The impulses and velocities back into the global lists.
  void copy_back(std::vector<Contact> &contacts, std::vector<Vec3> &v_global) const
  {
    for (std::size_t k = 0; k < rigid.size(); ++k)
      {
        Contact &c = contacts[source[k]];
        c.rn = rigid[k].rn, c.rt = rigid[k].rt, c.status = rigid[k].status;
      }
    for (std::size_t b = 0; b < v_global.size(); ++b)
      v_global[b] = v[P.velocity_slot[b]];
  }

  /// Own part m (index into mine): its interior contacts, then (passive = true) those with walls.
  template <bool Friction, bool Relax>
  void sweep_part(std::size_t m, bool passive, std::vector<NodeContact> &nodes, std::vector<ContactBlock> &blocks,
                  SweepNorms &n, bool mutual_pairs, double omega)
  {
    const unsigned    q     = mine[m];
    const std::size_t begin = passive ? interior_end[m] : m == 0 ? 0 : passive_end[m - 1];
    const std::size_t end   = passive ? passive_end[m] : interior_end[m];
    sweep_range<Friction, Relax>(rigid.data() + begin, rigid.data() + end, v, n, omega);
    sweep_list<Friction, Relax>(nodes, passive ? P.node_passive[q] : P.node[q], v, blocks, n, mutual_pairs, omega);
  }
};

/// One sweep in the subdomain ordering (ContactPartition; docs/design.md, "MPI: the contact
/// solve in subdomains"): this process's parts' contacts, each part's in list order and its
/// contacts with walls of imposed velocity after them (parts share no other body: the order
/// among them does not matter, and the threads sweep them side by side); one all-gather of every part's sweep norms and
/// of the states of its bodies and grains on the interface; then the interface contacts, swept
/// alike by every process from those states. The norms are merged in part order, so the sweep
/// gives the same numbers at any process count, and every process stops at the same sweep.
template <bool Friction, bool Relax>
void subdomain_sweep(SubdomainWork &W, std::vector<NodeContact> &nodes, std::vector<ContactBlock> &blocks,
                     SweepNorms &s, bool mutual_pairs, double omega, double &exchange_seconds)
{
  const ContactPartition &P      = W.P;
  const unsigned          K      = P.parts;
  const long              n_mine = long(W.mine.size());
  // This process's parts on its threads: they share no body (the walls' contacts come after).
  // Without a parallel region when there is nothing to share (even a one-thread region costs
  // about a microsecond, against a few for a small part's sweep).
  auto interior = [&](long m) {
    // A local accumulator (registers, and no false sharing between threads), stored at the end.
    SweepNorms n;
    W.sweep_part<Friction, Relax>(std::size_t(m), false, nodes, blocks, n, mutual_pairs, omega);
    W.norms[W.mine[std::size_t(m)]] = n;
  };
  if (P.threads_ok && n_mine > 1 && W.work >= 1024 && omp_get_max_threads() > 1)
    {
#pragma omp parallel for schedule(dynamic, 1)
      for (long m = 0; m < n_mine; ++m)
        interior(m);
    }
  else
    for (long m = 0; m < n_mine; ++m)
      interior(m);
  for (std::size_t m = 0; m < W.mine.size(); ++m)
    {
      SweepNorms n = W.norms[W.mine[m]];
      W.sweep_part<Friction, Relax>(m, true, nodes, blocks, n, mutual_pairs, omega);
      W.norms[W.mine[m]] = n;
    }
  std::vector<Vec3>                &v    = W.v;
  const std::vector<std::uint32_t> &slot = P.velocity_slot;
  if (parallel::size() > 1)
    {
      std::vector<double> &send = W.send;
      send.clear();
      for (const unsigned q : W.mine)
        {
          const SweepNorms &n = W.norms[q];
          send.insert(send.end(), {n.sum_dr2, n.sum_r2, n.sum_r, n.max_dr, double(n.active)});
          for (const std::uint32_t b : P.boundary_bodies[q])
            send.insert(send.end(), v[slot[b]].data(), v[slot[b]].data() + 3);
          for (const std::uint32_t g : P.boundary_grains[q])
            {
              const ContactBlock &B = blocks[g];
              send.insert(send.end(), B.u.data(), B.u.data() + B.u.size());
              send.insert(send.end(), B.r.data(), B.r.data() + B.r.size());
            }
        }
      const auto                t0  = std::chrono::steady_clock::now();
      const std::vector<double> all = parallel::all_gather(send);
      if (all.size() != W.expected)
        throw std::logic_error("subdomain NLGS: the processes' contact partitions differ (" +
                               std::to_string(all.size()) + " values received, " + std::to_string(W.expected) +
                               " expected)");
      std::size_t k = 0;
      for (unsigned q = 0; q < K; ++q)
        {
          const bool other = !owns_part(q, K);
          SweepNorms &n    = W.norms[q];
          n.sum_dr2 = all[k], n.sum_r2 = all[k + 1], n.sum_r = all[k + 2], n.max_dr = all[k + 3];
          n.active = unsigned(all[k + 4]);
          k += 5;
          for (const std::uint32_t b : P.boundary_bodies[q])
            {
              if (other)
                v[slot[b]] = Eigen::Map<const Vec3>(all.data() + k);
              k += 3;
            }
          for (const std::uint32_t g : P.boundary_grains[q])
            {
              ContactBlock &B = blocks[g];
              const auto    m = Eigen::Index(2 * B.rows.size());
              if (other)
                {
                  B.u = Eigen::Map<const Eigen::VectorXd>(all.data() + k, m);
                  B.r = Eigen::Map<const Eigen::VectorXd>(all.data() + k + m, m);
                }
              k += 2 * m;
            }
        }
      exchange_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
  for (const SweepNorms &n : W.norms) // in part order: the same sums at any process count
    s.merge(n);
  sweep_range<Friction, Relax>(W.rigid.data() + W.interface_begin, W.rigid.data() + W.rigid.size(), v, s, omega);
  sweep_list<Friction, Relax>(nodes, P.node_interface, v, blocks, s, mutual_pairs, omega);
}

/// After the last subdomain sweep: every part's impulses and the velocities of its bodies off
/// the interface from the process that swept it to all, so that every process leaves the solve
/// with the same impulses and rigid velocities, bit for bit (the interface bodies already
/// agree); every grain's r is summed again from the impulses (at any process count, so that r
/// is the same numbers at any count). A grain's u is up to date only on its part's process (the
/// callers build u anew before each solve).
void finish_subdomains(const ContactPartition &P, std::vector<Contact> &contacts, std::vector<NodeContact> &nodes,
                       std::vector<Vec3> &v, std::vector<ContactBlock> &blocks, double &exchange_seconds)
{
  const auto     t0 = std::chrono::steady_clock::now();
  const unsigned K  = P.parts;
  if (parallel::size() > 1)
    {
      std::vector<double> send;
      for (unsigned q = 0; q < K; ++q)
        if (owns_part(q, K))
          {
            for (const auto *list : {&P.rigid[q], &P.rigid_passive[q]})
              for (const std::uint32_t i : *list)
                send.insert(send.end(), {contacts[i].rn, contacts[i].rt, double(contacts[i].status)});
            for (const auto *list : {&P.node[q], &P.node_passive[q]})
              for (const std::uint32_t i : *list)
                send.insert(send.end(), {nodes[i].rn, nodes[i].rt, double(nodes[i].status)});
            for (const std::uint32_t b : P.inner_bodies[q])
              send.insert(send.end(), v[b].data(), v[b].data() + 3);
          }
      const std::vector<double> all      = parallel::all_gather(send);
      std::size_t               expected = 0;
      for (unsigned q = 0; q < K; ++q)
        expected += 3 * (P.rigid[q].size() + P.rigid_passive[q].size() + P.node[q].size() + P.node_passive[q].size() +
                         P.inner_bodies[q].size());
      if (all.size() != expected)
        throw std::logic_error("subdomain NLGS: the processes' contact partitions differ at the end of the solve");
      std::size_t k = 0;
      for (unsigned q = 0; q < K; ++q)
        {
          const bool other = !owns_part(q, K);
          for (const auto *list : {&P.rigid[q], &P.rigid_passive[q]})
            for (const std::uint32_t i : *list)
              {
                if (other)
                  contacts[i].rn = all[k], contacts[i].rt = all[k + 1],
                  contacts[i].status = ContactStatus(int(all[k + 2]));
                k += 3;
              }
          for (const auto *list : {&P.node[q], &P.node_passive[q]})
            for (const std::uint32_t i : *list)
              {
                if (other)
                  nodes[i].rn = all[k], nodes[i].rt = all[k + 1], nodes[i].status = ContactStatus(int(all[k + 2]));
                k += 3;
              }
          for (const std::uint32_t b : P.inner_bodies[q])
            {
              if (other)
                v[b] = Eigen::Map<const Vec3>(all.data() + k);
              k += 3;
            }
        }
    }
  for (ContactBlock &B : blocks) // sized anew: a grain whose block this process never had (MoreauJean's `wanted`)
    B.r = Eigen::VectorXd::Zero(2 * Eigen::Index(B.rows.size()));
  for (const NodeContact &c : nodes)
    {
      ContactBlock &A = blocks[c.ga];
      A.r(2 * c.row_a) += c.rn, A.r(2 * c.row_a + 1) += c.rt;
      if (c.target == NodeContact::Target::segment)
        {
          ContactBlock &B = blocks[c.b];
          B.r(2 * c.row_b) += c.rn, B.r(2 * c.row_b + 1) += c.rt;
        }
    }
  exchange_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// SOFTGRAINS_DEBUG_NLGS: the node contacts of a call that reached the sweep cap whose impulses
/// changed most in its last sweep, with their impulses over the last three sweeps (r2, r1, now).
void print_capped_call(const std::vector<NodeContact> &contacts, const std::vector<double> &r2,
                       const std::vector<double> &r1, const SolverReport &rep, double max_tolerance)
{
  double   mean   = 0.;
  unsigned active = 0;
  for (const NodeContact &c : contacts)
    mean += c.rn, active += (c.rn > 0.);
  mean /= std::max(1u, active);
  std::vector<std::size_t> idx(contacts.size());
  std::iota(idx.begin(), idx.end(), 0);
  auto d = [&](std::size_t i) { return std::abs(contacts[i].rn - r1[i]); };
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return d(a) > d(b); });
  const auto over = std::count_if(idx.begin(), idx.end(), [&](std::size_t i) { return d(i) > max_tolerance * mean; });
  std::cerr << "NLGS cap: " << contacts.size() << " node contacts, " << active << " active, mean rn " << mean << ", quad "
            << rep.quad_norm << ", max " << rep.max_norm << ", " << over << " contacts above the max-norm tolerance\n";
  for (std::size_t k = 0; k < std::min<std::size_t>(8, idx.size()); ++k)
    {
      const std::size_t  i = idx[k];
      const NodeContact &c = contacts[i];
      std::cerr << "  #" << i << " grain " << c.ga << " node " << c.node
                << (c.target == NodeContact::Target::segment ? " on grain " : " on rigid ") << c.b << " seg " << c.node0
                << "-" << c.node1 << " xi " << c.xi << " gap " << c.gap << " w_nn " << c.w_nn << " rn " << r2[i]
                << " -> " << r1[i] << " -> " << c.rn << " mate " << (c.mate ? long(c.mate) - 1 : -1) << " w_pair "
                << c.w_pair << "\n";
    }
}
} // namespace

SolverReport NlgsSolver::solve(std::vector<Contact> &contacts, std::vector<Vec3> &v, bool friction) const
{
  std::vector<NodeContact>  none;
  std::vector<ContactBlock> no_blocks;
  return solve(contacts, none, v, no_blocks, friction);
}

SolverReport NlgsSolver::solve(std::vector<Contact> &contacts, std::vector<NodeContact> &node_contacts,
                             std::vector<Vec3> &v, std::vector<ContactBlock> &blocks, bool friction,
                             const ContactPartition *partition) const
{
  SolverReport rep;
  if (contacts.empty() && node_contacts.empty())
    return rep;
  rep.converged = false;
  // Debug aid (SOFTGRAINS_DEBUG_NLGS): a call that reaches the sweep cap prints its worst node
  // contacts, from their impulses over the last three sweeps (snapshots only then: no cost otherwise).
  static const bool debug = std::getenv("SOFTGRAINS_DEBUG_NLGS") != nullptr;
  std::vector<double> r2, r1; // rn two sweeps and one sweep before the last
  // Coloured ordering: the rigid contacts are swept in a copy stored colour by colour, copied
  // back at the end (the list stays in detection order for the warm start).
  const bool              coloured = settings_.coloured && !contacts.empty();
  Colouring               col;
  std::vector<Contact>    work;
  std::vector<SweepNorms> chunk;
  if (coloured)
    {
      col = colour(contacts);
      work.resize(contacts.size());
      for (std::size_t p = 0; p < col.order.size(); ++p)
        work[p] = contacts[col.order[p]];
    }
  std::vector<Contact> &rigid = coloured ? work : contacts;
  auto rigid_sweep = [&](auto friction_tag, auto relax_tag, SweepNorms &s, double w) {
    constexpr bool F = decltype(friction_tag)::value, R = decltype(relax_tag)::value;
    if (coloured)
      coloured_sweep<F, R>(rigid, col, v, s, w, chunk);
    else
      sweep<F, R>(rigid, v, s, w);
  };
  using T = std::true_type;
  using N = std::false_type;
  // nlgs-newton: frictionless rigid contacts get an active-set Newton correction every
  // `interval` sweeps while the sweeps have not converged.
  std::unique_ptr<NewtonCorrection> newton;
  if (settings_.newton && !friction && !rigid.empty())
    newton = std::make_unique<NewtonCorrection>(settings_.newton_settings);
  // Ordering = subdomains, with a partition of the contacts: the subdomain sweep.
  const bool                   split = partition != nullptr && partition->parts > 1 && !coloured && !newton;
  std::optional<SubdomainWork> sub;
  if (split)
    sub.emplace(*partition, contacts, v, blocks);
  auto full_sweep = [&](auto friction_tag, auto relax_tag, SweepNorms &s, double w) {
    constexpr bool F = decltype(friction_tag)::value, R = decltype(relax_tag)::value;
    if (split)
      subdomain_sweep<F, R>(*sub, node_contacts, blocks, s, settings_.mutual_pairs, w, rep.exchange_seconds);
    else
      {
        rigid_sweep(friction_tag, relax_tag, s, w);
        sweep<F, R>(node_contacts, v, blocks, s, settings_.mutual_pairs, w);
      }
  };
  std::optional<std::chrono::steady_clock::time_point> signal_seen; // a SIGINT/SIGTERM during this solve
  for (rep.sweeps = 1; rep.sweeps <= settings_.max_sweeps; ++rep.sweeps)
    {
      // Every 16 sweeps: under MPI the flag is a collective (interrupt_requested), and the
      // processes sweep alike, so they all ask at the same sweeps.
      if (rep.sweeps % 16 == 1 && interrupt_requested())
        {
          // The driver answers the signal after the step; a step still solving long after it
          // is dropped (core/interrupt.h), the state as of the last checkpoint.
          const auto now = std::chrono::steady_clock::now();
          if (!signal_seen)
            signal_seen = now;
          else if (parallel::max(std::chrono::duration<double>(now - *signal_seen).count()) > interrupt_grace_seconds)
            throw Interrupted("interrupted: a step's contact solve (" + std::to_string(contacts.size() + node_contacts.size()) +
                                " contacts) was still running " + std::to_string(int(interrupt_grace_seconds)) +
                                " s after the signal, at sweep " + std::to_string(rep.sweeps) +
                                "; that step is dropped (the outputs so far are complete; a checkpoint, if the run "
                                "wrote one, holds the state before it)");
        }
      if (newton && rep.sweeps > 1 && (rep.sweeps - 1) % settings_.newton_settings.interval == 0 &&
          newton->stats().tried < settings_.newton_settings.max_corrections)
        newton->correct(rigid, v);
      if (debug && rep.sweeps + 2 >= settings_.max_sweeps)
        {
          r2.swap(r1);
          r1.resize(node_contacts.size());
          for (std::size_t i = 0; i < node_contacts.size(); ++i)
            r1[i] = node_contacts[i].rn;
        }
      SweepNorms   s;
      const double w = settings_.relaxation;
      if (w != 1.)
        {
          if (friction)
            full_sweep(T(), T(), s, w);
          else
            full_sweep(N(), T(), s, w);
        }
      else if (friction)
        full_sweep(T(), N(), s, w);
      else
        full_sweep(N(), N(), s, w);
      s.max_dr = std::sqrt(s.max_dr);
      if (s.sum_r2 == 0.)
        {
          rep.quad_norm = rep.max_norm = 0.;
          if (s.sum_dr2 == 0.)
            {
              rep.converged = true;
              break;
            }
          continue;
        }
      rep.quad_norm = std::sqrt(s.sum_dr2 / s.sum_r2);
      rep.max_norm  = s.max_dr / (s.sum_r / std::max(1u, s.active));
      if (!std::isfinite(rep.quad_norm))
        throw NumericalError("NLGS: non-finite impulse after sweep " + std::to_string(rep.sweeps) +
                             " (check the time step and the masses)");
      if (rep.quad_norm <= settings_.tolerance && rep.max_norm <= settings_.max_tolerance)
        {
          rep.converged = true;
          break;
        }
    }
  rep.sweeps = std::min(rep.sweeps, settings_.max_sweeps);
  static const bool debug_newton = std::getenv("SOFTGRAINS_DEBUG_CORRECTION") != nullptr;
  if (newton && debug_newton)
    std::fprintf(stderr, "solve: %zu contacts, %u sweeps, %u corrections tried, %u accepted, %.2e s\n", rigid.size(),
                 rep.sweeps, newton->stats().tried, newton->stats().accepted, newton->stats().seconds);
  if (split)
    {
      sub->copy_back(contacts, v);
      finish_subdomains(*partition, contacts, node_contacts, v, blocks, rep.exchange_seconds);
    }
  if (coloured)
    for (std::size_t p = 0; p < col.order.size(); ++p)
      contacts[col.order[p]] = work[p];
  if (debug && !rep.converged && !node_contacts.empty() && r2.size() == node_contacts.size())
    print_capped_call(node_contacts, r2, r1, rep, settings_.max_tolerance);
  return rep;
}

void NlgsSolver::declare_parameters(dealii::ParameterHandler &prm)
{
  namespace Patterns = dealii::Patterns;
  prm.declare_entry("Tolerance", "1e-4", Patterns::Double(0.),
                    "NLGS stops when ||dr||_2/||r||_2 (quadratic norm over a sweep) is below this [-] ...");
  prm.declare_entry("Maximum norm tolerance", "1e-3", Patterns::Double(0.),
                    "... and max_c |dr_c| / mean |r| (maximum norm, catches newly closed contacts) below this [-].");
  prm.declare_entry("Maximum sweeps", "3000", Patterns::Integer(1),
                    "NLGS sweep cap per step; steps that hit it are counted and reported.");
  prm.declare_entry("Mutual pairs", "true", Patterns::Bool(),
                    "Without friction, solve each mutual node-to-segment pair of two deformable grains as one "
                    "2x2 problem (true) or each contact on its own (false: same solution, many more sweeps; "
                    "for comparisons). No effect with friction (docs/design.md, \"Mutual node-to-segment pairs\").");
  prm.declare_entry("Ordering", "detection", Patterns::Selection("detection|colours|subdomains"),
                    "Order of the NLGS updates of rigid contacts. detection: the detection's order, serial (the "
                    "reference). colours: grouped so that no two contacts of a group share a body, each group "
                    "updated in parallel with the OpenMP threads ('Threads'); contacts on walls serially after "
                    "them. The result does not depend on the thread count, but differs from 'detection' by the "
                    "order (another path to the same tolerance). Node contacts of deformable grains stay serial. "
                    "subdomains: the contact graph cut into 'Subdomains' parts (METIS, weighted by the work), each "
                    "part's contacts swept in detection order, then the contacts between parts; under MPI each "
                    "process sweeps its block of parts and the states on the interface are exchanged every sweep "
                    "(mpirun: the contact solve split between the processes). The result depends on 'Subdomains', "
                    "not on the process count: the same bit for bit at np = 1, 2, ... up to 'Subdomains' "
                    "(docs/design.md, \"MPI: the contact solve in subdomains\"). Not with Method nlgs-newton.");
  prm.declare_entry("Repartition interval", "100", Patterns::Integer(1),
                    "Ordering subdomains: steps between two METIS partitions of the contact graph; in between each "
                    "step's contacts are classified under the bodies' parts of the last one [steps].");
  prm.declare_entry("Subdomains", "8", Patterns::Integer(2),
                    "Ordering subdomains: the number of parts of the contact graph; at least the number of MPI "
                    "processes. More parts put more contacts between parts, where every process sweeps them "
                    "(docs/performance.md, \"MPI processes\").");
  prm.declare_entry("Relaxation", "1", Patterns::Double(0., 2.),
                    "Over-relaxation omega of the NLGS, in (0, 2): each update r + omega (r_local - r) projected "
                    "into the cone; 1 = plain NLGS. Same converged solution, fewer sweeps without friction "
                    "(docs/performance.md, \"Contact solver\"; with friction above 1.5 it can stall at the cap).");
}

void NlgsSolver::declare_newton_parameters(dealii::ParameterHandler &prm)
{
  namespace Patterns = dealii::Patterns;
  const NewtonCorrectionSettings d;
  prm.declare_entry("Newton correction interval", std::to_string(d.interval), Patterns::Integer(1),
                    "Method nlgs-newton: NLGS sweeps before each Newton correction of the frictionless rigid "
                    "contacts on their active set (docs/design.md, \"The contact solver\").");
  prm.declare_entry("Newton corrections per solve", std::to_string(d.max_corrections), Patterns::Integer(0),
                    "Method nlgs-newton: at most this many corrections per contact solve; plain NLGS after them.");
  prm.declare_entry("Newton regularisation", "1e-3", Patterns::Double(0., 1.),
                    "Method nlgs-newton: eps of the factorised W_AA + eps diag(W_AA) (the active Delassus matrix "
                    "of a hyperstatic contact set is singular) [-].");
}

std::shared_ptr<const ContactSolver> NlgsSolver::create_newton(dealii::ParameterHandler &prm)
{
  NlgsSettings s = parse_parameters(prm);
  if (s.subdomains > 0)
    throw InputError("subsection Contact solver, parameter 'Ordering': subdomains is not available with Method "
                     "nlgs-newton (its Newton correction works on the whole contact set); use detection or colours");
  s.newton       = true;
  auto &n        = s.newton_settings;
  n.interval        = prm.get_integer("Newton correction interval");
  n.max_corrections = prm.get_integer("Newton corrections per solve");
  n.regularisation  = prm.get_double("Newton regularisation");
  return std::make_shared<NlgsSolver>(s);
}

NlgsSettings NlgsSolver::parse_parameters(dealii::ParameterHandler &prm)
{
  NlgsSettings s;
  s.tolerance     = prm.get_double("Tolerance");
  s.max_tolerance = prm.get_double("Maximum norm tolerance");
  s.max_sweeps    = prm.get_integer("Maximum sweeps");
  s.mutual_pairs  = prm.get_bool("Mutual pairs");
  s.relaxation    = prm.get_double("Relaxation");
  s.coloured      = prm.get("Ordering") == "colours";
  s.subdomains    = prm.get("Ordering") == "subdomains" ? unsigned(prm.get_integer("Subdomains")) : 0u;
  s.repartition_interval = unsigned(prm.get_integer("Repartition interval"));
  if (s.subdomains > 0 && s.subdomains < parallel::size())
    throw InputError("subsection Contact solver, parameter 'Subdomains': " + std::to_string(s.subdomains) +
                     " parts for " + std::to_string(parallel::size()) +
                     " MPI processes; it must be at least the number of processes (each sweeps a block of parts)");
  if (!(s.tolerance > 0.) || !(s.max_tolerance > 0.))
    throw InputError("subsection Contact solver, parameters 'Tolerance' and 'Maximum norm tolerance': must be > 0");
  if (!(s.relaxation > 0. && s.relaxation < 2.))
    throw InputError("subsection Contact solver, parameter 'Relaxation': must be in (0, 2) (1 = plain NLGS), not " +
                     prm.get("Relaxation"));
  return s;
}
} // namespace softgrains
