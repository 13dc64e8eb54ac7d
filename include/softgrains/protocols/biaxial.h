#pragma once
// Protocol "biaxial": biaxial compression of a sample in its box (seeds 002 and 004). The sample
// is first compacted isotropically to the confining pressure p0 (the compaction protocol's
// criteria, subsection Compaction); then the bottom wall is held, the top wall moves down at a
// constant axial strain rate and the lateral walls keep the stress p0 (their force follows the
// current height every step). One row per 'Output interval' of axial strain (subsection Biaxial).
#include <softgrains/protocols/protocol.h>

namespace softgrains
{
struct BiaxialSettings
{
  double confining_over_E = 1e-4; ///< p0 / E
  double strain_rate      = 1.;   ///< axial strain rate [1/s]: top wall speed = rate x initial height
  double final_strain     = 0.1;  ///< axial strain (H0 - H) / H0 at which the run ends
  double output_interval  = 0.005; ///< axial strain between two rows
  /// Friction of every contact (grain pairs and walls) during the isotropic compaction; < 0: the grains' own. With mu = 0 the
  /// sample is dense (the densest random packing the protocol reaches); the grains' own friction
  /// is switched on at p0 before the shear.
  double preparation_friction = -1.;
  /// With preparation_friction >= 0: the stepper's state after that compaction, shared by the
  /// runs of a friction sweep (read if written for the same preparation, else written). Empty: none.
  std::string preparation_file;
  /// The contact solver's quadratic-norm tolerance for the isotropic stages (the compaction and
  /// the hold at p0 after the friction is switched on); <= 0: the solver's own, as the shear.
  double isotropic_tolerance = -1.;
};

class BiaxialProtocol : public Protocol
{
public:
  /// Subsection "Biaxial".
  static void declare_parameters(dealii::ParameterHandler &prm);
  static void parse_parameters(dealii::ParameterHandler &prm, RunParameters &p, bool selected);
  /// The part of a case's fingerprint that the compaction at 'Preparation friction' depends on:
  /// all but the grains' and walls' friction, the shear's parameters and the threads.
  static std::string preparation_fingerprint(const std::string &fingerprint);

  std::string name() const override { return "biaxial"; }
  bool        resumable() const override { return false; }
  int         run(const RunParameters &p, bool resume) const override;
};
} // namespace softgrains
