#pragma once
// Compressible neo-Hookean law with a volumetric/isochoric split, plane strain (F33 = 1):
//   Psi(F) = mu/2 (I1_bar - 3) + kappa U(J_tilde),  I1_bar = J^(-2/3) (F:F + 1),
//   U(J) = (J^2 - 1 - 2 ln J) / 4   (the choice of deal.II's step-44)
// The isochoric part is evaluated pointwise; the volumetric part on the cell's mean dilatation
// J_tilde = (1/V0) int J dV (three-field Hu–Washizu with pressure and dilatation constant per
// cell and condensed, Simo, Taylor & Pister 1985), which is what keeps nu -> 0.5 from locking.
// F is the in-plane 2x2 block; tensors are stored as 4-vectors (F00, F01, F10, F11).
#include <Eigen/Dense>
#include <cmath>

namespace softgrains
{
using Mat2 = Eigen::Matrix2d;
using Mat4 = Eigen::Matrix4d;

/// J^(-1/3). Grains of nearly incompressible material keep J close to 1, where three Newton
/// steps y <- y (4 - J y^3) / 3 from the second-order Taylor guess give it to round-off
/// (relative error 2.7e-3, 1.5e-5, 4.5e-10, 4e-19 at |J - 1| = 0.25; the error squares and
/// doubles at each step) at a fraction of std::cbrt's cost, which was 5 % of a compaction run.
inline double inv_cbrt(double J)
{
  const double d = J - 1.;
  if (!(std::abs(d) <= 0.25))
    return 1. / std::cbrt(J);
  double y = 1. + d * (-1. / 3. + 2. / 9. * d);
  for (int k = 0; k < 3; ++k)
    y *= (4. - J * y * y * y) * (1. / 3.);
  return y;
}

struct NeoHookean
{
  double mu = 0., kappa = 0.;

  /// From Young's modulus and Poisson's ratio (3D constants; plane strain keeps F33 = 1).
  static NeoHookean from_young_poisson(double E, double nu)
  {
    return {E / (2. * (1. + nu)), E / (3. * (1. - 2. * nu))};
  }

  static double U(double J) { return 0.25 * (J * J - 1. - 2. * std::log(J)); }
  static double dU(double J) { return 0.5 * (J - 1. / J); }
  static double d2U(double J) { return 0.5 * (1. + 1. / (J * J)); }

  /// Isochoric energy density.
  double psi_iso(const Mat2 &F) const
  {
    const double J = F.determinant();
    return 0.5 * mu * (std::pow(J, -2. / 3.) * (F.squaredNorm() + 1.) - 3.);
  }

  /// First Piola–Kirchhoff stress of the isochoric part: mu J^(-2/3) (F - I/3 F^-T), I = F:F + 1.
  Mat2 P_iso(const Mat2 &F) const
  {
    const double J = F.determinant();
    const Mat2   FiT = F.inverse().transpose();
    return mu * std::pow(J, -2. / 3.) * (F - (F.squaredNorm() + 1.) / 3. * FiT);
  }

  /// psi_iso, P_iso and (if A != nullptr) A_iso at once, sharing J^(-2/3) and F^-T (the hot
  /// path of the assembly; the separate functions above are the readable reference and are
  /// checked against it in the tests).
  void evaluate(const Mat2 &F, double &psi, Mat2 &P, Mat4 *A) const
  {
    const double J   = F.determinant();
    const double c   = inv_cbrt(J);
    const double a   = c * c; // J^(-2/3)
    const double I   = F.squaredNorm() + 1.;
    Mat2         FiT;
    FiT << F(1, 1) / J, -F(1, 0) / J, -F(0, 1) / J, F(0, 0) / J;
    psi = 0.5 * mu * (a * I - 3.);
    P   = mu * a * (F - I / 3. * FiT);
    if (!A)
      return;
    // dP[dF] = mu (da F + a dF) - mu/3 (da I F^-T + a dI F^-T - a I F^-T dF^T F^-T),
    // da = -2/3 a F^-T:dF, dI = 2 F:dF; column 2k+l is dF = e_k (x) e_l.
    for (int k = 0; k < 2; ++k)
      for (int l = 0; l < 2; ++l)
        {
          const double da = -2. / 3. * a * FiT(k, l), dI = 2. * F(k, l);
          // (F^-T dF^T F^-T)_ij = F^-T_il F^-T_kj for dF = e_k (x) e_l.
          Mat2 dP;
          for (int i = 0; i < 2; ++i)
            for (int j = 0; j < 2; ++j)
              dP(i, j) = mu * da * F(i, j) - mu / 3. * (da * I + a * dI) * FiT(i, j) +
                         mu / 3. * a * I * FiT(i, l) * FiT(k, j);
          dP(k, l) += mu * a;
          A->col(2 * k + l) << dP(0, 0), dP(0, 1), dP(1, 0), dP(1, 1);
        }
  }

  /// dP_iso/dF as a 4x4 matrix on (F00, F01, F10, F11): column kl is dP for dF = e_k (x) e_l.
  Mat4 A_iso(const Mat2 &F) const
  {
    const double J = F.determinant(), a = std::pow(J, -2. / 3.), I = F.squaredNorm() + 1.;
    const Mat2   FiT = F.inverse().transpose();
    Mat4         A;
    for (int k = 0; k < 2; ++k)
      for (int l = 0; l < 2; ++l)
        {
          Mat2 dF = Mat2::Zero();
          dF(k, l) = 1.;
          const double da   = -2. / 3. * a * FiT(k, l);
          const double dI   = 2. * F(k, l);
          const Mat2   dFiT = -FiT * dF.transpose() * FiT;
          const Mat2   dP   = mu * (da * F + a * dF) - mu / 3. * (da * I * FiT + a * dI * FiT + a * I * dFiT);
          A.col(2 * k + l) << dP(0, 0), dP(0, 1), dP(1, 0), dP(1, 1);
        }
    return A;
  }
};
} // namespace softgrains
