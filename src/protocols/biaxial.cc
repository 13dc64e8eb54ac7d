#include <softgrains/core/parallel.h>
#include <softgrains/drivers/case_runner.h>
#include <softgrains/drivers/compaction_driver.h>
#include <softgrains/io/atomic_file.h>
#include <softgrains/io/checkpoint.h>
#include <softgrains/io/parameter_helpers.h>
#include <softgrains/io/parameters.h>
#include <softgrains/io/run_output.h>
#include <softgrains/observables/peak_strength.h>
#include <softgrains/observables/state_observables.h>
#include <softgrains/protocols/biaxial.h>

#include <deal.II/base/parameter_handler.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

namespace softgrains
{
using dealii::ParameterHandler;
namespace Patterns = dealii::Patterns;

void BiaxialProtocol::declare_parameters(ParameterHandler &prm)
{
  prm.enter_subsection("Biaxial");
  prm.declare_entry("Confining pressure", "1e-4", Patterns::Double(0.),
                    "p0 / E [-], > 0: the sample is first compacted isotropically to p0 (the criteria of subsection "
                    "Compaction), then sheared with the lateral walls at p0.");
  prm.declare_entry("Axial strain rate", "1", Patterns::Double(0.),
                    "Rate of the axial strain (H0 - H) / H0 [1/s], > 0: the top wall moves down at this times the "
                    "height H0 of the isotropic state. Keep the inertial number I = rate d sqrt(rho / p0) small "
                    "(quasi-static: I < 1e-3; it is in every row and the summary).");
  prm.declare_entry("Final axial strain", "0.1", Patterns::Double(0., 0.9),
                    "Axial strain (H0 - H) / H0 at which the run ends [-].");
  prm.declare_entry("Output interval", "0.005", Patterns::Double(0.),
                    "Axial strain between two rows of biaxial.csv (and snapshots) [-], > 0.");
  prm.declare_entry("Preparation friction", "grains", Patterns::Anything(),
                    "Friction coefficient of every contact (grain pairs and walls) during the isotropic compaction: "
                    "'grains' (the materials' and walls' own) or a number >= 0. With 0 the sample is compacted frictionless to a dense packing, then the "
                    "materials' friction is switched on and the sample is held at p0 until it is stable again before "
                    "the shear (dense, dilative samples; a frictional compaction gives a loose one).");
  prm.declare_entry("Preparation file", "", Patterns::Anything(),
                    "With a number for 'Preparation friction': a file for the state the compaction at that friction "
                    "ends in (before the materials' friction is switched on). Read when it was written for the same "
                    "preparation (every parameter but the grains' and walls' friction, the shear's, the contact solver's "
                    "Tolerance, Maximum norm tolerance and Maximum sweeps, and Threads), "
                    "when it does not exist the compaction runs and writes it (atomically): the runs of a friction "
                    "sweep compact once and each continues step for step as if it had compacted itself. A run that "
                    "reads it with other contact solver tolerances shears the same isotropic state with its own "
                    "(they apply to its shear only: accuracy against cost from one sample). A file of "
                    "another preparation is an input error (it is not overwritten). Empty: none. Relative paths "
                    "are relative to the .prm file's folder.");
  prm.declare_entry("Isotropic tolerance", "contact solver", Patterns::Anything(),
                    "The contact solver's 'Tolerance' for the isotropic compaction and the hold at p0 after the "
                    "friction is switched on (its 'Maximum norm tolerance' scaled by the same factor): 'contact "
                    "solver' (the subsection's own, as the shear) or a number > 0. The holds' stress balance (the "
                    "Love-Weber mean stress within 'Stress balance tolerance' of p0) needs converged impulses: a "
                    "shear at a loose tolerance can start from a state held at a tight one. Left out of a "
                    "Preparation file's fingerprint, like the solver's tolerances.");
  prm.leave_subsection();
}

void BiaxialProtocol::parse_parameters(ParameterHandler &prm, RunParameters &p, bool selected)
{
  prm.enter_subsection("Biaxial");
  p.biaxial.confining_over_E = prm.get_double("Confining pressure");
  p.biaxial.strain_rate      = prm.get_double("Axial strain rate");
  p.biaxial.final_strain     = prm.get_double("Final axial strain");
  p.biaxial.output_interval  = prm.get_double("Output interval");
  const std::string prep     = prm.get("Preparation friction");
  p.biaxial.preparation_file = prm.get("Preparation file");
  const std::string iso_tol  = prm.get("Isotropic tolerance");
  prm.leave_subsection();
  p.biaxial.isotropic_tolerance = -1.;
  if (iso_tol != "contact solver")
    {
      char        *end = nullptr;
      const double t   = std::strtod(iso_tol.c_str(), &end);
      if (end == iso_tol.c_str() || *end != '\0' || !(t > 0.) || !std::isfinite(t))
        invalid(p.file, "subsection Biaxial, parameter 'Isotropic tolerance'",
                "must be 'contact solver' or one number > 0, got '" + iso_tol + "'");
      p.biaxial.isotropic_tolerance = t;
    }
  if (!p.biaxial.preparation_file.empty() && std::filesystem::path(p.biaxial.preparation_file).is_relative())
    p.biaxial.preparation_file = (std::filesystem::path(p.file).parent_path() / p.biaxial.preparation_file).string();
  p.biaxial.preparation_friction = -1.;
  if (prep != "grains")
    {
      char        *end = nullptr;
      const double mu  = std::strtod(prep.c_str(), &end);
      if (end == prep.c_str() || *end != '\0' || !(mu >= 0.) || !std::isfinite(mu))
        invalid(p.file, "subsection Biaxial, parameter 'Preparation friction'",
                "must be 'grains' or one number >= 0, got '" + prep + "'");
      p.biaxial.preparation_friction = mu;
    }
  if (!selected)
    return;
  const std::string &file = p.file;
  if (!p.biaxial.preparation_file.empty() && p.biaxial.preparation_friction < 0.)
    invalid(file, "subsection Biaxial, parameter 'Preparation file'",
            "needs a number for 'Preparation friction' (with 'grains' the compaction depends on the friction and "
            "is not shared)");
  if (!(p.biaxial.confining_over_E > 0.))
    invalid(file, "subsection Biaxial, parameter 'Confining pressure'", "must be > 0 (p0 / E)");
  if (!(p.biaxial.strain_rate > 0.))
    invalid(file, "subsection Biaxial, parameter 'Axial strain rate'", "must be > 0 (1/s)");
  if (!(p.biaxial.final_strain > 0.))
    invalid(file, "subsection Biaxial, parameter 'Final axial strain'", "must be > 0");
  if (!(p.biaxial.output_interval > 0.) || p.biaxial.output_interval > p.biaxial.final_strain)
    invalid(file, "subsection Biaxial, parameter 'Output interval'", "must be > 0 and at most 'Final axial strain'");
  if (p.biaxial.final_strain / (p.biaxial.strain_rate * p.time.h) > 1e9)
    invalid(file, "subsection Biaxial, parameter 'Axial strain rate'",
            "needs more than 10^9 time steps to reach 'Final axial strain': give a higher rate or a longer 'Time step'");
  if (p.walls.kind != SceneWalls::Kind::box)
    invalid(file, "subsection Scene, parameter 'Walls'",
            "Driver = biaxial drives the four walls of the sample's box: set Walls = box");
}

namespace
{
std::string num(double x) { return csv_number(x); }
/// Above this sin(phi) (phi > 72 deg) a row is no frictional state but a locked sample: granular
/// materials, angular ones included, stay far below it.
constexpr double kLockedSinPhi = 0.95;

/// One row of biaxial.csv. Strains are positive in compression; stresses compression positive.
struct BiaxialRow
{
  double        eps_a = 0., eps_lat = 0., eps_v = 0., time = 0.;
  unsigned long step = 0;
  StateObservables obs;       ///< at the row's step
  /// Love-Weber tensor averaged over the steps since the previous row (the instant's at row 0):
  /// a small sample's stick-slip makes single instants swing by tens of per cent.
  Eigen::Matrix2d sigma_mean = Eigen::Matrix2d::Zero();
  double        s1 = 0., s2 = 0.;               ///< principal values of sigma_mean
  double        p = 0., q = 0., sin_phi = 0.;   ///< of sigma_mean: (s1 + s2)/2, (s1 - s2)/2, q/p
  double        sin_phi_instant = 0.;           ///< of obs.sigma
  double        sigma_top = 0., sigma_side = 0.; ///< wall forces over the side they load, Pa
  double        inertial = 0.;                   ///< rate d sqrt(rho / p)
  /// The contact solve since the previous row: mean sweeps per step, steps stopped at
  /// 'Maximum sweeps' (not converged to the tolerances).
  double        sweeps_per_step = 0.;
  unsigned long capped_steps    = 0;
};

/// The stepper's contact-solve counters, and their change between two moments (a row, the shear).
struct SolveCounters
{
  unsigned long steps = 0, sweeps = 0, capped = 0;
  SolveCounters() = default;
  explicit SolveCounters(const MoreauJean &m) : steps(m.steps()), sweeps(m.total_sweeps()), capped(m.capped_steps()) {}
  SolveCounters operator-(const SolveCounters &o) const
  {
    SolveCounters d;
    d.steps = steps - o.steps, d.sweeps = sweeps - o.sweeps, d.capped = capped - o.capped;
    return d;
  }
  double sweeps_per_step() const { return steps > 0 ? double(sweeps) / double(steps) : 0.; }
};

/// A row of a locked sample: sin(phi) above any granular material's, or a principal value <= 0.
bool locked_row(const BiaxialRow &r) { return !(r.s2 > 0.) || r.sin_phi > kLockedSinPhi; }

const char *header = "eps_a,eps_lat,eps_v,time,step,sigma_xx,sigma_yy,sigma_xy,sigma1,sigma2,p,q,q_over_p,sin_phi,"
                     "phi_deg,sin_phi_instant,sigma_top_wall,sigma_side_walls,packing_fraction,Z,Z_star,rattler_fraction,"
                     "sliding_fraction,inertial_number,kinetic_energy,sweeps_per_step,steps_at_sweep_cap";

std::string csv(const std::vector<BiaxialRow> &rows)
{
  std::ostringstream o;
  o << header << "\n";
  for (const BiaxialRow &r : rows)
    o << num(r.eps_a) << "," << num(r.eps_lat) << "," << num(r.eps_v) << "," << num(r.time) << "," << r.step << ","
      << num(r.sigma_mean(0, 0)) << "," << num(r.sigma_mean(1, 1)) << "," << num(r.sigma_mean(0, 1)) << "," << num(r.s1)
      << "," << num(r.s2) << "," << num(r.p) << "," << num(r.q) << "," << num(r.q / r.p) << "," << num(r.sin_phi)
      << "," << num(std::asin(std::clamp(r.sin_phi, -1., 1.)) * 180. / M_PI) << "," << num(r.sin_phi_instant) << ","
      << num(r.sigma_top) << ","
      << num(r.sigma_side) << "," << num(r.obs.phi) << "," << num(r.obs.Z) << "," << num(r.obs.Z_star) << ","
      << num(r.obs.rattler_fraction) << "," << num(r.obs.sliding_fraction) << "," << num(r.inertial) << ","
      << num(r.obs.kinetic_energy) << "," << num(r.sweeps_per_step) << "," << r.capped_steps << "\n";
  return o.str();
}
} // namespace

std::string BiaxialProtocol::preparation_fingerprint(const std::string &fingerprint)
{
  // What the compaction at 'Preparation friction' does not read: it sets every contact's
  // friction itself, and the shear and the thread count come after it (or change nothing). The
  // contact solver's tolerances and sweep cap shape the compaction too, but a file written at one
  // tolerance is the isotropic state that runs at another shear from (the shear's accuracy
  // against cost measured on one sample, without the sample-to-sample scatter).
  return fingerprint_without(fingerprint, {"Materials/Grain friction", "Materials/Material friction",
                                           "Materials/Friction mixing rule", "Materials/Friction table",
                                           "Materials/Wall friction", "Biaxial/Axial strain rate",
                                           "Biaxial/Final axial strain", "Biaxial/Output interval",
                                           "Biaxial/Preparation file", "Biaxial/Isotropic tolerance", "Contact solver/Tolerance",
                                           "Contact solver/Maximum norm tolerance", "Contact solver/Maximum sweeps",
                                           "Threads"});
}

int BiaxialProtocol::run(const RunParameters &p, bool resume) const
{
  if (resume)
    std::cout << "softgrains: biaxial runs take no checkpoints; starting from the beginning\n";
  const auto       t0 = std::chrono::steady_clock::now();
  const BiaxialSettings &b = p.biaxial;
  const double     P0 = b.confining_over_E * p.young_modulus;
  // The isotropic state: the compaction protocol's single level p0 (and its rigid preparation).
  RunParameters    iso = p;
  iso.compaction.levels = {b.confining_over_E};
  iso.compaction.mass_scale.clear();
  iso.compaction.checkpoint_seconds = 0.;
  if (b.isotropic_tolerance > 0.)
    iso.contact_solver = p.contact_solver->with_tolerance(b.isotropic_tolerance);
  const DiskSample sample = initial_sample(p);
  RunOutput        out(p);
  install_interrupt_handlers();
  // Deformable grains start from a rigid preparation: for a dense sample it compacts at the
  // preparation friction too (the fingerprint of a Preparation file leaves the grain friction out).
  auto at_preparation_friction = [&] {
    RunParameters r = iso;
    if (b.preparation_friction >= 0.)
      {
        for (Material &m : r.materials)
          m.friction = b.preparation_friction;
        r.friction_table.clear();
        r.wall_friction = b.preparation_friction;
      }
    return r;
  };
  Scene scene = p.deformable && p.rigid_preparation
                  ? build_scene(iso, prepare_rigid(at_preparation_friction(), sample, out.log()))
                  : build_scene(iso, sample);
  MoreauJean       stepper(scene, p.time, iso.contact_solver, p.newton);
  out.log() << "softgrains " << source_version() << ": " << p.file << mpi_log_line() << "\n  biaxial: " << scene.n_grains() << " rigid grains, "
            << scene.deformable.size() << " deformable grains; isotropic compaction to p0/E = " << b.confining_over_E
            << ", then axial strain at " << b.strain_rate << " /s to " << b.final_strain << "\n  contact solver: "
            << p.contact_solver->name() << ", tolerance " << iso.contact_solver->tolerance() << " isotropic, "
            << p.contact_solver->tolerance() << " shear\n  output: " << out.directory() << "\n";
  CompactionDriver drv(scene, stepper, iso.compaction, p.observables, out.log());
  std::vector<StableState> iso_states;
  if (b.preparation_friction >= 0.)
    {
      // Dense sample: compacted at the preparation friction, then the materials' friction is
      // switched on and the sample held at p0 until stable again (the ramp starts at p0).
      const MaterialTable own = scene.materials;
      std::vector<double> own_wall(scene.walls.size());
      scene.materials = own.with_grain_friction(b.preparation_friction);
      for (unsigned w = 0; w < scene.walls.size(); ++w)
        own_wall[w] = scene.walls[w].friction, scene.walls[w].friction = b.preparation_friction;
      stepper.refresh_effects();
      std::vector<StableState> prep;
      bool                     read = false;
      const std::string        prep_fp = preparation_fingerprint(p.fingerprint);
      if (!b.preparation_file.empty() && std::filesystem::exists(b.preparation_file))
        {
          try
            {
              prep = read_checkpoint(b.preparation_file, prep_fp, stepper).states;
              read = true;
              out.log() << "preparation: the isotropic compaction with friction " << b.preparation_friction
                        << " read from " << b.preparation_file << "\n";
            }
          catch (const InputError &e)
            {
              // Another preparation's file (or a damaged one) is not overwritten: it may be another
              // sweep's. A clear stop instead.
              throw InputError(p.file + ": subsection Biaxial, parameter 'Preparation file': " + e.what() +
                               ". Delete the file to compact again, or give another path");
            }
        }
      if (!read)
        {
          out.log() << "preparation: isotropic compaction with friction " << b.preparation_friction
                    << " (grains and walls)\n";
          prep = drv.run();
          if (!b.preparation_file.empty() && !prep.empty() && prep.back().stable)
            {
              CompactionProgress done;
              done.states = prep;
              write_checkpoint(b.preparation_file, prep_fp, stepper, done);
              out.log() << "preparation: written to " << b.preparation_file << "\n";
            }
        }
      scene.materials = own;
      for (unsigned w = 0; w < scene.walls.size(); ++w)
        scene.walls[w].friction = own_wall[w];
      stepper.refresh_effects();
      if (prep.empty() || !prep.back().stable)
        throw NumericalError("biaxial: the preparation at 'Preparation friction' did not reach a stable state (" +
                             (prep.empty() ? std::string("no state") : prep.back().reason) + ")");
      out.log() << "preparation: phi " << prep.back().obs.phi << ", Z* " << prep.back().obs.Z_star
                << "; the materials' friction switched on, held at p0\n";
      CompactionSettings hold = iso.compaction;
      hold.initial_pressure_fraction = 1.;
      hold.ramp_steps = std::min(hold.ramp_steps, hold.hold_window);
      CompactionDriver settle(scene, stepper, hold, p.observables, out.log());
      iso_states = settle.run();
    }
  else
    iso_states = drv.run();
  if (iso_states.empty() || !iso_states.back().stable)
    throw NumericalError("biaxial: the isotropic state at the confining pressure is not stable (" +
                         (iso_states.empty() ? std::string("no state") : iso_states.back().reason) +
                         "): the shear would start from a moving sample");
  const StableState &iso_state = iso_states.back();
  stepper.set_contact_solver(p.contact_solver); // the shear at the solver's own tolerance
  Vec2               lo, hi;
  drv.box(lo, hi);
  const double H0 = hi.y() - lo.y(), W0 = hi.x() - lo.x(), A0 = H0 * W0;
  // The peak friction angle the isotropic contact network predicts (seed 004, Eq. 8/11/12; rigid
  // disks), before the shear measures it.
  PeakStrength prediction;
  if (scene.deformable.empty())
    {
      prediction = peak_strength(scene, stepper.contacts(), lo, hi, true, p.observables.force_threshold);
      std::ostringstream c;
      c << "a,b,delta,delta_deg,k,mu,sliding,sin_phi_lim\n";
      for (const ContactStrength &x : prediction.contacts)
        c << scene.grains[x.a].id << "," << scene.grains[x.b].id << "," << num(x.delta) << "," << num(x.delta * 180. / M_PI)
          << "," << num(x.k) << "," << num(x.mu) << "," << int(x.sliding) << "," << num(x.sin_phi_lim) << "\n";
      out.write("contacts_isotropic.csv", c.str());
      char line[240];
      std::snprintf(line, sizeof line,
                    "contact-network prediction (Jerves & Galindo-Torres, Eq. 12): <sin Phi_lim> = %.4f (%.2f deg) over %zu "
                    "inner contacts (%u sliding, %u rolling)\n",
                    prediction.mean_sin_phi_lim, std::asin(prediction.mean_sin_phi_lim) * 180. / M_PI,
                    prediction.contacts.size(), prediction.n_sliding, prediction.n_rolling);
      out.log() << line;
    }
  // Walls of add_box_walls: 0 bottom, 1 right, 2 top, 3 left. Bottom held, top driven, sides at p0.
  Wall &bottom = scene.walls[0], &top = scene.walls[2];
  bottom.mode = WallMode::fixed;
  top.mode    = WallMode::velocity;
  top.speed   = b.strain_rate * H0;
  scene.finalize(); // the inverse masses follow the modes
  scene.v[scene.wall_body(0)].setZero();
  scene.v[scene.wall_body(2)].head<2>() = top.speed * top.normal;
  double rho = HUGE_VAL;
  for (const Material &m : p.materials)
    rho = std::min(rho, m.density);
  const double inertial0 = b.strain_rate * p.sample.mean_diameter * std::sqrt(rho / P0);
  out.log() << "isotropic state: phi " << iso_state.obs.phi << ", Z* " << iso_state.obs.Z_star << ", box " << W0 << " x " << H0
            << " m; shear: top wall at " << top.speed << " m/s, inertial number " << inertial0 << "\n";
  if (inertial0 > 1e-3)
    out.log() << "warning: inertial number " << inertial0
              << " > 1e-3: the shear is not quasi-static (lower 'Axial strain rate')\n";

  std::vector<BiaxialRow> rows;
  Eigen::Matrix2d         sigma_sum = Eigen::Matrix2d::Zero();
  ObservableSettings      every_step = p.observables; // for the mean stress: no Voronoi cells every step
  every_step.voronoi                 = false;
  unsigned long           n_sum     = 0;
  const SolveCounters     shear_start(stepper);
  SolveCounters           row_start(stepper);
  auto measure = [&](double eps_a) {
    drv.box(lo, hi);
    BiaxialRow r;
    r.eps_a   = eps_a;
    r.eps_lat = (W0 - (hi.x() - lo.x())) / W0;
    r.eps_v   = (A0 - (hi - lo).prod()) / A0;
    r.time    = stepper.time();
    r.step    = stepper.steps();
    const double h = stepper.last_step_size();
    r.obs     = measure_state(scene, stepper.contacts(), stepper.node_contacts(), h, lo, hi, P0, p.observables);
    r.sigma_mean = n_sum > 0 ? Eigen::Matrix2d(sigma_sum / double(n_sum)) : r.obs.sigma;
    sigma_sum.setZero(), n_sum = 0;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(0.5 * (r.sigma_mean + r.sigma_mean.transpose()));
    r.s1      = eig.eigenvalues()(1);
    r.s2      = eig.eigenvalues()(0);
    r.p       = 0.5 * (r.s1 + r.s2);
    r.q       = 0.5 * (r.s1 - r.s2);
    r.sin_phi = r.p > 0. ? r.q / r.p : NAN;
    r.sin_phi_instant = r.obs.P_sigma > 0. ? 0.5 * (r.obs.sigma1 - r.obs.sigma2) / r.obs.P_sigma : NAN;
    const std::vector<double> f = wall_normal_forces(scene, stepper.contacts(), stepper.node_contacts(), h);
    r.sigma_top  = f[2] / (hi.x() - lo.x());
    r.sigma_side = 0.5 * (f[1] + f[3]) / (hi.y() - lo.y());
    r.inertial   = b.strain_rate * p.sample.mean_diameter * std::sqrt(rho / std::max(r.p, 1e-300));
    const SolveCounters since_row = SolveCounters(stepper) - row_start;
    r.sweeps_per_step = since_row.sweeps_per_step();
    r.capped_steps    = since_row.capped;
    row_start         = SolveCounters(stepper);
    rows.push_back(r);
    out.write("biaxial.csv", csv(rows));
    out.snapshot(scene, stepper);
    char line[240];
    std::snprintf(line, sizeof line,
                  "eps_a %.4f  eps_v %+.5f  q/p %.4f  phi %.5f  Z* %.3f  sliding %.3f  I %.2e  step %lu  sweeps/step %.0f%s\n",
                  r.eps_a, r.eps_v, r.sin_phi, r.obs.phi, r.obs.Z_star, r.obs.sliding_fraction, r.inertial, r.step,
                  r.sweeps_per_step, r.capped_steps > 0 ? ("  at the sweep cap: " + std::to_string(r.capped_steps)).c_str() : "");
    out.log() << line;
  };
  // A sample that locks: rigid grains with no mechanism to yield (dense discs that cannot turn)
  // hold the kinematic top wall with whatever force it takes, and the averaged stress is then no
  // frictional state: sin(phi) near 1, or a principal value <= 0 (the Love-Weber tensor of grains
  // not in moment balance). The shear stops at that row; the rows are written, but the run is no
  // result (exit code 3).
  measure(0.);
  bool locked = locked_row(rows.back());
  const unsigned long max_steps =
    (unsigned long)(2. * b.final_strain / (b.strain_rate * p.time.h)) + 1000; // the top wall is kinematic
  double next = b.output_interval;
  for (unsigned long k = 0; !locked; ++k)
    {
      drv.box(lo, hi);
      scene.walls[1].force = scene.walls[3].force = P0 * (hi.y() - lo.y());
      stepper.step();
      drv.box(lo, hi);
      const double eps_a = (H0 - (hi.y() - lo.y())) / H0;
      sigma_sum += measure_state(scene, stepper.contacts(), stepper.node_contacts(), stepper.last_step_size(), lo, hi, P0,
                                 every_step)
                     .sigma;
      ++n_sum;
      if (eps_a >= next - 1e-12 * b.output_interval || eps_a >= b.final_strain)
        {
          measure(eps_a);
          next += b.output_interval;
          if ((locked = locked_row(rows.back())))
            {
              out.log() << "the sample locked at axial strain " << eps_a << ": the shear stops (NOT VALID)\n";
              break;
            }
        }
      if (eps_a >= b.final_strain - 1e-12 * b.output_interval)
        break;
      if (k > max_steps)
        throw NumericalError("biaxial: the top wall did not reach 'Final axial strain' in " + std::to_string(max_steps) + " steps");
      if (interrupt_requested())
        throw Interrupted("biaxial run interrupted at axial strain " + num(eps_a) + "; " + out.directory() +
                            "/biaxial.csv holds the rows so far (biaxial runs take no checkpoints)",
                          false);
    }

  std::string not_valid;
  if (locked)
    {
      const BiaxialRow &r = rows.back();
      not_valid = "the sample locked at axial strain " + num(r.eps_a) + ": the mean stress reached sigma1 = " +
                  num(r.s1 / P0) + " p0 with sigma2 = " + num(r.s2 / P0) + " p0 (sin phi " + num(r.sin_phi) + " > " +
                  num(kLockedSinPhi) +
                  " or sigma2 <= 0): the rigid grains find no mechanism to yield against the kinematic top wall" +
                  (p.fixed_rotations ? " (with 'Grain rotations = fixed' dense discs cannot roll)" : "") +
                  "; the peak friction angle is not a frictional strength here";
    }

  // Peak and residual (mean over the last quarter of the strain) friction; dilatancy at the peak,
  // sin psi = -d eps_v / d gamma with gamma = eps_a - eps_lat.
  unsigned k_peak = 0;
  for (unsigned k = 1; k < rows.size(); ++k)
    if (rows[k].sin_phi > rows[k_peak].sin_phi)
      k_peak = k;
  double   residual = 0.;
  unsigned n_res    = 0;
  for (const BiaxialRow &r : rows)
    if (r.eps_a >= 0.75 * b.final_strain)
      residual += r.sin_phi, ++n_res;
  residual = n_res > 0 ? residual / n_res : NAN; // none when a locked run stopped early
  // The slope by least squares over the five rows around the peak (a two-row difference is as
  // noisy as the stick-slip of a small sample).
  const unsigned ka = k_peak > 1 ? k_peak - 2 : 0, kb = std::min<unsigned>(rows.size() - 1, ka + 4);
  double         sg = 0., sv = 0., sgg = 0., sgv = 0.;
  for (unsigned k = ka; k <= kb; ++k)
    {
      const double g = rows[k].eps_a - rows[k].eps_lat, v = rows[k].eps_v;
      sg += g, sv += v, sgg += g * g, sgv += g * v;
    }
  const double n_fit = kb - ka + 1., det = n_fit * sgg - sg * sg;
  const double sin_psi = kb > ka && det > 0. ? -(n_fit * sgv - sg * sv) / det : NAN;
  // The same over the whole run: the mean dilatancy from the peak to the end.
  const double dgamma_end = (rows.back().eps_a - rows.back().eps_lat) - (rows[k_peak].eps_a - rows[k_peak].eps_lat);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  auto deg          = [](double s) { return std::isfinite(s) ? std::asin(std::clamp(s, -1., 1.)) * 180. / M_PI : NAN; };
  using Json        = nlohmann::ordered_json;
  auto   value      = [](double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); };
  Json   o;
  o["parameter_file"] = p.file;
  o["driver"]         = "biaxial";
  o["complete"]       = !locked;
  if (locked)
    o["not_valid"] = not_valid;
  o["source"]         = source_version();
  o["grain_model"]    = p.deformable ? "deformable" : "rigid";
  o["machine"]        = machine_description();
  o["processes"]        = parallel::size(); // MPI processes (core/parallel.h)
  o["settings"]       = fingerprint_settings(p.fingerprint);
  o["n_grains"]       = scene.n_grains() + scene.deformable.size();
  o["grain_friction"] = p.materials.empty() ? 0. : p.materials[0].friction;
  o["confining_pressure"] = P0;
  o["strain_rate"]    = b.strain_rate;
  o["time_step"]      = p.time.h;
  o["steps"]          = stepper.steps();
  o["step_cuts"]      = stepper.step_cuts();
  const SolveCounters shear = SolveCounters(stepper) - shear_start;
  o["shear_contact_solve"] = {{"steps", shear.steps},
                              {"sweeps_per_step", value(shear.steps > 0 ? shear.sweeps_per_step() : NAN)},
                              {"steps_at_sweep_cap", shear.capped},
                              {"method", p.contact_solver->name()},
                              {"tolerance", p.contact_solver->tolerance()}};
  o["isotropic"]      = {{"phi", iso_state.obs.phi}, {"Z_star", iso_state.obs.Z_star}, {"P_sigma_over_P", iso_state.obs.P_sigma / P0},
                         {"width", W0}, {"height", H0}, {"contact_solver_tolerance", iso.contact_solver->tolerance()}};
  o["inertial_number_max"] = value(std::max_element(rows.begin(), rows.end(), [](const BiaxialRow &x, const BiaxialRow &y) {
                                 return x.inertial < y.inertial;
                               })->inertial);
  o["peak"]     = {{"sin_phi", value(rows[k_peak].sin_phi)}, {"phi_deg", value(deg(rows[k_peak].sin_phi))},
                   {"eps_a", rows[k_peak].eps_a}, {"sin_psi", value(sin_psi)}, {"psi_deg", value(deg(sin_psi))}};
  if (scene.deformable.empty())
    o["contact_network_prediction"] = {{"mean_sin_phi_lim", prediction.mean_sin_phi_lim},
                                       {"phi_lim_deg", std::asin(prediction.mean_sin_phi_lim) * 180. / M_PI},
                                       {"inner_contacts", prediction.contacts.size()},
                                       {"sliding", prediction.n_sliding},
                                       {"rolling", prediction.n_rolling}};
  else
    o["contact_network_prediction"] = nullptr; // rigid disks only (the branch vectors join disk centres)
  o["residual"] = {{"sin_phi", value(residual)}, {"phi_deg", value(deg(residual))}, {"from_eps_a", 0.75 * b.final_strain},
                   {"rows", n_res}};
  o["dilatancy_after_peak"] = value(dgamma_end > 0. ? -(rows.back().eps_v - rows[k_peak].eps_v) / dgamma_end : NAN);
  o["wall_time"] = {{"total", wall}, {"fe", stepper.timings().fe}, {"detection", stepper.timings().detection},
                    {"nlgs", stepper.timings().nlgs}};
  out.write("summary.json", o.dump(2) + "\n");
  char line[240];
  std::snprintf(line, sizeof line,
                "done: %lu steps in %.1f s; peak sin(phi) %.4f (%.2f deg) at eps_a %.4f, residual %.4f (%.2f deg), "
                "dilatancy sin(psi) %.3f at the peak\n",
                stepper.steps(), wall, rows[k_peak].sin_phi, deg(rows[k_peak].sin_phi), rows[k_peak].eps_a, residual,
                deg(residual), sin_psi);
  out.log() << line;
  std::snprintf(line, sizeof line, "  shear contact solve (%s): %.0f sweeps per step, %lu of %lu steps at 'Maximum sweeps'\n",
                p.contact_solver->name().c_str(), shear.sweeps_per_step(), shear.capped, shear.steps);
  out.log() << line;
  out.plot("plot_biaxial.py", "biaxial.png");
  out.log() << "results: " << out.directory() << "/biaxial.csv, summary.json" << (p.snapshots ? ", snapshots.pvd (ParaView)" : "")
            << "\n";
  if (locked)
    throw NumericalError("biaxial: NOT VALID: " + not_valid);
  return 0;
}
} // namespace softgrains
