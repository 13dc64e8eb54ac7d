#include <softgrains/drivers/case_runner.h>
#include <softgrains/protocols/compaction.h>
#include <softgrains/drivers/compaction_driver.h>
#include <softgrains/io/atomic_file.h>
#include <softgrains/io/checkpoint.h>
#include <softgrains/core/parallel.h>

#include <algorithm>
#include <omp.h>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <random>
#include <set>

namespace softgrains
{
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

std::string preparation_fingerprint(const std::string &fingerprint)
{
  std::set<std::string> unused = {"Observables/Voronoi cells", "Observables/Single-grain b",
                                  "Observables/Single-grain phi_max"}; // analysis it never runs
  for (const std::vector<std::string> &keys : {DeformableGrainSettings::deformable_only(), NewtonSettings::parameter_keys(),
                                               CompactionProtocol::deformable_only(), NlgsSolver::node_contact_only()})
    unused.insert(keys.begin(), keys.end());
  return fingerprint_without(fingerprint, unused);
}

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
  const auto mesh = MeshTemplate::load(p.grain.mesh_file);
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
        remove_file(checkpoint_file); // a stale one must not be resumed later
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
  out.velocities.clear(); // the grains start from the prepared positions at rest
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

std::vector<unsigned> add_grains(const RunParameters &p, const DiskSample &sample, Scene &s)
{
  s.materials = MaterialTable(p.materials, p.friction_rule, p.wall_friction, p.friction_table);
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
  if (!sample.materials.empty())
    {
      for (unsigned i = 0; i < N; ++i)
        if (sample.materials[i] >= p.materials.size())
          throw InputError(p.file + ": subsection Sample, parameter 'Positions file': grain " + std::to_string(i + 1) +
                           " (data line) has material " + std::to_string(sample.materials[i]) +
                           ", but 'Number of materials' is " + std::to_string(p.materials.size()) +
                           " (materials are numbered from 0)");
      material = sample.materials;
    }
  if (p.deformable)
    {
      // One template for all grains, scaled per grain; orientations random (seeded) so that
      // no mesh direction is preferred.
      const auto                             mesh = MeshTemplate::load(p.grain.mesh_file);
      std::mt19937_64                        rng(p.sample.seed * 104729 + 3);
      std::uniform_real_distribution<double> U(0., 2. * M_PI);
      for (unsigned i = 0; i < N; ++i)
        s.deformable.emplace_back(mesh, i, sample.centres[i], sample.radii[i], material[i],
                                  NeoHookean::from_young_poisson(p.young_modulus, p.grain.poisson_ratio),
                                  p.materials[material[i]].density, choose_factorisation(mesh->n_dofs(), p.grain.dense_up_to, p.grain.mumps_from),
                                  U(rng));
    }
  else
    for (unsigned i = 0; i < N; ++i)
      s.add_grain(i, sample.centres[i], sample.radii[i], material[i]);
  s.fixed_rotations = p.fixed_rotations;
  return material;
}

void apply_initial_velocities(const RunParameters &p, const DiskSample &sample, Scene &s)
{
  if (sample.velocities.empty())
    return;
  for (unsigned i = 0; i < s.n_grains(); ++i)
    {
      if (s.fixed_rotations && sample.velocities[i].z() != 0.)
        throw InputError(p.file + ": subsection Sample, parameter 'Positions file': grain " + std::to_string(i + 1) +
                         " has a spin (" + std::to_string(sample.velocities[i].z()) +
                         " rad/s) but 'Grain rotations' is 'fixed': give 0 or set 'Grain rotations = free'");
      s.v[i] = sample.velocities[i];
    }
  for (unsigned i = 0; i < s.deformable.size(); ++i)
    {
      // The rigid motion V + omega e_z x (x - c) at every node, c the grain's centroid.
      DeformableGrain &g = s.deformable[i];
      const Vec3      &V = sample.velocities[i];
      const Vec2       c = g.centroid();
      for (unsigned a = 0; a < g.mesh().n_nodes(); ++a)
        {
          const Vec2 r = g.position(a) - c;
          g.v.segment<2>(2 * a) = V.head<2>() + V.z() * Vec2(-r.y(), r.x());
        }
    }
}

Scene build_scene(const RunParameters &p, const DiskSample &sample)
{
  Scene                       s;
  const std::vector<unsigned> material = add_grains(p, sample, s);
  const unsigned              N        = sample.radii.size();
  double mass = 0.;
  for (unsigned i = 0; i < N; ++i)
    mass += p.materials[material[i]].density * M_PI * sample.radii[i] * sample.radii[i];
  const double wall_mass = p.compaction.wall_mass > 0. ? p.compaction.wall_mass : mass / std::sqrt(double(N));
  add_box_walls(s, sample.width, sample.height, WallMode::force, wall_mass);
  s.finalize();
  apply_initial_velocities(p, sample, s);
  return s;
}

int run_case(const RunParameters &p, bool resume)
{
  if (p.threads > 0)
    omp_set_num_threads(p.threads);
  else if (parallel::size() > 1 && std::getenv("OMP_NUM_THREADS") == nullptr)
    // Threads = 0 under MPI: the machine's cores shared among its processes (two processes with
    // all the cores each oversubscribed the full case's FE by 1.7x, 2026-12-24).
    omp_set_num_threads(int(std::max(1u, unsigned(omp_get_num_procs()) / parallel::node_size())));
  if (!p.protocol)
    throw InputError(p.file + ": parameter 'Driver': no protocol was parsed (read the case with read_parameters)");
  return p.protocol->run(p, resume);
}
} // namespace softgrains
