#pragma once
// The exact local solve of the 2D Signorini–Coulomb law on one contact (no regularisation):
// find (u, r) with u = u~ + W r, where u~ is the local velocity without this contact's own
// impulse (gap term included in u~_n), and
//   Signorini : u_n >= 0, r_n >= 0, u_n r_n = 0
//   Coulomb   : |r_t| <= mu r_n ; u_t != 0  =>  r_t = -mu r_n sign(u_t)
// In 2D the cone has two edges, so the solution is one of four cases, tried in order:
// open, stick, slide+, slide-. See Jean 1999 / Moreau 1988 (NSCD) for the derivation.
#include <softgrains/contact/contact.h>

#include <algorithm>
#include <cmath>

namespace softgrains
{
/// Frictionless: r_n = max(0, -u~_n / W_nn).
inline double solve_signorini(double un_free, double w_nn)
{
  return un_free >= 0. ? 0. : -un_free / w_nn;
}

/// Two frictionless contacts solved together (a mutual node-to-segment pair): the 2x2 linear
/// complementarity problem  y = q + W r, y >= 0, r >= 0, y . r = 0  with W = [w11 w12; w12 w22]
/// symmetric positive definite, q the two normal velocities without the pair's impulses. Its
/// solution is unique; the four cases are tried in order: both open, only the first closed,
/// only the second closed, both closed. Where the two rows are the same row, one contact alone
/// solves it (the first that does takes the whole impulse). If round-off defeats that too
/// (det W <= 1e-12 w11 w22), the sum that closes the mean gap is split evenly.
inline void solve_signorini_pair(double q1, double q2, double w11, double w12, double w22, double &r1, double &r2)
{
  r1 = r2 = 0.;
  if (q1 >= 0. && q2 >= 0.)
    return;
  if (q1 < 0. && q2 - w12 * q1 / w11 >= 0.)
    {
      r1 = -q1 / w11;
      return;
    }
  if (q2 < 0. && q1 - w12 * q2 / w22 >= 0.)
    {
      r2 = -q2 / w22;
      return;
    }
  const double det = w11 * w22 - w12 * w12;
  if (det <= 1e-12 * w11 * w22)
    {
      r1 = r2 = std::max(0., -(q1 + q2) / (w11 + w22 + 2. * w12));
      return;
    }
  r1 = std::max(0., (w12 * q2 - w22 * q1) / det); // >= 0 but for round-off
  r2 = std::max(0., (w12 * q1 - w11 * q2) / det);
}

/// Frictional: writes rn, rt and returns the status. Requires W symmetric positive definite.
inline ContactStatus solve_signorini_coulomb(double un, double ut, double w_nn, double w_nt,
                                             double w_tt, double mu, double &rn, double &rt)
{
  if (un >= 0.)
    {
      rn = rt = 0.;
      return ContactStatus::open;
    }
  // Stick: W r = -u~.
  const double det = w_nn * w_tt - w_nt * w_nt;
  if (det > 0.)
    {
      const double sn = (-un * w_tt + ut * w_nt) / det;
      const double st = (-ut * w_nn + un * w_nt) / det;
      if (sn >= 0. && std::abs(st) <= mu * sn)
        {
          rn = sn;
          rt = st;
          return ContactStatus::stick;
        }
    }
  // Slide in direction s (s = +1: u_t > 0, r_t = -mu r_n): u_n = 0 gives r_n.
  double best_rn = 0., best_rt = 0., best_violation = HUGE_VAL;
  ContactStatus best = ContactStatus::open;
  for (const double s : {1., -1.})
    {
      const double denom = w_nn - s * mu * w_nt;
      if (denom <= 0.)
        continue;
      const double cn = -un / denom;
      const double ct = -s * mu * cn;
      const double slip = ut + w_nt * cn + w_tt * ct; // must have the sign of s
      const double violation = std::max(0., -s * slip);
      if (violation < best_violation)
        {
          best_violation = violation;
          best_rn = cn;
          best_rt = ct;
          best = s > 0. ? ContactStatus::slide_plus : ContactStatus::slide_minus;
        }
    }
  rn = best_rn;
  rt = best_rt;
  return best;
}
} // namespace softgrains
