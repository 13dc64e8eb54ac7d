#pragma once
// The interrupt flag that SIGINT and SIGTERM raise (handlers in src/io/checkpoint.cc). A driver
// checks it after every step, writes its checkpoint and stops. A step that is still running
// long after the signal (a huge contact problem: thousands of sweeps over millions of pairs) is
// dropped from inside the contact solver once interrupt_grace_seconds have passed, so that a
// batch system's SIGTERM is answered before its SIGKILL (SLURM waits 30 s by default); the last
// checkpoint written before it then resumes the run.
namespace softgrains
{
bool interrupt_requested();
/// For tests: raise or clear the flag by hand.
void set_interrupt_requested(bool on);

constexpr double interrupt_grace_seconds = 5.;
} // namespace softgrains
