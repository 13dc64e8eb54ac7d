#pragma once
// Checkpoint and restart of compaction runs: <run folder>/checkpoint holds the parameters'
// fingerprint, the stepper's state (bodies, grains, clock, warm-start impulses), the driver's
// progress (level, steps into it, recorded states) and the output's bookkeeping (snapshot
// list). It is written atomically (checkpoint.tmp, then rename): an interrupted write leaves the
// previous checkpoint. A resumed run repeats the uninterrupted one step for step.
#include <softgrains/core/interrupt.h>
#include <softgrains/drivers/compaction_driver.h>

#include <string>

namespace softgrains
{
class BinaryOut;
class BinaryIn;
struct DiskSample;

/// SIGINT and SIGTERM (Ctrl-C, a batch system's time limit) set a flag instead of killing the
/// process; the compaction driver checks it after every step, writes a checkpoint and stops.
/// A second signal kills as usual. Unblocks both (the launcher blocks them until the handlers
/// are in place).
/// (interrupt_requested() and set_interrupt_requested() are in core/interrupt.h.)
void install_interrupt_handlers();

std::string checkpoint_path(const std::string &run_directory);
/// <run folder>/preparation.checkpoint: the rigid preparation's own checkpoint while it runs
/// (removed once <run folder>/preparation is written).
std::string preparation_checkpoint_path(const std::string &run_directory);

/// `output_state` writes the run folder's own bookkeeping (RunOutput::save_state).
void write_checkpoint(const std::string &path, const std::string &fingerprint, const MoreauJean &stepper,
                      const CompactionProgress &progress, const std::function<void(BinaryOut &)> &output_state = {});

/// Restores the stepper (built from the same parameters) and returns the progress; output_state
/// reads what write_checkpoint's output_state wrote. Throws InputError naming the file when it
/// is not a checkpoint of this case (with the first parameter line that differs).
CompactionProgress read_checkpoint(const std::string &path, const std::string &fingerprint, MoreauJean &stepper,
                                   const std::function<void(BinaryIn &)> &output_state = {});

/// Sphere runs (protocols/sphere_run.h): <run folder>/checkpoint with its own stamp and format
/// version, the parameters' fingerprint, then what `body` writes (the stepper, the protocol's
/// progress). Atomic, written by the root under MPI.
void write_sphere_checkpoint(const std::string &path, const std::string &fingerprint,
                             const std::function<void(BinaryOut &)> &body);
/// Calls `body` on the bytes after the header and returns true; false when there is no such
/// file. Throws InputError naming the file when it is not a sphere checkpoint of this case (with
/// the first parameter line that differs), of another format version, or has bytes left over.
bool read_sphere_checkpoint(const std::string &path, const std::string &fingerprint, const std::function<void(BinaryIn &)> &body);

/// <run folder>/preparation: the disks as the rigid preparation left them (the deformable
/// grains' reference positions), written once after the preparation, atomically, with the
/// fingerprint the caller gives (the preparation's: preparation_fingerprint, case_runner.h). A resumed run reads it instead of repeating the preparation (10-15
/// minutes at 1500 grains).
std::string preparation_path(const std::string &run_directory);
void        write_preparation(const std::string &path, const std::string &fingerprint, const DiskSample &prepared);
/// False when there is no such file or it was written with another fingerprint (then the
/// preparation is repeated); throws InputError naming the file when it is corrupt.
bool read_preparation(const std::string &path, const std::string &fingerprint, DiskSample &prepared);
} // namespace softgrains
