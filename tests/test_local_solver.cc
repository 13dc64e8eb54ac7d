// The exact 2D Signorini–Coulomb local solve, checked against the law itself (the independent
// reference): for random SPD Delassus blocks W and free velocities u~, the returned r satisfies
//   r_n >= 0, |r_t| <= mu r_n, u_n >= 0, u_n r_n = 0, and on sliding r_t = -mu r_n sign(u_t)
// with u = u~ + W r. Tolerances are round-off (1e-10 relative to the data's scale).
#include <softgrains/contact/signorini_coulomb.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace softgrains;

TEST(LocalSolver, SatisfiesSignoriniCoulomb)
{
  std::mt19937                           rng(42);
  std::uniform_real_distribution<double> U(-1., 1.);
  int counts[4] = {0, 0, 0, 0};
  for (int k = 0; k < 20000; ++k)
    {
      const double a = 0.1 + std::abs(U(rng)), c = 0.1 + std::abs(U(rng));
      const double b = 0.9 * std::sqrt(a * c) * U(rng);
      const double mu = std::abs(U(rng));
      const double un = U(rng), ut = U(rng);
      double       rn, rt;
      const ContactStatus st = solve_signorini_coulomb(un, ut, a, b, c, mu, rn, rt);
      ++counts[int(st)];
      const double vn = un + a * rn + b * rt, vt = ut + b * rn + c * rt;
      const double tol = 1e-10;
      EXPECT_GE(rn, 0.);
      EXPECT_LE(std::abs(rt), mu * rn + tol);
      EXPECT_GE(vn, -tol);
      EXPECT_NEAR(vn * rn, 0., tol);
      if (std::abs(vt) > tol) {
        EXPECT_NEAR(rt, -mu * rn * (vt > 0 ? 1. : -1.), tol) << "slip opposes r_t"; }
    }
  for (int s = 0; s < 4; ++s)
    EXPECT_GT(counts[s], 100) << "every case exercised";
}

TEST(LocalSolver, FrictionlessMatchesProjection)
{
  EXPECT_DOUBLE_EQ(solve_signorini(-2., 4.), 0.5);
  EXPECT_DOUBLE_EQ(solve_signorini(1., 4.), 0.);
}

// The 2x2 frictionless problem of a mutual node-to-segment pair (solve_signorini_pair), checked
// against the complementarity conditions themselves for random SPD W, from well conditioned to
// nearly singular (the two rows of a mutual pair differ by O(offset)): r >= 0, y = q + W r >= 0,
// y_i r_i = 0, to round-off relative to the data's scale.
TEST(LocalSolver, PairSatisfiesSignorini)
{
  std::mt19937                           rng(7);
  std::uniform_real_distribution<double> U(-1., 1.);
  int cases[4] = {0, 0, 0, 0}; // open, first closed, second closed, both closed
  for (int k = 0; k < 20000; ++k)
    {
      const double w11 = 0.1 + std::abs(U(rng)), w22 = 0.1 + std::abs(U(rng));
      // correlation of the two rows: up to 1 - 1e-8 (nearly the same row)
      const double c   = (k % 2 ? 1. - std::pow(10., -8. * std::abs(U(rng))) : U(rng)) * (U(rng) > 0 ? 1. : -1.);
      const double w12 = c * std::sqrt(w11 * w22);
      const double q1 = U(rng), q2 = U(rng);
      double       r1, r2;
      solve_signorini_pair(q1, q2, w11, w12, w22, r1, r2);
      const double y1 = q1 + w11 * r1 + w12 * r2, y2 = q2 + w12 * r1 + w22 * r2;
      // Round-off grows with the impulses, which grow like 1/det for nearly singular W.
      const double tol = 1e-10 * (1. + std::abs(r1) + std::abs(r2));
      EXPECT_GE(r1, 0.);
      EXPECT_GE(r2, 0.);
      EXPECT_GE(y1, -tol) << "k " << k << " c " << c;
      EXPECT_GE(y2, -tol) << "k " << k << " c " << c;
      EXPECT_NEAR(y1 * r1, 0., tol * (1. + r1));
      EXPECT_NEAR(y2 * r2, 0., tol * (1. + r2));
      ++cases[(r1 > 0.) + 2 * (r2 > 0.) == 3 ? 3 : (r1 > 0. ? 1 : (r2 > 0. ? 2 : 0))];
    }
  for (int s = 0; s < 4; ++s)
    EXPECT_GT(cases[s], 100) << "every case exercised";
  // Two copies of one row: only the sum is determined (any split solves it); it closes the gap.
  double r1, r2;
  solve_signorini_pair(-1., -1., 2., 2., 2., r1, r2);
  EXPECT_NEAR(r1 + r2, 0.5, 1e-15);
}
