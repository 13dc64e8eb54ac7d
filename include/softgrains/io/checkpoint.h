#pragma once
// Checkpoint and restart of compaction runs: <run folder>/checkpoint holds the parameters'
// fingerprint, the stepper's state (bodies, grains, clock, warm-start impulses), the driver's
// progress (level, steps into it, recorded states) and the output's bookkeeping (snapshot
// list). It is written atomically (checkpoint.tmp, then rename): an interrupted write leaves the
// previous checkpoint. A resumed run repeats the uninterrupted one step for step.
#include <softgrains/drivers/compaction_driver.h>

#include <string>

namespace softgrains
{
class BinaryOut;
class BinaryIn;

/// SIGINT and SIGTERM (Ctrl-C, a batch system's time limit) set a flag instead of killing the
/// process; the compaction driver checks it after every step, writes a checkpoint and stops.
/// A second signal kills as usual.
void install_interrupt_handlers();
bool interrupt_requested();
/// For tests: raise or clear the flag by hand.
void set_interrupt_requested(bool on);

std::string checkpoint_path(const std::string &run_directory);

/// `output_state` writes the run folder's own bookkeeping (RunOutput::save_state).
void write_checkpoint(const std::string &path, const std::string &fingerprint, const MoreauJean &stepper,
                      const CompactionProgress &progress, const std::function<void(BinaryOut &)> &output_state = {});

/// Restores the stepper (built from the same parameters) and returns the progress; output_state
/// reads what write_checkpoint's output_state wrote. Throws InputError naming the file when it
/// is not a checkpoint of this case (with the first parameter line that differs).
CompactionProgress read_checkpoint(const std::string &path, const std::string &fingerprint, MoreauJean &stepper,
                                   const std::function<void(BinaryIn &)> &output_state = {});
} // namespace softgrains
