#include <softgrains/core/parallel.h>
#include <softgrains/drivers/case_runner.h>
#include <softgrains/io/atomic_file.h>
#include <softgrains/io/checkpoint.h>
#include <softgrains/io/parameter_helpers.h>
#include <softgrains/io/parameters.h>
#include <softgrains/io/run_output.h>
#include <softgrains/protocols/dynamics.h>

#include <deal.II/base/parameter_handler.h>

#include <nlohmann/json.hpp>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

namespace softgrains
{
using dealii::ParameterHandler;
namespace Patterns = dealii::Patterns;

void DynamicsProtocol::declare_parameters(ParameterHandler &prm)
{
  prm.enter_subsection("Dynamics");
  prm.declare_entry("Duration", "0.1", Patterns::Double(0.),
                    "Simulated time of a dynamics run [s], > 0: the scene moves freely under gravity, its walls' "
                    "velocities or forces and its contacts from the grains' initial positions and velocities.");
  prm.declare_entry("Time series interval", "1e-3", Patterns::Double(0.),
                    "Simulated time between two rows of timeseries.csv [s] (energies, momenta, wall positions and "
                    "forces); 0: every step.");
  prm.declare_entry("Snapshot interval", "0", Patterns::Double(0.),
                    "Simulated time between two snapshots [s] (with Output/Snapshots = true); 0: at the start and "
                    "the end only.");
  prm.leave_subsection();
}

void DynamicsProtocol::parse_parameters(ParameterHandler &prm, RunParameters &p, bool selected)
{
  prm.enter_subsection("Dynamics");
  p.dynamics.duration          = prm.get_double("Duration");
  p.dynamics.series_interval   = prm.get_double("Time series interval");
  p.dynamics.snapshot_interval = prm.get_double("Snapshot interval");
  prm.leave_subsection();
  if (!selected)
    return;
  if (!(p.dynamics.duration > 0.))
    invalid(p.file, "subsection Dynamics, parameter 'Duration'", "must be > 0 (s)");
  if (p.dynamics.duration / p.time.h > 1e9)
    invalid(p.file, "subsection Dynamics, parameter 'Duration'",
            "is more than 10^9 time steps ('Time step' " + std::to_string(p.time.h) + " s): give a shorter duration");
  if (p.dynamics.series_interval > 0. && p.dynamics.duration / p.dynamics.series_interval > 1e7)
    invalid(p.file, "subsection Dynamics, parameter 'Time series interval'",
            "gives more than 10^7 rows over 'Duration': give a longer interval");
}

DynamicsRow measure_dynamics(const Scene &scene, const MoreauJean &stepper)
{
  DynamicsRow r;
  r.time = stepper.time();
  r.step = stepper.steps();
  const Vec2 g = scene.gravity;
  for (unsigned i = 0; i < scene.n_grains(); ++i)
    {
      const double m = scene.mass[i], R = scene.grains[i].radius;
      const Vec2   x = scene.position(i), v = scene.v[i].head<2>();
      const double w = scene.v[i].z();
      r.translational += 0.5 * m * v.squaredNorm();
      r.kinetic += 0.5 * m * (v.squaredNorm() + 0.5 * R * R * w * w);
      r.potential -= m * g.dot(x);
      r.momentum += m * v;
      r.angular_momentum += m * cross(x, v) + 0.5 * m * R * R * w;
    }
  for (const DeformableGrain &gr : scene.deformable)
    {
      // Consistent mass: p = sum_a (M v)_a, L = sum_a x_a x (M v)_a, potential -g . sum_a (M 1)_a x_a.
      const Eigen::VectorXd Mv = gr.mass_times(gr.v);
      Vec2                  p  = Vec2::Zero();
      for (unsigned a = 0; a < gr.mesh().n_nodes(); ++a)
        {
          const Vec2 pa = Mv.segment<2>(2 * a);
          p += pa;
          r.angular_momentum += cross(gr.position(a), pa);
        }
      r.momentum += p;
      r.kinetic += 0.5 * gr.v.dot(Mv);
      r.translational += 0.5 * p.squaredNorm() / gr.mass();
      r.elastic += gr.state().energy;
      r.potential -= gr.mass() * g.dot(gr.centroid());
    }
  r.wall_position.resize(scene.walls.size());
  for (unsigned w = 0; w < scene.walls.size(); ++w)
    r.wall_position[w] = scene.position(scene.wall_body(w));
  r.wall_force = wall_normal_forces(scene, stepper.contacts(), stepper.node_contacts(), stepper.last_step_size());
  for (const Contact &c : stepper.contacts())
    r.contacts += c.rn > 0.;
  for (const NodeContact &c : stepper.node_contacts())
    r.contacts += c.rn > 0.;
  return r;
}

namespace
{
/// Round-trip precision: a time series is read back to check conservation laws to round-off.
std::string num(double x) { return csv_number(x, 17); }

std::string series_csv(const Scene &scene, const std::vector<DynamicsRow> &rows)
{
  std::ostringstream o;
  o << "time,step,kinetic_energy,translational_kinetic_energy,elastic_energy,potential_energy,total_energy,"
       "momentum_x,momentum_y,angular_momentum,contacts,sweeps";
  for (const Wall &w : scene.walls)
    o << ",wall_" << w.name << "_x,wall_" << w.name << "_y,wall_" << w.name << "_force";
  o << "\n";
  for (const DynamicsRow &r : rows)
    {
      o << num(r.time) << "," << r.step << "," << num(r.kinetic) << "," << num(r.translational) << "," << num(r.elastic)
        << "," << num(r.potential) << "," << num(r.total()) << "," << num(r.momentum.x()) << "," << num(r.momentum.y())
        << "," << num(r.angular_momentum) << "," << r.contacts << "," << r.sweeps;
      for (unsigned w = 0; w < r.wall_force.size(); ++w)
        o << "," << num(r.wall_position[w].x()) << "," << num(r.wall_position[w].y()) << "," << num(r.wall_force[w]);
      o << "\n";
    }
  return o.str();
}

/// The scene of a dynamics run: the grains of the sample, the walls of subsection Scene (box:
/// the sample's box, fixed).
Scene dynamics_scene(const RunParameters &p, const DiskSample &sample)
{
  Scene s;
  add_grains(p, sample, s);
  if (p.walls.kind == SceneWalls::Kind::box)
    add_box_walls(s, sample.width, sample.height, WallMode::fixed, 0.);
  else
    for (const WallSpec &w : p.walls.list)
      s.add_wall(w.wall, w.point);
  // An infinite line has one side: a grain behind it would be pushed through at once. A segment
  // has two; a grain must not overlap it.
  for (unsigned w = 0; w < s.walls.size(); ++w)
    {
      const bool segment = s.walls[w].is_segment();
      if (segment && !s.deformable.empty())
        throw InputError(p.file + ": subsection Scene, parameter 'Walls': wall '" + s.walls[w].name +
                         "' is a segment, and segments touch rigid grains only: give the deformable grains lines "
                         "('point x y, normal nx ny')");
      for (unsigned i = 0; i < sample.radii.size(); ++i)
        {
          const double gap = s.wall_distance(w, sample.centres[i]) - sample.radii[i];
          if (gap < -1e-6 * sample.radii[i]) // a rounding of the input is pushed out at the first step
            throw InputError(p.file + ": subsection Scene, parameter 'Walls': grain " + std::to_string(i + 1) + " at (" +
                             num(sample.centres[i].x()) + ", " + num(sample.centres[i].y()) + ") overlaps wall '" +
                             s.walls[w].name + (segment ? "'" : "' or lies behind it") + " (gap " + num(gap) + " m)" +
                             (segment ? std::string() : std::string(": every grain must lie on the side its normal points to")));
        }
    }
  s.finalize();
  apply_initial_velocities(p, sample, s);
  return s;
}
} // namespace

int DynamicsProtocol::run(const RunParameters &p, bool resume) const
{
  if (resume)
    std::cout << "softgrains: dynamics runs take no checkpoints; starting from the beginning\n";
  const auto        t0     = std::chrono::steady_clock::now();
  const DiskSample  sample = initial_sample(p);
  Scene             scene  = dynamics_scene(p, sample); // before the run folder: bad input leaves nothing behind
  RunOutput         out(p);
  install_interrupt_handlers();
  MoreauJean        stepper(scene, p.time, p.contact_solver, p.newton);
  const DynamicsSettings &d = p.dynamics;
  const Effects     e      = scene.effects();
  out.log() << "softgrains " << source_version() << ": " << p.file << mpi_log_line() << "\n  dynamics: " << scene.n_grains() << " rigid grains, "
            << scene.deformable.size() << " deformable grains, " << scene.walls.size() << " walls, " << d.duration
            << " s in steps of " << p.time.h << " s; effects: " << (e.friction ? "friction" : "frictionless")
            << (e.gravity ? ", gravity" : "") << (e.deformable ? ", deformable" : "") << "\n  output: " << out.directory()
            << "\n";
  const unsigned long n_steps = std::max(1l, std::lround(d.duration / p.time.h));
  // Rows and snapshots at multiples of their intervals, in steps (the clock is a sum of steps).
  const unsigned long row_every  = d.series_interval > 0. ? std::max(1l, std::lround(d.series_interval / p.time.h)) : 1;
  const unsigned long snap_every = d.snapshot_interval > 0. ? std::max(1l, std::lround(d.snapshot_interval / p.time.h)) : n_steps;
  std::vector<DynamicsRow> rows{measure_dynamics(scene, stepper)};
  const double             scale = std::max({std::abs(rows[0].total()), rows[0].kinetic, 1e-300});
  out.snapshot(scene, stepper);
  double         max_energy_gain = 0.; // largest rise of the total energy over its start, J/m
  const unsigned progress        = p.progress_every;
  auto           write_series    = [&] { out.write("timeseries.csv", series_csv(scene, rows)); };
  for (unsigned long k = 1; k <= n_steps; ++k)
    {
      SolverReport rep;
      try
        {
          rep = stepper.step();
        }
      catch (const NumericalError &)
        {
          write_series(); // the rows up to the failure stay readable
          throw;
        }
      const bool         row = k % row_every == 0 || k == n_steps;
      if (row)
        {
          rows.push_back(measure_dynamics(scene, stepper));
          rows.back().sweeps = rep.sweeps;
          max_energy_gain    = std::max(max_energy_gain, rows.back().total() - rows[0].total());
          if (!std::isfinite(rows.back().total()))
            throw NumericalError("dynamics: the energy is not finite at t = " + num(stepper.time()) + " s");
        }
      if (k % snap_every == 0 || k == n_steps)
        {
          out.snapshot(scene, stepper);
          write_series();
        }
      if (progress > 0 && k % progress == 0)
        {
          const DynamicsRow r = row ? rows.back() : measure_dynamics(scene, stepper);
          char              line[200];
          std::snprintf(line, sizeof line, "step %lu/%lu  t %.4e s  KE %.4e  total energy %.6e J/m  contacts %u  wall %.0f s\n", k,
                        n_steps, stepper.time(), r.kinetic, r.total(), r.contacts,
                        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
          out.log() << line;
        }
      if (interrupt_requested())
        {
          write_series();
          throw Interrupted("dynamics run interrupted at t = " + num(stepper.time()) + " s; " + out.directory() +
                              "/timeseries.csv holds the rows so far (dynamics runs take no checkpoints)",
                            false);
        }
    }
  write_series();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  using Json        = nlohmann::ordered_json;
  Json               o;
  const DynamicsRow &a = rows.front(), &b = rows.back();
  o["parameter_file"]  = p.file;
  o["driver"]          = "dynamics";
  o["complete"]        = true;
  o["source"]          = source_version();
  o["grain_model"]     = p.deformable ? "deformable" : "rigid";
  o["machine"]         = machine_description();
  o["processes"]         = parallel::size(); // MPI processes (core/parallel.h)
  o["threads"]         = p.threads;
  o["settings"]        = fingerprint_settings(p.fingerprint);
  o["n_grains"]        = scene.n_grains() + scene.deformable.size();
  o["n_walls"]         = scene.walls.size();
  o["duration"]        = d.duration;
  o["time_step"]       = p.time.h;
  o["steps"]           = stepper.steps();
  o["step_cuts"]       = stepper.step_cuts();
  o["rows"]            = rows.size();
  o["energy"]          = {{"start", a.total()}, {"end", b.total()}, {"kinetic_start", a.kinetic}, {"kinetic_end", b.kinetic},
                          {"max_gain_over_start", max_energy_gain}, {"max_gain_relative", max_energy_gain / scale}};
  o["momentum"]        = {{"start", {a.momentum.x(), a.momentum.y()}}, {"end", {b.momentum.x(), b.momentum.y()}}};
  o["angular_momentum"] = {{"start", a.angular_momentum}, {"end", b.angular_momentum}};
  Json walls           = Json::array();
  for (unsigned w = 0; w < scene.walls.size(); ++w)
    walls.push_back({{"name", scene.walls[w].name},
                     {"end_point", {b.wall_position[w].x(), b.wall_position[w].y()}},
                     {"end_force", b.wall_force[w]}});
  o["walls"]     = walls;
  const StepTimings &t = stepper.timings();
  o["wall_time"] = {{"total", wall}, {"fe", t.fe}, {"detection", t.detection}, {"nlgs", t.nlgs}};
  struct rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  o["peak_memory_mb"] = usage.ru_maxrss / 1024.;
  out.write("summary.json", o.dump(2) + "\n");
  char line[200];
  std::snprintf(line, sizeof line, "done: %lu steps, t = %.6g s, in %.2f s; total energy %.6e -> %.6e J/m\n", stepper.steps(),
                stepper.time(), wall, a.total(), b.total());
  out.log() << line;
  // Contacts only dissipate and no work is done on walls that stay fixed: a rise of the total
  // energy then means the steps are too long for the scene (or the walls did work).
  if (max_energy_gain > 1e-3 * scale)
    {
      std::snprintf(line, sizeof line,
                    "warning: the total energy rose by up to %.3g J/m (%.2g of its start) during the run: work of "
                    "moving or force-driven walls, or a time step too long for the scene\n",
                    max_energy_gain, max_energy_gain / scale);
      out.log() << line;
    }
  out.plot("plot_dynamics.py", "energy.png, momentum.png");
  out.log() << "results: " << out.directory() << "/timeseries.csv, summary.json"
            << (p.snapshots ? ", snapshots.pvd (ParaView)" : "") << "\n";
  return 0;
}
} // namespace softgrains
