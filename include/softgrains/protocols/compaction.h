#pragma once
// Protocol "compaction": isotropic compaction of a sample in a box of four pressure-driven walls
// through increasing pressure levels, one output row per stable state (drivers/compaction_driver.h
// runs the levels), with an optional rigid preparation and checkpoints.
#include <softgrains/protocols/protocol.h>

#include <string>
#include <vector>

namespace softgrains
{
class CompactionProtocol : public Protocol
{
public:
  /// Subsection "Compaction".
  static void declare_parameters(dealii::ParameterHandler &prm);
  /// Fills p.compaction and p's rigid preparation settings; `selected`: it is the run's protocol
  /// (then the checks that only a run of it needs are made too).
  static void parse_parameters(dealii::ParameterHandler &prm, RunParameters &p, bool selected);
  /// Its parameters that only deformable grains read (the mass scaling of their levels).
  static std::vector<std::string> deformable_only() { return {"Compaction/Mass scaling"}; }

  std::string name() const override { return "compaction"; }
  bool        resumable() const override { return true; }
  int         run(const RunParameters &p, bool resume) const override;
};
} // namespace softgrains
