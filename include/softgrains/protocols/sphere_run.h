#pragma once
// What the 3D sphere protocols share: stepping a DemStepper with progress lines and SIGINT/SIGTERM
// handling, and the cosine path of a periodic box's sides (Göncü & Luding: "the boundaries were
// displaced using a cosine wave function to avoid shocks").
#include <softgrains/dem/dem_stepper.h>
#include <softgrains/dem/sphere_observables.h>
#include <softgrains/dem/sphere_scene.h>

#include <chrono>
#include <functional>
#include <ostream>
#include <string>

namespace softgrains
{
class RunOutput;
class BinaryOut;
class BinaryIn;

/// What every sphere protocol writes first: its line in the log (code, file, then `what`), the
/// scene's lines, and the starting gas as LAMMPS data when Spheres/Write LAMMPS data asks for it.
void open_sphere_run(RunOutput &out, const RunParameters &p, const SphereScene &scene, const DemSettings &ds,
                     const std::string &what);

/// How a sphere protocol prepares its sample: the random gas compressed along a cosine to v_0 in
/// 'Preparation time', relaxed at constant volume for 'Relaxation time', with a friction of its own
/// for every pair (< 0: the materials') and the tangential springs scaled.
struct PreparationSettings
{
  double initial_fraction = 0.6;  ///< v_0
  double time             = 0.1;  ///< s: gas -> v_0
  double relaxation_time  = 0.05; ///< s at v_0
  double friction         = -1.;
  double kt_factor        = 1.;
  /// Its five parameters, in the protocol's subsection (entered by the caller); v0_doc: what
  /// 'Initial volume fraction' is for that protocol.
  static void declare_parameters(dealii::ParameterHandler &prm, const char *default_v0, const std::string &v0_doc);
  /// Parses and checks them (v_0 above the gas's volume fraction); `where` names the subsection.
  static PreparationSettings parse_parameters(dealii::ParameterHandler &prm, const RunParameters &p, const std::string &where,
                                              bool selected);
  /// The laws of the preparation: the scene's with this friction and tangential stiffness.
  ContactLaws laws(const RunParameters &p) const;
};

/// Checkpoints: a SphereState's fields (the protocols' rows), written and read in one order.
void put_state(BinaryOut &out, const SphereState &s);
void get_state(BinaryIn &in, SphereState &s);

/// Whether a --resume run has a checkpoint to resume (its log is then continued).
bool has_checkpoint(const RunParameters &p, bool resume);

/// Steps a sphere protocol: progress lines, SIGINT/SIGTERM, checkpoints.
///
/// Checkpoints (<run>/checkpoint; docs/design.md, "Checkpoints of sphere runs"): a protocol is a
/// sequence of stages, each a block of code around one loop of steps, entered by `if
/// (run.stage())`. A checkpoint holds the stepper's state (DemStepper::save_state), the stage and
/// the steps of it done, the wall time so far and the protocol's own variables (the rows, the
/// values carried from stage to stage: what its save_state writes). A resumed run builds the
/// same scene, loads the checkpoint, skips the stages done and enters the one it stopped in at
/// the next step: it then writes the uninterrupted run's results bit for bit, with any process
/// count.
class SphereRun
{
public:
  /// progress_every: steps between progress lines (0: none); save: writes the rows so far (called
  /// before an interrupt is reported); started: when the run's wall time starts.
  SphereRun(DemStepper &stepper, Domain &domain, const Particles &particles, std::ostream &log, unsigned long progress_every,
            std::function<void()> save, unsigned rattler_contacts,
            std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now());

  /// Takes checkpoints in <run>/checkpoint: on SIGINT/SIGTERM and every 'Checkpoint interval' of
  /// wall time (Output; 0: only on a signal). save_state / load_state write and read the
  /// protocol's variables, in the same order. Removes a stale checkpoint unless `resume`.
  void enable_checkpoints(const RunParameters &p, bool resume, std::function<void(BinaryOut &)> save_state,
                          std::function<void(BinaryIn &)> load_state);
  /// With `resume` and a checkpoint: loads it (the stepper, the progress, the protocol's
  /// variables) and returns true; the caller then sets the laws its stage needs. Throws
  /// InputError when the checkpoint is of another case.
  bool resume();
  /// Enters the protocol's next stage: false when the checkpoint's run had finished it (the
  /// caller skips its block).
  bool stage();
  /// The stage's steps k = first .. n - 1, first = 0 or the step where the checkpoint stopped in
  /// it: before(k) sets the box's rates and says whether the step needs the virial; after(k)
  /// records, and returns true to end the stage there. Returns the steps of the stage run (by
  /// this process and those before a resume).
  unsigned long steps(const char *phase, unsigned long n, const std::function<bool(unsigned long k)> &before,
                      const std::function<bool(unsigned long k)> &after);
  /// The checkpoint is not needed once the run is done: removes it.
  void finish();

  /// A stage of steps: the box's sides (the periodic ones, all by the same factor) from scale a
  /// to b along a cosine in T seconds: rate = (ds/dt) / s at each step's midpoint. `wants_virial(k,
  /// n)` is asked before each step and `after_step(k, n)` called after it (k from 0 to n - 1).
  /// Returns n, the leg's steps.
  unsigned long cosine_leg(const char *phase, double a, double b, double T,
                           const std::function<bool(unsigned long k, unsigned long n)> &wants_virial,
                           const std::function<void(unsigned long k, unsigned long n)> &after_step);

  /// Wall time of the run, with the processes before a resume [s].
  double seconds() const
  {
    return earlier_seconds_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }

private:
  void progress_line(const char *phase);
  void write_checkpoint(unsigned long next_step);

  DemStepper                           &st_;
  Domain                               &d_;
  const Particles                      &p_;
  std::ostream                         &log_;
  unsigned long                         progress_;
  std::function<void()>                 save_;
  unsigned                              rattler_contacts_;
  std::chrono::steady_clock::time_point t0_;
  double                                earlier_seconds_ = 0.;
  // Checkpoints.
  std::string                           path_, fingerprint_;
  double                                interval_ = 0., last_checkpoint_ = 0.;
  bool                                  resume_ = false;
  std::function<void(BinaryOut &)>      save_state_;
  std::function<void(BinaryIn &)>       load_state_;
  unsigned                              stage_ = 0;           ///< stages entered
  unsigned                              resume_stage_ = 0;    ///< the checkpoint's stage (0: none)
  unsigned long                         resume_step_ = 0;     ///< its next step in that stage
};
} // namespace softgrains
