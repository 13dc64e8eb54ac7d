#pragma once
// Protocol "triaxial" (3D spheres, Göncü & Luding, seed 002, Sec. 5 and Appendix A): a random gas
// compressed in a periodic box to the volume fraction v_0 (friction 'Preparation friction') and
// relaxed; p0 = tr(sigma)/3 there (or, with 'Initial pressure', all three sides then follow that
// p0: their Table 5's samples of one pressure). Then the box is shortened along z at a constant true strain rate
// while its x and y sides follow sigma_xx = sigma_yy = p0 (a proportional controller on their
// strain rates). One row per 'Output interval' of axial strain; summary.json has the peak friction
// angle phi_f = asin((sigma1 - sigma2)/(sigma1 + sigma2))_max with the sliding fraction and Z there,
// the largest compaction, and the hypoplastic C1-C4 calibrated by their Appendix A.
#include <softgrains/core/types.h>
#include <softgrains/protocols/protocol.h>
#include <softgrains/protocols/sphere_run.h>

#include <array>
#include <vector>

namespace softgrains
{
struct TriaxialSettings
{
  double strain_rate        = 0.1;   ///< axial true strain rate [1/s]
  double final_strain       = 0.1;   ///< axial strain at the end
  double output_interval    = 0.002; ///< axial strain between rows
  double gain               = 100.;  ///< lateral rate = gain * rate * (sigma_kk - p0) / p0
  double initial_pressure   = 0.;    ///< > 0: p0 the relaxed sample is brought to [Pa] (Table 5)
  double pressure_time      = 0.05;  ///< s of that isotropic pressure control
  PreparationSettings preparation;
};

/// Hypoplastic calibration (Göncü & Luding, Appendix A, Eq. 5-10; Wu, Bauer & Kolymbas 1996):
/// T' = C1 tr(T) D + C2 tr(TD) T / tr T + (C3 T^2 + C4 T*^2) ||D|| / tr T, from one triaxial test:
/// sigma2 (the confining stress), E (the slope of sigma1 - sigma2 against the axial strain at the
/// start), g_A, g_B = tan(psi) = d ln V / d eps_a at the start and at the peak (psi: their
/// compactancy and dilatancy angles, Table 4, compaction negative) and (sigma1 - sigma2)_max, as
/// their Eq. 7-9 take them: T = -diag(sigma1, sigma2, sigma2), D = diag(-1, (1 - g)/2, (1 - g)/2).
/// (Integrated forward with their Table 3 constants, this model gives back their friction angles
/// and their psi0, psi as -tan^-1 of its own tr D: tests/test_hypoplastic.cc.) Returns C1-C4 (all
/// zero when the 4 x 4 system is singular).
std::array<double, 4> hypoplastic_calibration(double sigma2, double E, double g_A, double g_B, double q_max);

/// Least-squares polynomial of degree `degree` through (x, y); coefficients from x^0.
std::vector<double> polynomial_fit(const std::vector<double> &x, const std::vector<double> &y, unsigned degree);

class TriaxialProtocol : public Protocol
{
public:
  /// Subsection "Triaxial".
  static void declare_parameters(dealii::ParameterHandler &prm);
  static void parse_parameters(dealii::ParameterHandler &prm, RunParameters &p, bool selected);

  std::string name() const override { return "triaxial"; }
  bool        resumable() const override { return false; }
  int         run(const RunParameters &p, bool resume) const override;
};
} // namespace softgrains
