// The fits of Cantor et al. 2020 recover the parameters of data generated from the models
// themselves (exact up to the minimiser's resolution), and the closed forms match the paper's:
//  * Eq. 5 data (b = 0.12, phi_max = 0.98, phi0 = pi/4): b and phi_max to 1e-6;
//  * Z-phi law data (phi0 = 0.80, Z0 = 3.1, k = 5.1, alpha = 0.5): k and alpha to 1e-9,
//    R^2 = 1 (golden section on alpha, k in closed form);
//  * the same law on the phi of a reduced run (200 grains) with uniform noise of +-0.03 on
//    every Z, Z0 included (the contact-count scatter of such runs): alpha within 0.05 of 0.5
//    for 50 seeds. Measured: 0.032 at worst over 200 seeds for this fit; a regression of
//    ln(Z - Z0) on ln(phi - phi0), which the code did before, strayed by up to 0.30;
//  * Eq. 6 data built from that law with b = 0.12, phi_max = 0.99: phi_max to 1e-6, R^2 = 1;
//  * Eq. 7 is phi dP/dphi of Eq. 6 near phi_max (the log term dominates): at phi = 0.989 the
//    centred derivative of Eq. 6 and Eq. 7 agree to 2 % (the neglected terms are the
//    derivative of phi {Z0 + k (phi - phi0)^alpha}, small there);
//  * Eq. 2 at phi = phi0 reduces to (Z0 phi0 / pi)(5/4 - 1/2) - Z0 phi0 / (4 pi) = Z0 phi0 / (2 pi).
//  * Eq. 3 / Eq. 4 (single grain at the same strain): P_p = 0 at eps_v = 0; at fixed Z phi, K
//    of Eq. 3 is the eps_v-derivative of Eq. 4 (centred difference, 1e-6); P_p/E of Eq. 5 at
//    phi_p = 0.9 with b = 0.12, phi_p,max = 0.98: -0.12 ln(0.08 / (0.98 - pi/4)).
//  * Eq. 6 and Eq. 7 against the paper's formulas written out in the test (last test below).
#include <softgrains/observables/compaction_fits.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

using namespace softgrains;

TEST(CompactionFits, Eq5RecoversItsParameters)
{
  std::vector<double> phi, P;
  for (double p = 0.80; p < 0.975; p += 0.01)
    phi.push_back(p), P.push_back(-0.12 * std::log((0.98 - p) / (0.98 - M_PI / 4.)));
  const Eq5Fit f = fit_eq5(phi, P, M_PI / 4.);
  EXPECT_NEAR(f.b, 0.12, 1e-6);
  EXPECT_NEAR(f.phi_max, 0.98, 1e-6);
  EXPECT_NEAR(f.r2, 1., 1e-10);
}

TEST(CompactionFits, ZPhiLawAndEq6RecoverTheirParameters)
{
  std::vector<double> phi, Z, P;
  ZPhiFit             law;
  law.phi0 = 0.80, law.Z0 = 3.1, law.k = 5.1, law.alpha = 0.5, law.n = 1;
  for (double p = 0.80; p < 0.985; p += 0.0123)
    {
      phi.push_back(p);
      Z.push_back(law.Z0 + law.k * std::pow(p - law.phi0, law.alpha));
      P.push_back(eq6_P(p, 0.12, law, 0.99));
    }
  const ZPhiFit z = fit_z_phi(phi, Z);
  EXPECT_EQ(z.n, phi.size() - 1);
  EXPECT_NEAR(z.k, 5.1, 1e-9);
  EXPECT_NEAR(z.alpha, 0.5, 1e-9);
  EXPECT_NEAR(z.r2, 1., 1e-12);
  const Eq6Fit f = fit_eq6(phi, P, 0.12, z);
  EXPECT_NEAR(f.phi_max, 0.99, 1e-6);
  EXPECT_NEAR(f.r2, 1., 1e-10);

  const double x = 0.989, dx = 1e-7;
  const double K6 = x * (eq6_P(x + dx, 0.12, z, 0.99) - eq6_P(x - dx, 0.12, z, 0.99)) / (2. * dx);
  EXPECT_NEAR(eq7_K(x, 0.12, z, 0.99) / K6, 1., 0.02);
  EXPECT_NEAR(eq2_K(0.8, 3.1, 0.8, 3.1), 3.1 * 0.8 / (2. * M_PI), 1e-14);
}

TEST(CompactionFits, Eq3IsTheStrainDerivativeOfEq4)
{
  const double b = 0.12, phi_p_max = 0.98, phi = 0.9, Z = 4.2, c = Z * phi / (2. * M_PI);
  EXPECT_NEAR(eq4_P(0., phi, Z, b, phi_p_max), 0., 1e-15);
  const double eps_09 = std::log(0.9 / (0.25 * M_PI));
  EXPECT_NEAR(eq4_P(eps_09, phi, Z, b, phi_p_max) / c, -b * std::log(0.08 / (phi_p_max - 0.25 * M_PI)), 1e-12);
  for (double eps : {0.01, 0.1, 0.2})
    {
      const double h = 1e-6;
      const double dP = (eq4_P(eps + h, phi, Z, b, phi_p_max) - eq4_P(eps - h, phi, Z, b, phi_p_max)) / (2. * h);
      EXPECT_NEAR(eq3_K(eps, phi, Z, b, phi_p_max) / dP, 1., 1e-6) << eps;
    }
  EXPECT_EQ(eq4_P(0.3, phi, Z, b, phi_p_max), 0.); // phi_p = 1.06 > phi_p,max: no single-grain state
}

TEST(CompactionFits, ZPhiLawFitIsRobustToContactCountNoise)
{
  const std::vector<double> phi = {0.7864,  0.78647, 0.78661, 0.7869,  0.78747, 0.78854, 0.79064, 0.79423,
                                   0.80085, 0.81192, 0.83212, 0.86128, 0.89822, 0.9371,  0.96842, 0.98608};
  double worst = 0.;
  for (unsigned seed = 0; seed < 50; ++seed)
    {
      std::mt19937                           rng(seed);
      std::uniform_real_distribution<double> noise(-0.03, 0.03);
      std::vector<double>                    Z;
      for (double p : phi)
        Z.push_back(2.94 + 5.1 * std::sqrt(p - phi.front()) + noise(rng));
      worst = std::max(worst, std::abs(fit_z_phi(phi, Z).alpha - 0.5));
    }
  std::printf("worst |alpha - 0.5| over 50 noisy samples: %.4f\n", worst);
  EXPECT_LT(worst, 0.05);
}

// Eq. 6 and Eq. 7 against the paper's formulas written out here, independently of
// compaction_fits.cc (Cantor et al. 2020; docs ../shared/reference):
//   Eq. 6  P/E = -(b phi / 2 pi) [Z0 + k (phi - phi0)^alpha] ln((phi_max - phi) / (phi_max - phi0))
//   Eq. 7  K/E ~ b phi^2 [Z0 + k (phi - phi0)^alpha] / (2 pi (phi_max - phi))
// with the paper's parameters (b = 0.12, Z0 = 3.6, k = 5.1, alpha = 0.5, phi0 = 0.84,
// phi_max = 0.998, the frictionless curve). Asserted: eq6_P equals the formula to 1e-14; fit_eq6
// on the formula's values recovers phi_max to 1e-6; and Eq. 7 is phi dP/dphi of Eq. 6 except for
// the term the paper drops: phi dP/dphi = K7 - (b phi / 2 pi) (Z + phi dZ/dphi) ln(...), checked
// at five phi to 1e-6 (a centred difference of the written-out Eq. 6, step 1e-6).
TEST(CompactionFits, Eq6AndEq7AgreeWithThePapersFormulas)
{
  const double b = 0.12, Z0 = 3.6, k = 5.1, alpha = 0.5, phi0 = 0.84, phi_max = 0.998;
  auto Zf   = [&](double phi) { return Z0 + k * std::pow(phi - phi0, alpha); };
  auto dZ   = [&](double phi) { return k * alpha * std::pow(phi - phi0, alpha - 1.); };
  auto P6   = [&](double phi) { return -(b * phi / (2. * M_PI)) * Zf(phi) * std::log((phi_max - phi) / (phi_max - phi0)); };
  auto K7   = [&](double phi) { return b * phi * phi * Zf(phi) / (2. * M_PI * (phi_max - phi)); };
  ZPhiFit law;
  law.phi0 = phi0, law.Z0 = Z0, law.k = k, law.alpha = alpha, law.n = 1;
  std::vector<double> phi, P;
  for (double x = 0.845; x < 0.997; x += 0.01)
    {
      EXPECT_NEAR(eq6_P(x, b, law, phi_max) / P6(x), 1., 1e-14) << x;
      EXPECT_NEAR(eq7_K(x, b, law, phi_max) / K7(x), 1., 1e-14) << x;
      phi.push_back(x), P.push_back(P6(x));
    }
  const Eq6Fit f = fit_eq6(phi, P, b, law);
  EXPECT_NEAR(f.phi_max, phi_max, 1e-6);
  for (double x : {0.86, 0.9, 0.95, 0.98, 0.995})
    {
      const double dx = 1e-6, K_exact = x * (P6(x + dx) - P6(x - dx)) / (2. * dx);
      const double dropped = (b * x / (2. * M_PI)) * (Zf(x) + x * dZ(x)) * std::log((phi_max - x) / (phi_max - phi0));
      EXPECT_NEAR((K7(x) - dropped) / K_exact, 1., 1e-6) << x;
    }
}

// Göncü & Luding (seed 002) Eq. 1-3, written out here, generate the states of a decompression
// branch with the paper's frictionless parameters (Table 2, "Extrapolation": v_c = 0.650,
// Z0 = 5.98, Z1 = 8.71, alpha = 0.572, phi_c = 0.024, phi_v = 37.71, lambda = 0.0430,
// gamma_p = 0.114) at twelve volume fractions 0.655-0.75 (the paper's range); fit_goncu must
// recover them, v_c by the extrapolation of Eq. 1 without being told it: to 1e-6 on exact data.
// With 1 % noise on p and 0.02 on Z* (contact-count noise) v_c comes back within 2e-3 and
// alpha within 0.1 (the spread of the paper's own two v_c criteria is 1e-3 in v_c and 0.01 in
// alpha).
TEST(CompactionFits, GoncuEq1To3RecoverTheGeneratingParameters)
{
  const double vc = 0.650, Z0 = 5.98, Z1 = 8.71, alpha = 0.572, pc = 0.024, pv = 37.71, lambda = 0.0430, gp = 0.114;
  auto Zs = [&](double v) { return Z0 + Z1 * std::pow(v / vc - 1., alpha); };
  auto fr = [&](double v) { return pc * std::exp(-pv * (v / vc - 1.)); };
  auto Zc = [&](double v) { return Zs(v) * (1. - fr(v)); }; // Z = Z* (1 - phi_r)
  auto p1 = [&](double v) {
    const double x = std::log(v / vc);
    return lambda * v * Zc(v) / vc * x * (1. - gp * x);
  };
  for (double noise : {0., 1.})
    {
      std::mt19937_64                  rng(7);
      std::normal_distribution<double> N(0., 1.);
      std::vector<double>              v, p, Z, Zstar, r;
      for (int k = 0; k < 12; ++k)
        {
          const double x = 0.75 - k * (0.75 - 0.655) / 11.;
          v.push_back(x), p.push_back(p1(x) * (1. + 0.01 * noise * N(rng))), Z.push_back(Zc(x));
          Zstar.push_back(Zs(x) + 0.02 * noise * N(rng)), r.push_back(fr(x));
        }
      const GoncuFit f = fit_goncu(v, p, Z, Zstar, r);
      std::printf("noise %g: v_c %.5f lambda %.5f gamma_p %.4f Z0 %.3f Z1 %.3f alpha %.4f phi_c %.4f phi_v %.2f\n", noise,
                  f.phi_c, f.lambda, f.gamma_p, f.Z0, f.Z1, f.alpha, f.phi_r_c, f.phi_v);
      ASSERT_EQ(f.n_p, 12u);
      ASSERT_EQ(f.n_r, 12u);
      if (noise == 0.)
        {
          EXPECT_NEAR(f.phi_c, vc, 1e-6);
          EXPECT_NEAR(f.lambda, lambda, 1e-6);
          EXPECT_NEAR(f.gamma_p, gp, 1e-4);
          EXPECT_NEAR(f.Z0, Z0, 1e-4);
          EXPECT_NEAR(f.Z1, Z1, 1e-3);
          EXPECT_NEAR(f.alpha, alpha, 1e-5);
          EXPECT_NEAR(f.phi_r_c, pc, 1e-6);
          EXPECT_NEAR(f.phi_v, pv, 1e-3);
        }
      else
        {
          EXPECT_NEAR(f.phi_c, vc, 2e-3);
          EXPECT_NEAR(f.alpha, alpha, 0.1);
        }
    }
  // Too few states (5 < 6): nothing is fitted rather than three parameters and phi_c through five points.
  EXPECT_EQ(fit_goncu({0.7, 0.71, 0.72, 0.73, 0.74}, {1e-3, 2e-3, 3e-3, 4e-3, 5e-3}, {6, 6.2, 6.5, 6.8, 7},
                      {6, 6.2, 6.5, 6.8, 7}, {0.01, 0.01, 0.01, 0.01, 0.01})
              .n_p,
            0u);
}
