#pragma once
// Protocol "isotropic cycle" (3D spheres, Göncü & Luding, seed 002, Sec. 2-3): a random gas in a
// periodic box compressed isotropically to the initial volume fraction v_0 and relaxed at constant
// volume, then compressed to v_max and decompressed back to v_0, the box's sides moving along a
// cosine in time (no shocks). One row per 'Output interval' of volume fraction with the pressure,
// Z, Z*, rattlers and energies; summary.json has the jamming fraction v_c of the decompression (the
// paper's energy criterion, and its extrapolation of Eq. 1) and the fits of Eq. 1-3 on that branch.
#include <softgrains/protocols/protocol.h>
#include <softgrains/protocols/sphere_run.h>

namespace softgrains
{
struct IsotropicCycleSettings
{
  double maximum_fraction   = 0.75;  ///< v_max (v_0: preparation.initial_fraction)
  double half_period        = 0.5;   ///< s: v_0 -> v_max, and the same back
  double output_interval    = 0.002; ///< rows every this change of v
  double energy_threshold   = 1e-11; ///< J per body: v_c where the elastic energy falls below (Göncü: 1e-5 µJ)
  PreparationSettings preparation;
};

class IsotropicCycleProtocol : public Protocol
{
public:
  /// Subsection "Isotropic cycle".
  static void declare_parameters(dealii::ParameterHandler &prm);
  static void parse_parameters(dealii::ParameterHandler &prm, RunParameters &p, bool selected);

  std::string name() const override { return "isotropic cycle"; }
  bool        resumable() const override { return false; }
  int         run(const RunParameters &p, bool resume) const override;
};
} // namespace softgrains
