#include <softgrains/drivers/case_runner.h>
#include <softgrains/drivers/calibration_driver.h>
#include <softgrains/drivers/compaction_driver.h>
#include <softgrains/io/atomic_file.h>
#include <softgrains/io/checkpoint.h>
#include <softgrains/io/run_output.h>

#include <algorithm>
#include <omp.h>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <random>
#include <unistd.h>

namespace softgrains
{
namespace
{
/// A case that cannot fit in this machine's memory stops before the sample is made (which
/// alone would take minutes for 10^9 grains), not with std::bad_alloc after it. Measured peak
/// resident memory on top of the ~150 MB of the libraries (2026-12-18, quickstart and
/// deformable_compaction_small with disk_q192): 3.6 kB per rigid disk, 2.6 kB per FE degree
/// of freedom of a deformable grain; the estimate takes 4 kB and 3 kB.
void check_memory(const RunParameters &p)
{
  const double per_grain = 4096. + (p.deformable ? 3072. * MeshTemplate::load(p.mesh_file)->n_dofs() : 0.);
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

DiskSample initial_sample(const RunParameters &p)
{
  try
    {
      return p.positions_file.empty() ? deposit(p.sample) : read_sample(p.positions_file, p.box_width, p.box_height);
    }
  catch (const InputError &e)
    {
      throw InputError(p.file + ": subsection Sample: " + e.what());
    }
}

Scene build_scene(const RunParameters &p) { return build_scene(p, initial_sample(p)); }

DiskSample prepare_rigid(const RunParameters &p, const DiskSample &sample, std::ostream &log,
                         const std::string &checkpoint_file, bool resume, double *seconds)
{
  const auto   t0 = std::chrono::steady_clock::now();
  RunParameters r = p;
  r.deformable    = false;
  r.compaction.levels.resize(1);
  r.compaction.mass_scale.clear(); // rigid disks: no stress-limited step
  // The disks need not be as still as the grains: those start at rest, and level 1 settles them.
  r.compaction.kinetic_tol *= p.preparation_kinetic_factor;
  // Rigid steps are cheap: the preparation gets at least the default cap, whatever the
  // deformable levels are allowed.
  r.compaction.max_level_steps = std::max(p.compaction.max_level_steps, 200000ul);
  // Its own time step: the ramp and the hold window keep their durations in seconds.
  if (p.preparation_time_step > 0.)
    {
      const double k            = p.time.h / p.preparation_time_step;
      r.time.h                  = p.preparation_time_step;
      r.compaction.ramp_steps   = unsigned(std::lround(p.compaction.ramp_steps * k));
      r.compaction.hold_window  = std::max(1u, unsigned(std::lround(p.compaction.hold_window * k)));
    }
  ObservableSettings obs = p.observables;
  obs.voronoi            = false;
  // The disks circumscribe the grains' polygons (the template is scaled to the disk's area, so
  // its vertices stand out of the disk): touching disks then leave polygons that do not overlap.
  const auto mesh = MeshTemplate::load(p.mesh_file);
  double     r_max = 0.;
  for (unsigned a : mesh->boundary)
    r_max = std::max(r_max, mesh->X[a].norm());
  DiskSample disks = sample;
  for (double &R : disks.radii)
    R *= mesh->area_scale * r_max;
  Scene            s     = build_scene(r, disks);
  MoreauJean       mj(s, r.time, r.contact_solver);
  CompactionDriver drv(s, mj, r.compaction, obs, log);
  // Its checkpoint holds only what the preparation reads (another Poisson ratio resumes it too).
  const std::string fingerprint = preparation_fingerprint(p.fingerprint);
  double            wall_before = 0.;
  if (!checkpoint_file.empty() && resume && std::filesystem::exists(checkpoint_file))
    {
      const CompactionProgress progress = read_checkpoint(checkpoint_file, fingerprint, mj);
      drv.resume_from(progress);
      wall_before = progress.wall_time;
      log << "rigid preparation resumed from " << checkpoint_file << " at step " << progress.level_steps << "\n";
    }
  else
    {
      if (!checkpoint_file.empty())
        std::filesystem::remove(checkpoint_file); // a stale one must not be resumed later
      log << "rigid preparation: " << s.n_grains() << " rigid disks to P/E = " << r.compaction.levels[0] << "\n";
    }
  drv.count_setup_time(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  std::function<void(const CompactionProgress &)> checkpoint;
  if (!checkpoint_file.empty())
    checkpoint = [&](const CompactionProgress &progress) { write_checkpoint(checkpoint_file, fingerprint, mj, progress); };
  std::vector<StableState> st;
  try
    {
      st = drv.run({}, checkpoint);
    }
  catch (const Interrupted &e)
    {
      throw Interrupted(std::string("rigid preparation ") + e.what(), e.resumable());
    }
  if (st.empty() || !st.back().stable)
    throw NumericalError("rigid preparation: the disks did not reach a stable state at the first pressure level "
                         "within 'Maximum steps per level'");
  Vec2 lo, hi;
  drv.box(lo, hi);
  DiskSample out = sample;
  out.width      = hi.x() - lo.x();
  out.height     = hi.y() - lo.y();
  for (unsigned i = 0; i < s.n_grains(); ++i)
    out.centres[i] = s.position(i) - lo;
  // Its whole wall time, with the processes before a resume.
  const double wall = wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (seconds)
    *seconds = wall;
  char line[200];
  std::snprintf(line, sizeof line, "rigid preparation done: phi %.5f, Z* %.3f, %lu steps, %.1f s\n", st.back().obs.phi,
                st.back().obs.Z_star, mj.steps(), wall);
  log << line << std::flush;
  return out;
}

Scene prepared_scene(const RunParameters &p, const DiskSample &sample, std::ostream &log)
{
  return p.deformable && p.rigid_preparation ? build_scene(p, prepare_rigid(p, sample, log)) : build_scene(p, sample);
}

Scene build_scene(const RunParameters &p, const DiskSample &sample)
{
  Scene            s;
  s.materials = MaterialTable(p.materials, p.friction_rule, p.wall_friction);
  for (const auto &[a, b, mu] : p.friction_table)
    s.materials.set_pair(a, b, mu);
  s.gravity = p.gravity;

  // Material k for round(fraction_k N) grains, in a shuffled order.
  const unsigned        N = sample.radii.size();
  std::vector<unsigned> material(N, 0);
  {
    unsigned next = 0;
    double   acc  = 0.;
    for (unsigned k = 0; k < p.materials.size(); ++k)
      {
        acc += p.material_fractions[k];
        const unsigned end = k + 1 == p.materials.size() ? N : std::min(N, unsigned(std::lround(acc * N)));
        for (; next < end; ++next)
          material[next] = k;
      }
    std::mt19937_64 rng(p.sample.seed * 7919 + 17);
    std::shuffle(material.begin(), material.end(), rng);
  }
  if (p.deformable)
    {
      // One template for all grains, scaled per grain; orientations random (seeded) so that
      // no mesh direction is preferred.
      const auto                             mesh = MeshTemplate::load(p.mesh_file);
      std::mt19937_64                        rng(p.sample.seed * 104729 + 3);
      std::uniform_real_distribution<double> U(0., 2. * M_PI);
      for (unsigned i = 0; i < N; ++i)
        s.deformable.emplace_back(mesh, i, sample.centres[i], sample.radii[i], material[i],
                                  NeoHookean::from_young_poisson(p.young_modulus, p.poisson_ratio),
                                  p.materials[material[i]].density, choose_factorisation(mesh->n_dofs(), p.dense_up_to),
                                  U(rng));
    }
  else
    for (unsigned i = 0; i < N; ++i)
      s.add_grain(i, sample.centres[i], sample.radii[i], material[i]);

  double mass = 0.;
  for (unsigned i = 0; i < N; ++i)
    mass += p.materials[material[i]].density * M_PI * sample.radii[i] * sample.radii[i];
  const double wall_mass = p.compaction.wall_mass > 0. ? p.compaction.wall_mass : mass / std::sqrt(double(N));
  add_box_walls(s, sample.width, sample.height, WallMode::force, wall_mass);
  s.finalize();
  return s;
}

namespace
{
/// A run whose states are not all stable has written them (marked, with the reason), but it is
/// not a success: exit code 3, not 0.
template <class State>
void fail_if_not_stable(const std::vector<State> &states, const char *what)
{
  const auto bad = std::count_if(states.begin(), states.end(), [](const State &s) { return !s.stable; });
  if (bad > 0)
    throw NumericalError("finished with " + std::to_string(bad) + " of " + std::to_string(states.size()) + " " + what +
                         " NOT STABLE (the reasons are in the log and in summary.json): they are not static states");
}

int run_calibration(const RunParameters &p)
{
  const auto   t0 = std::chrono::steady_clock::now();
  const double R  = 0.5 * p.sample.mean_diameter;
  Scene        scene;
  scene.materials = MaterialTable(p.materials, p.friction_rule, 0.); // Cantor: frictionless walls
  const auto mesh = MeshTemplate::load(p.mesh_file);
  // A facet, not a vertex, faces each wall: a compressed polygon touching a frictionless wall
  // with a vertex is an unstable equilibrium (turning lowers its energy).
  scene.deformable.emplace_back(mesh, 0, Vec2(R, R), R, 0, NeoHookean::from_young_poisson(p.young_modulus, p.poisson_ratio),
                                p.materials[0].density, choose_factorisation(mesh->n_dofs(), p.dense_up_to),
                                M_PI / mesh->boundary.size());
  add_box_walls(scene, 2. * R, 2. * R, WallMode::velocity, 0.);
  scene.finalize();
  RunOutput out(p);
  out.log() << "softgrains " << source_version() << ": " << p.file << "\n  calibration: one deformable grain, mesh " << mesh->name << " ("
            << mesh->cells.size() << " " << mesh->element_name() << " cells, " << mesh->n_dofs() << " DOFs), nu = " << p.poisson_ratio
            << "\n  output: " << out.directory() << "\n  data: " << data_directory() << "\n";
  MoreauJean        stepper(scene, p.time, p.contact_solver, p.newton);
  CalibrationDriver driver(scene, stepper, p.calibration, out.log());
  const auto states = driver.run([&](const CalibrationState &st) { out.record(st, scene, stepper); });
  out.finish(states, scene, stepper, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  fail_if_not_stable(states, "increments");
  return 0;
}
} // namespace

int run_case(const RunParameters &p, bool resume)
{
  if (p.threads > 0)
    omp_set_num_threads(p.threads);
  if (p.driver == "calibration")
    {
      if (resume)
        std::cout << "softgrains: calibration runs take no checkpoints (minutes); starting from the beginning\n";
      return run_calibration(p);
    }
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
      if (resume && read_preparation(prep, p.fingerprint, prepared))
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
          write_preparation(prep, p.fingerprint, prepared);
          std::filesystem::remove(prep_checkpoint); // the preparation file supersedes it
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
    std::filesystem::remove(checkpoint); // a stale one from an earlier run must not be resumed later
  if (preparation_seconds >= 0. && !resuming) // a resumed run has its own from the checkpoint
    out.set_preparation_seconds(preparation_seconds);
  const Effects e = scene.effects();
  out.log() << "softgrains " << source_version() << ": " << p.file << (resuming ? " (resumed from " + checkpoint + ")" : std::string()) << "\n  "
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
