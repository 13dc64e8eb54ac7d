#include <softgrains/contact/signorini_coulomb.h>
#include <softgrains/nscd/nlgs_solver.h>

#include <algorithm>
#include <cmath>

namespace softgrains
{
namespace
{
struct SweepNorms
{
  double sum_dr2 = 0., sum_r2 = 0., sum_r = 0., max_dr = 0.;
  unsigned active = 0;
};

template <bool Friction>
SweepNorms sweep(std::vector<Contact> &contacts, std::vector<Vec3> &v)
{
  SweepNorms s;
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
          const double d2 = dn * dn + dt * dt;
          s.sum_dr2 += d2;
          s.max_dr = std::max(s.max_dr, d2);
          s.sum_r2 += rn * rn + rt * rt;
          s.sum_r += std::sqrt(rn * rn + rt * rt);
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
          s.sum_dr2 += dn * dn;
          s.max_dr = std::max(s.max_dr, dn * dn);
          s.sum_r2 += rn * rn;
          s.sum_r += rn;
        }
      s.active += (c.rn > 0.);
    }
  s.max_dr = std::sqrt(s.max_dr);
  return s;
}
} // namespace

NlgsReport NlgsSolver::solve(std::vector<Contact> &contacts, std::vector<Vec3> &v, bool friction) const
{
  NlgsReport rep;
  if (contacts.empty())
    return rep;
  rep.converged = false;
  for (rep.sweeps = 1; rep.sweeps <= settings_.max_sweeps; ++rep.sweeps)
    {
      const SweepNorms s = friction ? sweep<true>(contacts, v) : sweep<false>(contacts, v);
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
  return rep;
}
} // namespace softgrains
