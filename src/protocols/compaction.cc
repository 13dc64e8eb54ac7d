#include <softgrains/drivers/case_runner.h>
#include <softgrains/drivers/compaction_driver.h>
#include <softgrains/io/atomic_file.h>
#include <softgrains/io/checkpoint.h>
#include <softgrains/io/parameter_helpers.h>
#include <softgrains/io/parameters.h>
#include <softgrains/io/run_output.h>
#include <softgrains/protocols/compaction.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <unistd.h>

namespace softgrains
{
using dealii::ParameterHandler;
namespace Patterns = dealii::Patterns;

void CompactionProtocol::declare_parameters(ParameterHandler &prm)
{
  prm.enter_subsection("Compaction");
  prm.declare_entry("Pressure levels", "1e-4", Patterns::List(Patterns::Double(0.), 1),
                    "Increasing pressure levels P/E [-], comma separated; each is held until stable.");
  prm.declare_entry("Unloading levels", "", Patterns::Anything(),
                    "Empty: none. Otherwise decreasing levels P/E [-], comma separated, all below the last 'Pressure "
                    "levels' one, applied after it (isotropic decompression; seed 002 fits its Eq. 1-3 to this "
                    "branch, summary.json 'analysis.goncu2010'). Each is held until stable like the loading levels.");
  prm.declare_entry("Cycles", "1", Patterns::Integer(1),
                    "With 'Unloading levels': loading-unloading cycles; cycle 2 and later reload through the "
                    "'Pressure levels' above the last unloading level, then unload again. compaction.csv's column "
                    "'branch' numbers them: 0 the first loading, 1 its unloading, 2 the reloading, ...");
  prm.declare_entry("Ramp steps", "500", Patterns::Integer(0), "Steps of the geometric ramp from one level to the next.");
  prm.declare_entry("Hold window", "500", Patterns::Integer(1),
                    "Steps between two stability checks: a level is stable when phi changed by less than "
                    "'Stability tolerance' (relative) over one window.");
  prm.declare_entry("Stability tolerance", "5e-4", Patterns::Double(0.), "Relative change of phi over a hold window [-].");
  prm.declare_entry("Kinetic energy tolerance", "0", Patterns::Double(0.),
                    "With > 0, a level is stable only when also the translational kinetic energy of the grains "
                    "(centre-of-mass motion; spinning rattlers keep theirs for ever) is below this times P x box "
                    "area [-]. 0 = phi alone.");
  prm.declare_entry("Kinetic energy measure", "instant", Patterns::Selection("instant|window mean"),
                    "What 'Kinetic energy tolerance' is compared with: instant, the translational kinetic energy "
                    "at the step of the check; window mean, its mean over the hold window just done (not caught "
                    "by a trough of an oscillation). docs/accuracy_vs_cost.md, \"Kinetic energy criterion\".");
  prm.declare_entry("Kinetic energy frame", "box", Patterns::Selection("box|centre of mass"),
                    "The frame of the translational kinetic energy that 'Kinetic energy tolerance' tests: box (the "
                    "grains' velocities as they are) or centre of mass (relative to the grains' common centre of "
                    "mass). Four pressure-driven walls hold the sample nowhere: a net momentum drifts grains and walls "
                    "together for ever (measured: all of the 1.4e-5 P V that kept a 200-grain unloading level from "
                    "being stable), and a drifting sample is static in its own frame. A NOT STABLE level's reason "
                    "gives the share of that drift and of the rattlers.");
  prm.declare_entry("Stress balance tolerance", "1e-2", Patterns::Double(0.),
                    "A level is stable only when also the granular (Love-Weber) pressure of the contact forces "
                    "matches the applied one: |P_sigma / P - 1| below this [-]. 0 = not checked (not advised: "
                    "phi can stay still while the load is not carried). Whatever it is, a state without "
                    "force-carrying contacts is never stable.");
  prm.declare_entry("Maximum steps per level", "200000", Patterns::Integer(1),
                    "A level that is not stable after this many steps is recorded as not stable.");
  prm.declare_entry("Wall mass", "0", Patterns::Double(0.),
                    "Mass of each force-driven wall [kg/m]; 0: total grain mass / sqrt(N_p).");
  prm.declare_entry("Mass scaling", "0", Patterns::Double(0.),
                    "Deformable grains only. 0: off. c > 0: at each pressure level, with P the highest pressure of "
                    "its ramp (its own when loading, the previous level's when unloading), the masses of the grains and "
                    "walls are the materials' times s = max(1, 4 c^2 P h^2 / (rho R^2)) (R the mean radius, rho "
                    "the lowest density, h the time step), so that the step limit of a pre-stressed grain, "
                    "R sqrt(s rho / (4 P)), is c times the time step. The stable states are static and do not "
                    "depend on the masses; the dynamics towards them does. Measured (docs/accuracy_vs_cost.md, "
                    "'Quasi-static mass scaling'): reduced Cantor curves at nu = 0.499, c = 1.5: mu = 0.4 phi within "
                    "4.3e-5 and 41 % less CPU time, mu = 0 phi within 3.1e-4 and 48 % less.");
  prm.declare_entry("Preparation", "none", Patterns::Selection("none|rigid"),
                    "Deformable grains only. rigid: the deposited sample is first compacted as rigid disks (same "
                    "radii, friction, walls, stability criteria, the kinetic energy one times 'Preparation kinetic energy factor'; at "
                    "least 200000 steps) to the first pressure level; the deformable grains "
                    "start from those positions at rest. It replaces thousands of FE steps of the collapse of the "
                    "loose deposit, which also sets frictionless polygons spinning (docs/design.md). none: the "
                    "deformable grains compact the deposit themselves.");
  prm.declare_entry("Preparation kinetic energy factor", "1", Patterns::Double(1.),
                    "With Preparation = rigid and 'Kinetic energy tolerance' > 0: the rigid disks are stable at "
                    "the first level when their translational kinetic energy is below this times 'Kinetic energy "
                    "tolerance' x P x box area (phi and the stress balance as the levels) [-], >= 1. 1: as the "
                    "levels. The deformable grains start at rest either way and their level 1 settles the "
                    "rest (docs/accuracy_vs_cost.md, 'Rigid preparation criterion').");
  prm.declare_entry("Preparation time step", "0", Patterns::Double(0.),
                    "With Preparation = rigid: the rigid disks' time step [s]; 0 = 'Time step'. Rigid NSCD "
                    "takes steps far longer than the grains' FE need; the preparation's ramp and hold window "
                    "keep their physical durations ('Ramp steps' and 'Hold window' x 'Time step') "
                    "(docs/accuracy_vs_cost.md, 'Rigid compaction: time step').");
  prm.leave_subsection();
}

void CompactionProtocol::parse_parameters(ParameterHandler &prm, RunParameters &p, bool selected)
{
  const std::string &file = p.file;
  prm.enter_subsection("Compaction");
  p.compaction.levels          = doubles(prm.get("Pressure levels"));
  const std::string unloading  = prm.get("Unloading levels");
  const unsigned    cycles     = prm.get_integer("Cycles");
  p.compaction.young_modulus   = p.young_modulus;
  p.compaction.ramp_steps      = prm.get_integer("Ramp steps");
  p.compaction.hold_window     = prm.get_integer("Hold window");
  p.compaction.stability_tol   = prm.get_double("Stability tolerance");
  p.compaction.max_level_steps = prm.get_integer("Maximum steps per level");
  p.compaction.kinetic_tol     = prm.get_double("Kinetic energy tolerance");
  p.compaction.kinetic_window_mean = prm.get("Kinetic energy measure") == "window mean";
  p.compaction.kinetic_centre_of_mass_frame = prm.get("Kinetic energy frame") == "centre of mass";
  p.compaction.stress_tol      = prm.get_double("Stress balance tolerance");
  p.compaction.wall_mass       = prm.get_double("Wall mass");
  p.rigid_preparation          = prm.get("Preparation") == "rigid";
  p.preparation_kinetic_factor = prm.get_double("Preparation kinetic energy factor");
  p.preparation_time_step      = prm.get_double("Preparation time step");
  const double mass_scaling    = prm.get_double("Mass scaling");
  prm.leave_subsection();
  check_increasing(file, "subsection Compaction, parameter 'Pressure levels'", p.compaction.levels, true);
  p.compaction.branch.assign(p.compaction.levels.size(), 0u);
  if (!unloading.empty())
    {
      const char *where = "subsection Compaction, parameter 'Unloading levels'";
      std::vector<double> down;
      for (const std::string &x : dealii::Utilities::split_string_list(unloading))
        {
          char        *end = nullptr;
          const double v   = std::strtod(x.c_str(), &end);
          if (x.empty() || *end != '\0' || !std::isfinite(v))
            invalid(file, where, "'" + x + "' is not a number (a comma-separated list of decreasing levels P/E)");
          down.push_back(v);
        }
      for (std::size_t k = 0; k < down.size(); ++k)
        {
          if (!(down[k] > 0.))
            invalid(file, where, "every value must be > 0");
          if (k > 0 && !(down[k] < down[k - 1]))
            invalid(file, where, "values must decrease");
        }
      const std::vector<double> up = p.compaction.levels;
      if (!(down.front() < up.back()))
        invalid(file, where, "the first value must be below the last 'Pressure levels' one (" + std::to_string(up.back()) + ")");
      for (unsigned c = 0; c < cycles; ++c)
        {
          if (c > 0)
            for (double x : up)
              if (x > down.back())
                p.compaction.levels.push_back(x), p.compaction.branch.push_back(2 * c);
          for (double x : down)
            p.compaction.levels.push_back(x), p.compaction.branch.push_back(2 * c + 1);
        }
    }
  else if (cycles != 1)
    invalid(file, "subsection Compaction, parameter 'Cycles'", "needs 'Unloading levels' (without them there is one loading only): leave it at 1");
  if (selected && p.compaction.ramp_steps + p.compaction.hold_window > p.compaction.max_level_steps)
    invalid(file, "subsection Compaction, parameter 'Ramp steps'",
            "with 'Hold window' " + std::to_string(p.compaction.hold_window) + ", " +
              std::to_string(p.compaction.ramp_steps) + " ramp steps leave no hold window within 'Maximum steps per level' (" +
              std::to_string(p.compaction.max_level_steps) + "): no level could become stable");
  if (p.preparation_kinetic_factor != 1. && !(p.deformable && p.rigid_preparation && p.compaction.kinetic_tol > 0.))
    invalid(file, "subsection Compaction, parameter 'Preparation kinetic energy factor'",
            "applies only to a rigid preparation with a kinetic energy criterion (Grain model = deformable, "
            "Preparation = rigid, 'Kinetic energy tolerance' > 0): leave it at 1");
  if (p.preparation_time_step > 0. && !(p.deformable && p.rigid_preparation))
    invalid(file, "subsection Compaction, parameter 'Preparation time step'",
            "applies only to a rigid preparation (Grain model = deformable, Preparation = rigid): leave it at 0");
  if (mass_scaling > 0.)
    {
      if (!p.deformable)
        invalid(file, "subsection Compaction, parameter 'Mass scaling'",
                "applies to deformable grains only (Grain model = deformable); rigid disks have no step limit "
                "from their stress: set it to 0");
      // The pre-stressed rotation mode of a grain under mean stress P limits the implicit step to
      // h* = R sqrt(rho / (4 P)) (docs/design.md, "Step cuts"); s makes h* = c h.
      double rho = HUGE_VAL;
      for (const Material &m : p.materials)
        rho = std::min(rho, m.density);
      const double R = 0.5 * p.sample.mean_diameter;
      // The highest pressure of the level's ramp: its target when loading, the previous level when
      // unloading (a ramp down from P/E 0.0574 at the scale of its target 0.0279 left the grains
      // at their step limit and Newton failed at every step cut, seed 002 at mu = 10).
      for (std::size_t k = 0; k < p.compaction.levels.size(); ++k)
        {
          const double level = std::max(p.compaction.levels[k], k > 0 ? p.compaction.levels[k - 1] : 0.);
          p.compaction.mass_scale.push_back(
            std::max(1., 4. * mass_scaling * mass_scaling * level * p.young_modulus * p.time.h * p.time.h / (rho * R * R)));
        }
    }
  if (selected && p.walls.kind != SceneWalls::Kind::box)
    invalid(file, "subsection Scene, parameter 'Walls'",
            "Driver = compaction drives the four walls of the sample's box by the pressure levels: set Walls = box");
  p.compaction.progress_every     = p.progress_every;
  p.compaction.checkpoint_seconds = p.checkpoint_seconds;
}

namespace
{
/// A case that cannot fit in this machine's memory stops before the sample is made (which
/// alone would take minutes for 10^9 grains), not with std::bad_alloc after it. Measured peak
/// resident memory on top of the ~150 MB of the libraries (2026-12-18, quickstart and
/// deformable_compaction_small with disk_q192): 3.6 kB per rigid disk, 2.6 kB per FE degree
/// of freedom of a deformable grain; the estimate takes 4 kB and 3 kB.
void check_memory(const RunParameters &p)
{
  const double per_grain = 4096. + (p.deformable ? 3072. * MeshTemplate::load(p.grain.mesh_file)->n_dofs() : 0.);
  const double need      = 150e6 + per_grain * double(p.sample.n_grains);
  const double have      = double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGE_SIZE));
  if (have > 0. && need > have)
    {
      char msg[300];
      std::snprintf(msg, sizeof msg,
                    "%u grains need about %.3g GB of memory (%.3g kB each), this machine has %.3g GB: give fewer grains%s",
                    p.sample.n_grains, need / 1e9, per_grain / 1e3, have / 1e9, p.deformable ? " or a coarser mesh" : "");
      throw InputError(p.file + ": subsection Sample, parameter 'Number of grains': " + msg);
    }
}
} // namespace

int CompactionProtocol::run(const RunParameters &p, bool resume) const
{
  const auto        t0         = std::chrono::steady_clock::now();
  if (p.positions_file.empty())
    check_memory(p);
  const DiskSample  sample     = initial_sample(p);
  Scene             scene      = build_scene(p, sample); // before the run folder: bad input leaves nothing behind
  const std::string checkpoint = checkpoint_path(p.output_directory);
  const bool        resuming   = resume && std::filesystem::exists(checkpoint);
  // A run stopped during its rigid preparation has only the preparation's checkpoint: its log
  // goes on too.
  const bool resuming_preparation = resume && !resuming && p.deformable && p.rigid_preparation &&
                                    std::filesystem::exists(preparation_checkpoint_path(p.output_directory));
  RunOutput out(p, resuming || resuming_preparation);
  // Before the preparation: a SIGINT/SIGTERM during it leaves its checkpoint too.
  install_interrupt_handlers();
  double preparation_seconds = -1.; // made by this run, with the processes before a resume
  double earlier_seconds     = 0.;  // of those, the part before this process
  if (p.deformable && p.rigid_preparation)
    {
      // A resumed run reads the prepared disks back (the checkpoint checks the grains'
      // reference positions against them); without the file it repeats the preparation, which
      // is deterministic. --resume without a checkpoint also reads a preparation stored by a
      // case with the same preparation_fingerprint() (e.g. another Poisson ratio).
      const std::string prep     = preparation_path(out.directory());
      DiskSample        prepared = sample;
      if (resume && read_preparation(prep, preparation_fingerprint(p.fingerprint), prepared))
        {
          out.log() << "rigid preparation read from " << prep << "\n";
          scene = build_scene(p, prepared);
        }
      else
        {
          if (resuming)
            out.log() << "repeating the rigid preparation to rebuild the grains\n";
          const std::string prep_checkpoint = preparation_checkpoint_path(out.directory());
          const auto        t_prep          = std::chrono::steady_clock::now();
          prepared = prepare_rigid(p, sample, out.log(), prep_checkpoint, resume, &preparation_seconds);
          earlier_seconds = std::max(
            0., preparation_seconds - std::chrono::duration<double>(std::chrono::steady_clock::now() - t_prep).count());
          write_preparation(prep, preparation_fingerprint(p.fingerprint), prepared);
          remove_file(prep_checkpoint); // the preparation file supersedes it
          scene = build_scene(p, prepared);
        }
    }
  MoreauJean        stepper(scene, p.time, p.contact_solver, p.newton);
  CompactionDriver  driver(scene, stepper, p.compaction, p.observables, out.log());
  double            wall_before = earlier_seconds; // the run's wall time before this process
  if (resuming)
    {
      const CompactionProgress progress =
        read_checkpoint(checkpoint, p.fingerprint, stepper, [&](BinaryIn &in) { out.load_state(in); });
      out.restore_states(progress.states);
      driver.resume_from(progress);
      wall_before += progress.wall_time;
    }
  else
    remove_file(checkpoint); // a stale one from an earlier run must not be resumed later
  if (preparation_seconds >= 0. && !resuming) // a resumed run has its own from the checkpoint
    out.set_preparation_seconds(preparation_seconds);
  const Effects e = scene.effects();
  out.log() << "softgrains " << source_version() << ": " << p.file << (resuming ? " (resumed from " + checkpoint + ")" : std::string()) << mpi_log_line() << "\n  "
            << scene.n_grains() << " rigid grains, " << scene.deformable.size() << " deformable grains, effects: "
            << (e.friction ? "friction" : "frictionless") << (e.gravity ? ", gravity" : "")
            << (p.snapshots ? ", snapshots" : "") << (p.plots ? ", plots" : "") << "\n  output: " << out.directory()
            << "\n  data: " << data_directory() << "\n";
  if (resume && !resuming)
    out.log() << "  no checkpoint in " << out.directory() << ": starting from the beginning\n";
  driver.count_setup_time(earlier_seconds + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  const auto states = driver.run([&](const StableState &st) { out.record(st, scene, stepper); },
                                 [&](const CompactionProgress &progress) {
                                   write_checkpoint(checkpoint, p.fingerprint, stepper, progress,
                                                    [&](BinaryOut &o) { out.save_state(o); });
                                 });
  const double wall = wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.finish(states, scene, stepper, wall);
  fail_if_not_stable(states, "pressure levels");
  return 0;
}
} // namespace softgrains
