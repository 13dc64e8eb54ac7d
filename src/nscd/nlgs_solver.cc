#include <softgrains/contact/signorini_coulomb.h>
#include <softgrains/nscd/nlgs_solver.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <numeric>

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

template <bool Friction>
void sweep(std::vector<Contact> &contacts, std::vector<Vec3> &v, SweepNorms &s)
{
  for (Contact &c : contacts)
    {
      Vec3 &va = v[c.a];
      Vec3 &vb = v[c.b];
      if constexpr (Friction)
        {
          const double un = c.hn_a.dot(va) + c.hn_b.dot(vb) + c.gap_term - (c.w_nn * c.rn + c.w_nt * c.rt);
          const double ut = c.ht_a.dot(va) + c.ht_b.dot(vb) - (c.w_nt * c.rn + c.w_tt * c.rt);
          double rn, rt;
          c.status = solve_signorini_coulomb(un, ut, c.w_nn, c.w_nt, c.w_tt, c.mu, rn, rt);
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
          const double rn = solve_signorini(un, c.w_nn);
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
}

/// A frictionless mutual pair (c, m) solved as one 2x2 problem (solve_signorini_pair), so that
/// Gauss-Seidel does not have to find the split of two nearly identical rows one contact at a
/// time (docs/design.md, "Mutual node-to-segment pairs").
void solve_pair(NodeContact &c, NodeContact &m, std::vector<ContactBlock> &blocks, SweepNorms &s)
{
  ContactBlock &A = blocks[c.ga], &B = blocks[c.b]; // m is B's node on A's segment
  const double  q1 = A.u(2 * c.row_a) + B.u(2 * c.row_b) + c.gap_term - c.w_nn * c.rn - c.w_pair * m.rn;
  const double  q2 = B.u(2 * m.row_a) + A.u(2 * m.row_b) + m.gap_term - c.w_pair * c.rn - m.w_nn * m.rn;
  double        r1, r2;
  solve_signorini_pair(q1, q2, c.w_nn, c.w_pair, m.w_nn, r1, r2);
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

template <bool Friction>
void sweep(std::vector<NodeContact> &contacts, std::vector<Vec3> &v, std::vector<ContactBlock> &blocks, SweepNorms &s,
           bool mutual_pairs)
{
  for (std::size_t i = 0; i < contacts.size(); ++i)
    {
      NodeContact &c = contacts[i];
      if constexpr (!Friction)
        if (mutual_pairs && c.mate != 0)
          {
            if (c.mate - 1 > i) // the second of the pair is solved with the first
              solve_pair(c, contacts[c.mate - 1], blocks, s);
            continue;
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
        c.status = solve_signorini_coulomb(un, ut, c.w_nn, c.w_nt, c.w_tt, c.mu, rn, rt);
      else
        {
          rn       = solve_signorini(un, c.w_nn);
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
}
/// SOFTGRAINS_DEBUG_NLGS: the node contacts of a call that reached the sweep cap whose impulses
/// changed most in its last sweep, with their impulses over the last three sweeps (r2, r1, now).
void print_capped_call(const std::vector<NodeContact> &contacts, const std::vector<double> &r2,
                       const std::vector<double> &r1, const NlgsReport &rep, double max_tolerance)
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

NlgsReport NlgsSolver::solve(std::vector<Contact> &contacts, std::vector<Vec3> &v, bool friction) const
{
  std::vector<NodeContact>  none;
  std::vector<ContactBlock> no_blocks;
  return solve(contacts, none, v, no_blocks, friction);
}

NlgsReport NlgsSolver::solve(std::vector<Contact> &contacts, std::vector<NodeContact> &node_contacts,
                             std::vector<Vec3> &v, std::vector<ContactBlock> &blocks, bool friction) const
{
  NlgsReport rep;
  if (contacts.empty() && node_contacts.empty())
    return rep;
  rep.converged = false;
  // Debug aid (SOFTGRAINS_DEBUG_NLGS): a call that reaches the sweep cap prints its worst node
  // contacts, from their impulses over the last three sweeps (snapshots only then: no cost otherwise).
  static const bool debug = std::getenv("SOFTGRAINS_DEBUG_NLGS") != nullptr;
  std::vector<double> r2, r1; // rn two sweeps and one sweep before the last
  for (rep.sweeps = 1; rep.sweeps <= settings_.max_sweeps; ++rep.sweeps)
    {
      if (debug && rep.sweeps + 2 >= settings_.max_sweeps)
        {
          r2.swap(r1);
          r1.resize(node_contacts.size());
          for (std::size_t i = 0; i < node_contacts.size(); ++i)
            r1[i] = node_contacts[i].rn;
        }
      SweepNorms s;
      if (friction)
        {
          sweep<true>(contacts, v, s);
          sweep<true>(node_contacts, v, blocks, s, settings_.mutual_pairs);
        }
      else
        {
          sweep<false>(contacts, v, s);
          sweep<false>(node_contacts, v, blocks, s, settings_.mutual_pairs);
        }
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
  if (debug && !rep.converged && !node_contacts.empty() && r2.size() == node_contacts.size())
    print_capped_call(node_contacts, r2, r1, rep, settings_.max_tolerance);
  return rep;
}
} // namespace softgrains
