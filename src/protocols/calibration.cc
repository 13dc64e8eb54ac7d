#include <softgrains/drivers/calibration_driver.h>
#include <softgrains/drivers/case_runner.h>
#include <softgrains/io/atomic_file.h>
#include <softgrains/io/parameter_helpers.h>
#include <softgrains/io/parameters.h>
#include <softgrains/io/run_output.h>
#include <softgrains/protocols/calibration.h>

#include <deal.II/base/parameter_handler.h>

#include <chrono>
#include <cmath>
#include <iostream>

namespace softgrains
{
using dealii::ParameterHandler;
namespace Patterns = dealii::Patterns;

void CalibrationProtocol::declare_parameters(ParameterHandler &prm)
{
  prm.enter_subsection("Calibration");
  prm.declare_entry("Control", "strain", Patterns::Selection("strain|pressure"),
                    "strain: the walls are moved to the box side of each 'Packing fractions' target; pressure: "
                    "force-driven walls apply each of 'Pressure levels' (a pressure-step test).");
  prm.declare_entry("Pressure levels", "0.01, 0.1, 0.5", Patterns::List(Patterns::Double(0.), 1),
                    "Increasing applied P_p/E [-] under pressure control; the wall forces ramp linearly from the "
                    "previous level over 'Ramp steps' (1 = a sudden step).");
  prm.declare_entry("Wall mass", "0", Patterns::Double(0.),
                    "Mass of each force-driven wall under pressure control [kg/m]; 0 = the grain's mass.");
  prm.declare_entry("Packing fractions", "0.80, 0.82, 0.84, 0.86, 0.88, 0.90, 0.92, 0.94, 0.95, 0.96, 0.97, 0.975",
                    Patterns::List(Patterns::Double(0.786, 0.9999), 1),
                    "Increasing targets phi_p = A_grain / L^2 [-], each above pi/4.");
  prm.declare_entry("Ramp steps", "50", Patterns::Integer(1),
                    "Steps over which the walls move to the next target (or the pressure ramps to the next level).");
  prm.declare_entry("Hold window", "20", Patterns::Integer(1),
                    "Steps between two checks; an increment is stable when P_p (strain control) or phi_p "
                    "(pressure control) changed by less than 'Stability tolerance' (relative) over one window.");
  prm.declare_entry("Stability tolerance", "1e-4", Patterns::Double(0.),
                    "Relative change of P_p (strain control) or phi_p (pressure control) over a hold window [-].");
  prm.declare_entry("Stress balance tolerance", "1e-3", Patterns::Double(0.),
                    "Pressure control: an increment is stable only when also the measured wall pressure P_p (the "
                    "contact forces on the walls) matches the applied one, |P_p / P - 1| below this [-]. Under both "
                    "controls a state without contact force on the walls is never stable.");
  prm.declare_entry("Maximum steps per increment", "20000", Patterns::Integer(1),
                    "Steps of an increment, ramp included; then it is recorded as NOT STABLE with the reason.");
  prm.leave_subsection();
}

void CalibrationProtocol::parse_parameters(ParameterHandler &prm, RunParameters &p, bool selected)
{
  const std::string &file = p.file;
  prm.enter_subsection("Calibration");
  p.calibration.control = prm.get("Control") == "pressure" ? CalibrationControl::pressure : CalibrationControl::strain;
  p.calibration.pressure_levels = doubles(prm.get("Pressure levels"));
  p.calibration.wall_mass       = prm.get_double("Wall mass");
  p.calibration.phi_targets     = doubles(prm.get("Packing fractions"));
  p.calibration.ramp_steps      = prm.get_integer("Ramp steps");
  p.calibration.hold_window     = prm.get_integer("Hold window");
  p.calibration.stability_tol   = prm.get_double("Stability tolerance");
  p.calibration.balance_tol     = prm.get_double("Stress balance tolerance");
  p.calibration.max_level_steps = prm.get_integer("Maximum steps per increment");
  prm.leave_subsection();
  p.calibration.young_modulus  = p.young_modulus;
  p.calibration.progress_every = p.progress_every;
  if (selected && p.calibration.ramp_steps >= p.calibration.max_level_steps)
    invalid(file, "subsection Calibration, parameter 'Ramp steps'",
            std::to_string(p.calibration.ramp_steps) + " leaves no step of 'Maximum steps per increment' (" +
              std::to_string(p.calibration.max_level_steps) + ") for the hold windows: give fewer ramp steps");
  check_increasing(file, "subsection Calibration, parameter 'Packing fractions'", p.calibration.phi_targets, false);
  check_increasing(file, "subsection Calibration, parameter 'Pressure levels'", p.calibration.pressure_levels, true);
  if (selected && p.walls.kind != SceneWalls::Kind::box)
    invalid(file, "subsection Scene, parameter 'Walls'",
            "Driver = calibration drives the four walls of a box around its grain: set Walls = box");
  if (selected && !p.deformable)
    invalid(file, "parameter 'Grain model'",
            "Driver = calibration runs one deformable finite-element grain: set Grain model = deformable");
}

int CalibrationProtocol::run(const RunParameters &p, bool resume) const
{
  if (resume)
    std::cout << "softgrains: calibration runs take no checkpoints (minutes); starting from the beginning\n";
  const auto   t0 = std::chrono::steady_clock::now();
  const double R  = 0.5 * p.sample.mean_diameter;
  Scene        scene;
  scene.materials = MaterialTable(p.materials, p.friction_rule, 0.); // Cantor: frictionless walls
  const auto mesh = MeshTemplate::load(p.grain.mesh_file);
  // A facet, not a vertex, faces each wall: a compressed polygon touching a frictionless wall
  // with a vertex is an unstable equilibrium (turning lowers its energy).
  scene.deformable.emplace_back(mesh, 0, Vec2(R, R), R, 0, NeoHookean::from_young_poisson(p.young_modulus, p.grain.poisson_ratio),
                                p.materials[0].density, choose_factorisation(mesh->n_dofs(), p.grain.dense_up_to, p.grain.mumps_from),
                                M_PI / mesh->boundary.size());
  add_box_walls(scene, 2. * R, 2. * R, WallMode::velocity, 0.);
  scene.finalize();
  RunOutput out(p);
  out.log() << "softgrains " << source_version() << ": " << p.file << mpi_log_line() << "\n  calibration: one deformable grain, mesh " << mesh->name << " ("
            << mesh->cells.size() << " " << mesh->element_name() << " cells, " << mesh->n_dofs() << " DOFs), nu = " << p.grain.poisson_ratio
            << ", K^ by " << factorisation_name(scene.deformable[0].factorisation()) << "\n  output: " << out.directory() << "\n  data: " << data_directory() << "\n";
  MoreauJean        stepper(scene, p.time, p.contact_solver, p.newton);
  CalibrationDriver driver(scene, stepper, p.calibration, out.log());
  const auto states = driver.run([&](const CalibrationState &st) { out.record(st, scene, stepper); });
  out.finish(states, scene, stepper, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  fail_if_not_stable(states, "increments");
  return 0;
}
} // namespace softgrains
