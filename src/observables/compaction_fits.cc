#include <softgrains/observables/compaction_fits.h>

#include <algorithm>
#include <cmath>

namespace softgrains
{
namespace
{
struct Trial
{
  double b, sse;
};
Trial best_b(const std::vector<double> &phi, const std::vector<double> &y, double phi0, double phi_max)
{
  double sxy = 0., sxx = 0.;
  std::vector<double> x(phi.size());
  for (unsigned k = 0; k < phi.size(); ++k)
    {
      x[k] = -std::log((phi_max - phi[k]) / (phi_max - phi0));
      sxy += x[k] * y[k];
      sxx += x[k] * x[k];
    }
  const double b   = sxx > 0. ? sxy / sxx : 0.;
  double       sse = 0.;
  for (unsigned k = 0; k < phi.size(); ++k)
    sse += (y[k] - b * x[k]) * (y[k] - b * x[k]);
  return {b, sse};
}
} // namespace

namespace
{
/// Minimises sse(phi_max) over (phi_top, hi]: a grid in log distance above phi_top, then golden
/// section around the best node.
template <class F>
double minimise_phi_max(double phi_top, double hi, const F &sse)
{
  const double lo = phi_top + 1e-9;
  double       best = lo, best_sse = HUGE_VAL;
  const int    n = 400;
  for (int k = 0; k <= n; ++k)
    {
      const double pm = phi_top + (hi - phi_top) * std::pow(1e-7, 1. - double(k) / n);
      const double s  = sse(pm);
      if (s < best_sse)
        best_sse = s, best = pm;
    }
  double       a = std::max(lo, phi_top + (best - phi_top) * 0.9), c = std::min(hi, phi_top + (best - phi_top) * 1.1);
  const double g = 0.5 * (std::sqrt(5.) - 1.);
  for (int it = 0; it < 200; ++it)
    {
      const double x1 = c - g * (c - a), x2 = a + g * (c - a);
      if (sse(x1) < sse(x2))
        c = x2;
      else
        a = x1;
    }
  return 0.5 * (a + c);
}

double r_squared(const std::vector<double> &y, double sse)
{
  double mean = 0., sst = 0.;
  for (double v : y)
    mean += v / y.size();
  for (double v : y)
    sst += (v - mean) * (v - mean);
  return sst > 0. ? 1. - sse / sst : 0.;
}
} // namespace

Eq5Fit fit_eq5(const std::vector<double> &phi, const std::vector<double> &y, double phi0)
{
  Eq5Fit f;
  f.n = phi.size();
  if (phi.size() < 2)
    return f;
  f.phi_from    = *std::min_element(phi.begin(), phi.end());
  f.phi_to      = *std::max_element(phi.begin(), phi.end());
  f.phi_max     = minimise_phi_max(f.phi_to, 1.2, [&](double pm) { return best_b(phi, y, phi0, pm).sse; });
  const Trial t = best_b(phi, y, phi0, f.phi_max);
  f.b           = t.b;
  f.r2          = r_squared(y, t.sse);
  return f;
}

ZPhiFit fit_z_phi(const std::vector<double> &phi, const std::vector<double> &Z)
{
  ZPhiFit f;
  if (phi.empty())
    return f;
  f.phi0 = phi.front();
  f.Z0   = Z.front();
  std::vector<double> x, y;
  for (std::size_t k = 1; k < phi.size(); ++k)
    if (phi[k] > f.phi0)
      x.push_back(phi[k] - f.phi0), y.push_back(Z[k] - f.Z0);
  if (x.size() < 2)
    return f;
  // For a fixed alpha: k = sum g y / sum g g with g = x^alpha.
  auto fit = [&](double alpha, double &k) {
    double gy = 0., gg = 0.;
    for (std::size_t i = 0; i < x.size(); ++i)
      {
        const double g = std::pow(x[i], alpha);
        gy += g * y[i], gg += g * g;
      }
    k          = gy / gg;
    double sse = 0.;
    for (std::size_t i = 0; i < x.size(); ++i)
      sse += std::pow(y[i] - k * std::pow(x[i], alpha), 2);
    return sse;
  };
  const double lo = 0.05, hi = 3.;
  const int    n  = 295;
  double       best = lo, best_sse = HUGE_VAL, k;
  for (int i = 0; i <= n; ++i)
    {
      const double a = lo + (hi - lo) * i / n, s = fit(a, k);
      if (s < best_sse)
        best_sse = s, best = a;
    }
  double       a = std::max(lo, best - (hi - lo) / n), c = std::min(hi, best + (hi - lo) / n);
  const double g = 0.5 * (std::sqrt(5.) - 1.);
  for (int it = 0; it < 200; ++it)
    {
      const double x1 = c - g * (c - a), x2 = a + g * (c - a);
      if (fit(x1, k) < fit(x2, k))
        c = x2;
      else
        a = x1;
    }
  f.alpha = 0.5 * (a + c);
  f.r2    = r_squared(y, fit(f.alpha, f.k));
  f.n     = x.size();
  return f;
}

double eq6_P(double phi, double b, const ZPhiFit &z, double phi_max)
{
  const double Z = z.Z0 + (phi > z.phi0 ? z.k * std::pow(phi - z.phi0, z.alpha) : 0.);
  return -(b * phi / (2. * M_PI)) * Z * std::log((phi_max - phi) / (phi_max - z.phi0));
}

Eq6Fit fit_eq6(const std::vector<double> &phi, const std::vector<double> &y, double b, const ZPhiFit &z)
{
  Eq6Fit f;
  f.n = phi.size();
  if (phi.size() < 2 || z.n == 0)
    return f;
  auto sse = [&](double pm) {
    double s = 0.;
    for (std::size_t k = 0; k < phi.size(); ++k)
      s += std::pow(y[k] - eq6_P(phi[k], b, z, pm), 2);
    return s;
  };
  f.phi_max = minimise_phi_max(*std::max_element(phi.begin(), phi.end()), 1.2, sse);
  f.r2      = r_squared(y, sse(f.phi_max));
  return f;
}

double eq2_K(double phi, double Z, double phi0, double Z0)
{
  return (Z * phi / M_PI) * (1.25 - phi0 / (2. * phi)) - Z0 * phi / (4. * M_PI);
}

double eq7_K(double phi, double b, const ZPhiFit &z, double phi_max)
{
  const double Z = z.Z0 + (phi > z.phi0 ? z.k * std::pow(phi - z.phi0, z.alpha) : 0.);
  return b * phi * phi * Z / (2. * M_PI * (phi_max - phi));
}

double eq4_P(double eps_v, double phi, double Z, double b, double phi_p_max)
{
  const double phi_p0 = 0.25 * M_PI, phi_p = phi_p0 * std::exp(eps_v);
  if (!(phi_p < phi_p_max))
    return 0.;
  return Z * phi / (2. * M_PI) * (-b * std::log((phi_p_max - phi_p) / (phi_p_max - phi_p0)));
}

double eq3_K(double eps_v, double phi, double Z, double b, double phi_p_max)
{
  const double phi_p = 0.25 * M_PI * std::exp(eps_v);
  if (!(phi_p < phi_p_max))
    return 0.;
  return Z * phi / (2. * M_PI) * b * phi_p / (phi_p_max - phi_p);
}
} // namespace softgrains

namespace softgrains
{
namespace
{
/// Golden-section minimum of f over [a, c] after a grid of n nodes.
template <class F>
double minimise_1d(double a, double c, const F &f, int n = 300)
{
  double best = a, best_f = HUGE_VAL;
  for (int k = 0; k <= n; ++k)
    {
      const double x = a + (c - a) * k / n, v = f(x);
      if (v < best_f)
        best_f = v, best = x;
    }
  double       lo = std::max(a, best - (c - a) / n), hi = std::min(c, best + (c - a) / n);
  const double g  = 0.5 * (std::sqrt(5.) - 1.);
  for (int it = 0; it < 100; ++it)
    {
      const double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
      if (f(x1) < f(x2))
        hi = x2;
      else
        lo = x1;
    }
  return 0.5 * (lo + hi);
}

/// Weighted least squares y ~ c1 u + c2 w (weights q); returns the weighted SSE.
double two_term_lsq(const std::vector<double> &y, const std::vector<double> &u, const std::vector<double> &w,
                    const std::vector<double> &q, double &c1, double &c2)
{
  double suu = 0., suw = 0., sww = 0., suy = 0., swy = 0.;
  for (unsigned k = 0; k < y.size(); ++k)
    suu += q[k] * u[k] * u[k], suw += q[k] * u[k] * w[k], sww += q[k] * w[k] * w[k], suy += q[k] * u[k] * y[k],
      swy += q[k] * w[k] * y[k];
  const double det = suu * sww - suw * suw;
  if (!(std::abs(det) > 1e-300))
    return c1 = c2 = 0., HUGE_VAL;
  c1 = (suy * sww - swy * suw) / det;
  c2 = (swy * suu - suy * suw) / det;
  double sse = 0.;
  for (unsigned k = 0; k < y.size(); ++k)
    sse += q[k] * std::pow(y[k] - c1 * u[k] - c2 * w[k], 2);
  return sse;
}
} // namespace

GoncuFit fit_goncu(const std::vector<double> &phi, const std::vector<double> &p, const std::vector<double> &Z,
                   const std::vector<double> &Z_star, const std::vector<double> &rattler_fraction)
{
  GoncuFit f;
  const unsigned n = phi.size();
  if (n < 6 || p.size() != n || Z.size() != n || Z_star.size() != n)
    return f;
  const double phi_lo = *std::min_element(phi.begin(), phi.end());
  const double phi_hi = *std::max_element(phi.begin(), phi.end());
  if (!(phi_hi > phi_lo) || *std::min_element(p.begin(), p.end()) <= 0.)
    return f;
  // Eq. 1: for a fixed phi_c, p = lambda u + (lambda gamma_p) w with u = a x, w = -a x^2.
  std::vector<double> u(n), w(n), q(n);
  for (unsigned k = 0; k < n; ++k)
    q[k] = 1. / (p[k] * p[k]);
  double lambda = 0., lg = 0.;
  auto   sse_p = [&](double phi_c) {
    for (unsigned k = 0; k < n; ++k)
      {
        const double x = std::log(phi[k] / phi_c), a = phi[k] * Z[k] / phi_c;
        u[k] = a * x, w[k] = -a * x * x;
      }
    const double e = two_term_lsq(p, u, w, q, lambda, lg);
    return lambda > 0. ? e : HUGE_VAL; // lambda > 0 is Eq. 1's content: p grows with the strain
  };
  // phi_c below every state, phi_lo (1 - 10^t) for t in [-8, log10 0.3]: in the logarithm of the
  // distance, since the best phi_c of a stiff packing lies within 1e-4 of its loosest state
  // (200 frictionless deformable grains: 5e-5), far below the spacing of a linear grid.
  auto sse_t = [&](double t) { return sse_p(phi_lo * (1. - std::pow(10., t))); };
  f.phi_c    = phi_lo * (1. - std::pow(10., minimise_1d(-8., std::log10(0.3), sse_t, 400)));
  const double sse = sse_p(f.phi_c);
  f.lambda         = lambda;
  f.gamma_p        = lambda != 0. ? lg / lambda : 0.;
  double sse_abs = 0.;
  for (unsigned k = 0; k < n; ++k)
    sse_abs += std::pow(p[k] - lambda * u[k] - lg * w[k], 2);
  f.r2_p = r_squared(p, sse_abs);
  // No phi_c with lambda > 0: no fit of Eq. 1.
  f.n_p  = std::isfinite(sse) && f.lambda > 0. ? n : 0;
  // Eq. 2 with that phi_c: Z* = Z0 + Z1 s^alpha, s = phi / phi_c - 1 > 0.
  std::vector<double> one(n, 1.), s_a(n);
  double              Z0 = 0., Z1 = 0.;
  auto                sse_z = [&](double alpha) {
    for (unsigned k = 0; k < n; ++k)
      s_a[k] = std::pow(phi[k] / f.phi_c - 1., alpha);
    return two_term_lsq(Z_star, one, s_a, one, Z0, Z1); // unit weights
  };
  f.alpha = minimise_1d(0.05, 3., sse_z);
  const double sse_zz = sse_z(f.alpha);
  f.Z0 = Z0, f.Z1 = Z1;
  f.r2_z = r_squared(Z_star, sse_zz);
  f.n_z  = std::isfinite(sse_zz) ? n : 0;
  // Eq. 3: ln phi_r = ln phi_r,c - phi_v s over the states with rattlers.
  std::vector<double> ly, ss, ones, wq;
  for (unsigned k = 0; k < n && k < rattler_fraction.size(); ++k)
    if (rattler_fraction[k] > 0.)
      ly.push_back(std::log(rattler_fraction[k])), ss.push_back(-(phi[k] / f.phi_c - 1.)), ones.push_back(1.),
        wq.push_back(1.);
  if (ly.size() >= 2)
    {
      double lc = 0., pv = 0.;
      if (std::isfinite(two_term_lsq(ly, ones, ss, wq, lc, pv)))
        f.phi_r_c = std::exp(lc), f.phi_v = pv, f.n_r = ly.size();
    }
  return f;
}
} // namespace softgrains
