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

namespace softgrains
{
/// Göncü & Luding (seed 002), Eq. 1-3, fitted to the states of one decompression branch (the
/// paper fits the expanding branch: the compression one carries dynamical effects):
///   Eq. 1  p = lambda (phi Z / phi_c) x (1 - gamma_p x),   x = -eps_v = ln(phi / phi_c) > 0,
///   Eq. 2  Z* = Z0 + Z1 (phi / phi_c - 1)^alpha,
///   Eq. 3  phi_r = phi_r,c exp(-phi_v (phi / phi_c - 1)).
/// phi_c by the paper's "Extrapolation": Eq. 1 with phi_c free, least squares on p relative
/// (each state weighted by 1/p^2: the pressures span decades) over phi_c below the lowest phi
/// (for a fixed phi_c the model is linear in lambda and lambda gamma_p; a grid in log(phi_lo -
/// phi_c), then golden section), among the phi_c whose lambda is > 0: frictional deformable
/// grains unloaded from P/E = 0.057 (mu = 0.5) fit best with lambda < 0 and phi_c 0.09 below
/// the loosest state, a pressure that falls with the strain near phi_c; with lambda > 0 the
/// fit puts phi_c 2e-4 below it. Eq. 2 with that phi_c: linear in Z0, Z1 for a fixed alpha, minimised over alpha in
/// [0.05, 3]; Eq. 3 linear in ln phi_r over the states with rattlers. p is the caller's
/// dimensionless pressure (softgrains: P/E, 2D; the paper: 2<r>/(3 k_n) tr sigma, 3D). A part
/// that lacks data (fewer than 6 states for Eq. 1-2: three parameters and phi_c; 2 with rattlers
/// for Eq. 3) keeps n = 0, and so does Eq. 1 when no phi_c gives lambda > 0.
struct GoncuFit
{
  double   phi_c = 0., lambda = 0., gamma_p = 0., r2_p = 0.; ///< Eq. 1; r2 on p
  double   Z0 = 0., Z1 = 0., alpha = 0., r2_z = 0.;         ///< Eq. 2
  double   phi_r_c = 0., phi_v = 0.;                        ///< Eq. 3
  unsigned n_p = 0, n_z = 0, n_r = 0;
};
GoncuFit fit_goncu(const std::vector<double> &phi, const std::vector<double> &p, const std::vector<double> &Z,
                   const std::vector<double> &Z_star, const std::vector<double> &rattler_fraction);
} // namespace softgrains
