#pragma once
// What a run does with its scene: compaction, calibration, ... ASPECT-style: one small
// interface, the implementations registered by name (the top-level parameter `Driver`), each
// declaring and parsing its own parameters (its own subsection of the .prm); io/ only calls
// declare_protocol_parameters() and parse_protocol(). Scenes (grains, walls, effects) know no
// protocol; a protocol builds its scene from the parameters and drives it with a stepper.
#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include <softgrains/core/types.h>

namespace dealii
{
class ParameterHandler;
}

namespace softgrains
{
struct RunParameters;

class Protocol
{
public:
  virtual ~Protocol() = default;
  virtual std::string name() const = 0;
  /// Whether it writes checkpoints, so that --resume continues an interrupted run.
  virtual bool resumable() const = 0;
  /// Runs the case p describes and writes its run folder. Returns 0 on success; throws
  /// NumericalError when a recorded state is not stable (after writing it, with the reason),
  /// Interrupted after the checkpoint a SIGINT/SIGTERM asked for.
  virtual int run(const RunParameters &p, bool resume) const = 0;
};

/// The registered protocols, by their `Driver` name.
std::vector<std::string> protocol_names();

/// Declares the top-level `Driver` and every protocol's own subsection.
void declare_protocol_parameters(dealii::ParameterHandler &prm);

/// Parses every protocol's subsection into p (each checks its own values; the checks that only
/// matter to a run of it only when it is the selected one) and returns the selected protocol.
/// The rest of p (file, grains, materials, time stepping, output) is parsed already: a
/// protocol's parameters may depend on it. Throws InputError naming p.file and the parameter.
std::shared_ptr<const Protocol> parse_protocol(dealii::ParameterHandler &prm, RunParameters &p);

/// A run whose states are not all stable has written them (marked, with the reason), but it is
/// not a success: NumericalError (exit code 3), not 0.
template <class State>
void fail_if_not_stable(const std::vector<State> &states, const char *what)
{
  const auto bad = std::count_if(states.begin(), states.end(), [](const State &s) { return !s.stable; });
  if (bad > 0)
    throw NumericalError("finished with " + std::to_string(bad) + " of " + std::to_string(states.size()) + " " + what +
                         " NOT STABLE (the reasons are in the log and in summary.json): they are not static states");
}
} // namespace softgrains
