#pragma once
// Fits of the compaction models of Cantor et al. 2020.
#include <vector>

namespace softgrains
{
/// Eq. 5: P_p/E = -b ln((phi_max - phi_p) / (phi_max - phi_0)), phi_0 = pi/4 for one grain.
struct Eq5Fit
{
  double b = 0., phi_max = 0., r2 = 0.;
  double phi_from = 0., phi_to = 0.; ///< range of the data fitted
  unsigned n = 0;
};

/// Least squares on P/E: for a fixed phi_max the model is linear in b (closed form), so the
/// fit is a one-dimensional minimisation over phi_max in (max phi, 1.2], by a grid then golden
/// section. R^2 = 1 - SSE / SST on P/E.
Eq5Fit fit_eq5(const std::vector<double> &phi, const std::vector<double> &P_over_E, double phi0);
} // namespace softgrains
