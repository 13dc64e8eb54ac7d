#pragma once
// Protocol "calibration": one deformable grain between four rigid frictionless walls (Cantor et
// al. 2020, Fig. 5), driven through packing fractions or pressure steps
// (drivers/calibration_driver.h runs the increments).
#include <softgrains/protocols/protocol.h>

namespace softgrains
{
class CalibrationProtocol : public Protocol
{
public:
  /// Subsection "Calibration".
  static void declare_parameters(dealii::ParameterHandler &prm);
  /// Fills p.calibration; `selected`: it is the run's protocol.
  static void parse_parameters(dealii::ParameterHandler &prm, RunParameters &p, bool selected);

  std::string name() const override { return "calibration"; }
  bool        resumable() const override { return false; } // minutes: no checkpoints
  int         run(const RunParameters &p, bool resume) const override;
};
} // namespace softgrains
