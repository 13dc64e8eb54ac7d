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

/// Z-phi law (Cantor 2020, Fig. 3): Z - Z0 = k (phi - phi0)^alpha. The jammed reference
/// (phi0, Z0) is the first, lowest-pressure stable state; k and alpha come from least squares
/// on Z itself over the later states with phi > phi0: for a fixed alpha the model is linear in
/// k (closed form), so it is a one-dimensional minimisation over alpha in [0.05, 3] (grid, then
/// golden section); r2 = 1 - SSE / SST on Z - Z0. Not a regression of ln(Z - Z0) on
/// ln(phi - phi0): near the reference Z - Z0 is a few hundredths, contact-count noise of the
/// same size, and the logarithm gave those states the most weight. On the reduced curves
/// (200 grains) the log fit put alpha at 0.44-0.63 for one friction across solver settings,
/// this one at 0.52-0.56 (docs/validation.md). n = 0 when fewer than two such states exist.
struct ZPhiFit
{
  double   phi0 = 0., Z0 = 0., k = 0., alpha = 0., r2 = 0.;
  unsigned n = 0;
};
ZPhiFit fit_z_phi(const std::vector<double> &phi, const std::vector<double> &Z);

/// Eq. 6: P/E = -(b phi / 2 pi) {Z0 + k (phi - phi0)^alpha} ln((phi_max - phi) / (phi_max - phi0)).
double eq6_P(double phi, double b, const ZPhiFit &z, double phi_max);
/// Eq. 6 fitted for phi_max alone (b from the single-grain calibration, the Z-phi law given):
/// least squares on P/E over phi_max in (max phi, 1.2], grid then golden section; R^2 on P/E.
struct Eq6Fit
{
  double   phi_max = 0., r2 = 0.;
  unsigned n = 0;
};
Eq6Fit fit_eq6(const std::vector<double> &phi, const std::vector<double> &P_over_E, double b, const ZPhiFit &z);

/// Eq. 2 (small-strain estimate): K1/E = (Z phi / pi)(5/4 - phi0 / (2 phi)) - Z0 phi / (4 pi).
double eq2_K(double phi, double Z, double phi0, double Z0);
/// Eq. 7: K2/E = b phi^2 {Z0 + k (phi - phi0)^alpha} / (2 pi (phi_max - phi)).
double eq7_K(double phi, double b, const ZPhiFit &z, double phi_max);

/// The single grain between four walls compressed by the same volumetric strain eps_v = eps_v,p
/// (Cantor 2020, Fig. 5): phi_p = (pi/4) exp(eps_v), P_p/E from Eq. 5 with the calibration's b
/// and phi_p,max, K_p/E = dP_p/d eps_v,p / E = b phi_p / (phi_p,max - phi_p).
/// Eq. 4: P/E ~ (Z phi / 2 pi) P_p/E; Eq. 3: K/E ~ (Z phi / 2 pi) K_p/E. 0 past phi_p,max.
double eq4_P(double eps_v, double phi, double Z, double b, double phi_p_max);
double eq3_K(double eps_v, double phi, double Z, double b, double phi_p_max);
} // namespace softgrains
