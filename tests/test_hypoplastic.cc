// The hypoplastic calibration of Göncü & Luding (seed 002, Appendix A) against the model itself:
// Eq. 4 integrated along a triaxial path (sigma2 held: the lateral rate solved so that T'_22 = 0,
// axial rate -1) with their Table 3 constants must give back their friction angles (Table 3:
// phi_f = 6.26 deg at mu = 0.01, 14.01 at mu = 0.1: the reading of Eq. 4's signs), and the
// calibration of Eq. 10 fed with that curve's E, slopes at the start and the peak, and peak
// deviator must return the constants it came from (the inverse of the forward model; tolerance
// from the explicit integration, 1e-5 strain steps, and the peak found to 1e-5 in strain).
// Also a least-squares polynomial through exact polynomial data returns its coefficients.
#include <softgrains/protocols/triaxial.h>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

using namespace softgrains;

namespace
{
struct Path
{
  double E = 0., q_max = 0., eps_peak = 0., trD_start = 0., trD_peak = 0.;
};

using V3 = std::array<double, 3>;

V3 rate(const V3 &T, const V3 &D, const std::array<double, 4> &C)
{
  const double trT = T[0] + T[1] + T[2], trTD = T[0] * D[0] + T[1] * D[1] + T[2] * D[2];
  const double nD  = std::sqrt(D[0] * D[0] + D[1] * D[1] + D[2] * D[2]);
  V3           r;
  for (int i = 0; i < 3; ++i)
    {
      const double Ts = T[i] - trT / 3.;
      r[i]            = C[0] * trT * D[i] + C[1] * trTD * T[i] / trT + (C[2] * T[i] * T[i] + C[3] * Ts * Ts) / trT * nD;
    }
  return r;
}

/// sigma2 = 1; the lateral rate d2 of D = (-1, d2, d2) by bisection on T'_22 = 0.
Path triaxial(const std::array<double, 4> &C, double eps_max)
{
  V3           T{-1., -1., -1.};
  const double h = 1e-5;
  Path         p;
  double       q_prev = 0.;
  for (double e = 0.; e < eps_max; e += h)
    {
      auto   f  = [&](double d2) { return rate(T, V3{-1., d2, d2}, C)[1]; };
      double lo = -5., hi = 5.;
      for (int k = 0; k < 100; ++k)
        {
          const double m = 0.5 * (lo + hi);
          ((f(lo) < 0.) == (f(m) < 0.) ? lo : hi) = m;
        }
      const double d2 = 0.5 * (lo + hi);
      const V3     Tr = rate(T, V3{-1., d2, d2}, C);
      const double q  = -T[0] - 1.;
      if (e == 0.)
        {
          p.E         = -Tr[0]; // d(sigma1)/d(eps): T'_11 per unit axial compression
          p.trD_start = -1. + 2. * d2;
        }
      if (q > p.q_max)
        {
          p.q_max    = q;
          p.eps_peak = e;
          p.trD_peak = -1. + 2. * d2;
        }
      q_prev = q;
      for (int i = 0; i < 3; ++i)
        T[i] += h * Tr[i];
    }
  (void)q_prev;
  return p;
}
} // namespace

TEST(Hypoplastic, ForwardModelGivesThePapersAnglesAndTheCalibrationInvertsIt)
{
  // Table 3: mu = 0.01 and mu = 0.1 (their peaks lie within 0.8 of strain; mu = 100's lies beyond).
  for (const auto &[C, phi_paper] : {std::pair{std::array<double, 4>{-3.20, -36.96, 20.80, -2763.10}, 6.26},
                                     std::pair{std::array<double, 4>{-4.49, -43.08, 34.98, -1129.61}, 14.01}})
    {
      const Path   p   = triaxial(C, 0.8);
      const double phi = std::asin(p.q_max / (p.q_max + 2.)) * 180. / M_PI;
      EXPECT_NEAR(phi, phi_paper, 0.05) << "C4 " << C[3];
      ASSERT_GT(p.eps_peak, 0.01);
      ASSERT_LT(p.eps_peak, 0.79); // an interior peak: T' = 0 there
      // Their angles psi are -atan of the model's tr D per unit axial compression (Eq. 7 with beta = psi).
      const auto   K = hypoplastic_calibration(1., p.E, -p.trD_start, -p.trD_peak, p.q_max);
      for (int k = 0; k < 4; ++k)
        EXPECT_NEAR(K[k] / C[k], 1., 2e-3) << "C" << k + 1;
    }
}

TEST(Hypoplastic, PolynomialFitIsExactOnPolynomials)
{
  std::vector<double> x, y;
  for (int k = 0; k <= 50; ++k)
    {
      const double t = 0.2 * k / 50.;
      x.push_back(t);
      y.push_back(1. - 3. * t + 20. * t * t - 50. * t * t * t + 7. * std::pow(t, 5));
    }
  const std::vector<double> c = polynomial_fit(x, y, 5);
  ASSERT_EQ(c.size(), 6u);
  const double ref[6] = {1., -3., 20., -50., 0., 7.};
  for (int k = 0; k < 6; ++k)
    EXPECT_NEAR(c[k], ref[k], 1e-6 * (1. + std::abs(ref[k]))) << k;
}
