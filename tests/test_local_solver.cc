// The exact 2D Signorini–Coulomb local solve, checked against the law itself (the independent
// reference): for random SPD Delassus blocks W and free velocities u~, the returned r satisfies
//   r_n >= 0, |r_t| <= mu r_n, u_n >= 0, u_n r_n = 0, and on sliding r_t = -mu r_n sign(u_t)
// with u = u~ + W r. Tolerances are round-off (1e-10 relative to the data's scale).
#include <softgrains/contact/signorini_coulomb.h>

#include <gtest/gtest.h>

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
