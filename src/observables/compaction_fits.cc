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

Eq5Fit fit_eq5(const std::vector<double> &phi, const std::vector<double> &y, double phi0)
{
  Eq5Fit f;
  f.n = phi.size();
  if (phi.size() < 2)
    return f;
  f.phi_from = *std::min_element(phi.begin(), phi.end());
  f.phi_to   = *std::max_element(phi.begin(), phi.end());
  const double lo = f.phi_to + 1e-9, hi = 1.2;
  // Grid in log distance above the largest phi, then golden section around the best node.
  double best = lo, best_sse = HUGE_VAL;
  const int n = 400;
  for (int k = 0; k <= n; ++k)
    {
      const double pm = f.phi_to + (hi - f.phi_to) * std::pow(1e-7, 1. - double(k) / n);
      const double s  = best_b(phi, y, phi0, pm).sse;
      if (s < best_sse)
        best_sse = s, best = pm;
    }
  double a = std::max(lo, f.phi_to + (best - f.phi_to) * 0.9), c = std::min(hi, f.phi_to + (best - f.phi_to) * 1.1);
  const double g = 0.5 * (std::sqrt(5.) - 1.);
  for (int it = 0; it < 200; ++it)
    {
      const double x1 = c - g * (c - a), x2 = a + g * (c - a);
      if (best_b(phi, y, phi0, x1).sse < best_b(phi, y, phi0, x2).sse)
        c = x2;
      else
        a = x1;
    }
  f.phi_max       = 0.5 * (a + c);
  const Trial t   = best_b(phi, y, phi0, f.phi_max);
  f.b             = t.b;
  double mean = 0., sst = 0.;
  for (double v : y)
    mean += v / y.size();
  for (double v : y)
    sst += (v - mean) * (v - mean);
  f.r2 = sst > 0. ? 1. - t.sse / sst : 0.;
  return f;
}
} // namespace softgrains
