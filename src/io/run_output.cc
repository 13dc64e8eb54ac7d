#include <softgrains/io/atomic_file.h>
#include <softgrains/io/binary_stream.h>
#include <softgrains/io/prm_reader.h>
#include <softgrains/io/run_output.h>
#include <softgrains/core/parallel.h>
#include <softgrains/observables/compaction_fits.h>

#include <nlohmann/json.hpp>
#include <omp.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <sstream>

namespace softgrains
{
namespace
{
/// Writes to two stream buffers (terminal and log file).
class TeeBuf : public std::streambuf
{
public:
  TeeBuf(std::streambuf *a, std::streambuf *b) : a_(a), b_(b) {}

protected:
  int overflow(int c) override
  {
    if (c == EOF)
      return !EOF;
    const int r1 = a_->sputc(c), r2 = b_->sputc(c);
    if (c == '\n') // line by line: a long run's log is readable while it runs
      a_->pubsync(), b_->pubsync();
    return r1 == EOF || r2 == EOF ? EOF : c;
  }
  int sync() override { return a_->pubsync() | b_->pubsync(); }

private:
  std::streambuf *a_, *b_;
};

/// A number for CSV and JSON: no "-0"; a value that is not finite (an observable undefined for
/// this state) is written as an empty CSV field / JSON null, never as "nan".
std::string num(double x, const char *undefined = "") { return std::isfinite(x) ? csv_number(x) : undefined; }
using Json = nlohmann::ordered_json; // keys in the order written

/// A number for JSON: null when not finite (an observable undefined for the state), 0 for -0.
Json value(double x)
{
  if (!std::isfinite(x))
    return nullptr;
  return x == 0. ? 0. : x;
}

Json settings_list(const std::string &fingerprint) { return Json(fingerprint_settings(fingerprint)); }

/// One CSV line of numbers.
std::string csv_line(std::initializer_list<double> vals)
{
  std::string line;
  for (double v : vals)
    line += (line.empty() ? "" : ",") + num(v);
  return line + "\n";
}

const char *csv_header =
  "level,P_over_E,P,stable,step,level_steps,time,phi,phi_bulk,Z,Z_star,Z_star_bulk,rattler_fraction,"
  "sigma_xx,sigma_yy,sigma_xy,sigma1,sigma2,P_sigma,P_sigma_over_P,mean_f,mean_l,sigma_l,eq1_ratio,"
  "sliding_fraction,kinetic_energy,max_penetration_over_d,max_cone_excess,nlgs_sweeps,nlgs_quad_norm,"
  "nlgs_max_norm,nlgs_converged,mean_sweeps,wall_time,eps_v,voronoi_strain,voronoi_strain_weighted,voronoi_strain_sd,voronoi_total_over_box,K_over_E,mass_scale,solid_strain,branch";
} // namespace

std::string csv_number(double x, int digits)
{
  if (!std::isfinite(x))
    return "";
  char b[40];
  std::snprintf(b, sizeof b, "%.*g", digits, x == 0. ? 0. : x);
  return b;
}

std::vector<std::string> fingerprint_settings(const std::string &fingerprint)
{
  std::vector<std::string> list;
  std::istringstream       lines(fingerprint);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("set ", 0) == 0)
      list.push_back(line.substr(4));
  return list;
}

std::string mpi_log_line()
{
  if (parallel::size() == 1)
    return "";
  const int t = omp_get_max_threads();
  return "\n  MPI: " + std::to_string(parallel::size()) + " processes x " + std::to_string(t) + (t == 1 ? " thread" : " threads") +
         " each";
}

RunOutput::RunOutput(const RunParameters &p, bool resume) : p_(p), dir_(p.output_directory)
{
  if (!parallel::is_root())
    {
      // Under MPI the root writes the run folder (core/parallel.h); the others' log goes nowhere.
      log_ = std::make_unique<std::ostream>(nullptr);
      if (p.snapshots)
        snapshots_ = std::make_unique<SnapshotWriter>(dir_); // its bookkeeping (checkpoints), no files
      return;
    }
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec)
    throw InputError(p.file + ": subsection Output, parameter 'Directory': cannot create '" + dir_ + "': " + ec.message());
  log_file_.open(dir_ + "/log", resume ? std::ios::app : std::ios::trunc);
  if (!log_file_)
    throw InputError(p.file + ": subsection Output, parameter 'Directory': cannot write in " + quote_value(dir_) + ": " +
                     std::strerror(errno));
  tee_ = std::make_unique<TeeBuf>(std::cout.rdbuf(), log_file_.rdbuf());
  log_ = std::make_unique<std::ostream>(tee_.get());
  if (p.snapshots)
    snapshots_ = std::make_unique<SnapshotWriter>(dir_);
}

RunOutput::~RunOutput()
{
  if (log_)
    log_->flush();
}

void RunOutput::save_state(BinaryOut &out) const
{
  out.put(output_seconds_);
  out.put(bool(snapshots_));
  if (snapshots_)
    snapshots_->save_state(out);
  out.put(preparation_seconds_); // since 2026-12-16
}

void RunOutput::load_state(BinaryIn &in)
{
  in.get(output_seconds_);
  const bool had_snapshots = in.get<bool>();
  if (had_snapshots && !snapshots_)
    {
      // Resumed with Output/Snapshots = false: the snapshot list is not read, and so neither is
      // what follows it (the preparation time is then not recorded).
      preparation_seconds_ = -1.;
      return;
    }
  if (had_snapshots)
    snapshots_->load_state(in);
  preparation_seconds_ = in.at_end() ? -1. : in.get<double>(); // older checkpoints have none
}

std::string RunOutput::csv() const
{
  std::ostringstream o;
  o << csv_header << "\n";
  for (const StableState &s : states_)
    {
      const StateObservables &b = s.obs;
      o << csv_line({double(s.level), s.P_over_E, s.P, double(s.stable), double(s.step), double(s.level_steps), s.time,
                     b.phi, b.phi_bulk, b.Z, b.Z_star, b.Z_star_bulk, b.rattler_fraction, b.sigma(0, 0), b.sigma(1, 1),
                     b.sigma(0, 1), b.sigma1, b.sigma2, b.P_sigma, b.P_sigma / s.P, b.mean_f, b.mean_l, b.sigma_l,
                     b.eq1_ratio, b.sliding_fraction, b.kinetic_energy, b.max_penetration / p_.sample.mean_diameter,
                     b.max_cone_excess, double(s.nlgs.sweeps), s.nlgs.quad_norm, s.nlgs.max_norm,
                     double(s.nlgs.converged), s.mean_sweeps, s.wall_time, s.eps_v, s.voronoi_strain, s.voronoi_strain_weighted,
                     s.voronoi_strain_sd, b.voronoi_total / (b.box_hi - b.box_lo).prod(), s.K_over_E,
                     s.level < p_.compaction.mass_scale.size() ? p_.compaction.mass_scale[s.level] : 1.,
                     solid_strain(s, states_.front()), double(p_.compaction.branch_of(s.level))});
    }
  return o.str();
}

namespace
{
/// Peak resident memory of this process so far [MB] (getrusage; Linux reports kB).
double peak_resident_mb()
{
  rusage u{};
  return getrusage(RUSAGE_SELF, &u) == 0 ? double(u.ru_maxrss) / 1024. : 0.;
}
} // namespace

std::string RunOutput::json(const Scene &scene, const MoreauJean &stepper, double wall_time, bool final) const
{
  const StepTimings &t        = stepper.timings();
  double             analysis = 0.;
  for (const StableState &s : states_)
    analysis += s.analysis_time;
  Json o;
  o["parameter_file"] = p_.file;
  o["driver"]         = p_.driver;
  o["grain_model"]    = p_.deformable ? "deformable" : "rigid";
  o["complete"]       = final;
  o["machine"]        = machine_description();
  o["processes"]        = parallel::size(); // MPI processes (core/parallel.h)
  o["source"]         = source_version();
  o["n_grains"]       = scene.n_grains() + scene.deformable.size();
  o["mean_diameter"]  = value(p_.sample.mean_diameter);
  o["young_modulus"]  = value(p_.young_modulus);
  if (p_.deformable && !scene.deformable.empty())
    o["mesh"] = scene.deformable.front().mesh().name, o["element"] = scene.deformable.front().mesh().element_name(),
    o["poisson_ratio"] = value(p_.grain.poisson_ratio);
  o["all_stable"] = std::all_of(states_.begin(), states_.end(), [](const StableState &s) { return s.stable; });
  // Every parameter that shapes the run and differs from its default (the checkpoint
  // fingerprint), so that a summary says how it was made (e.g. Compaction/Mass scaling).
  o["settings"] = settings_list(p_.fingerprint);
  o["friction"]             = scene.effects().friction;
  o["grain_friction"]       = value(p_.materials.empty() ? 0. : p_.materials.front().friction);
  o["time_step"]            = value(p_.time.h);
  o["theta"]                = value(p_.time.theta);
  o["contact_solver"]       = p_.contact_solver->name();
  o["nlgs_tolerance"]       = value(p_.contact_solver->tolerance());
  o["steps"]                = stepper.steps();
  o["steps_at_sweep_cap"]   = stepper.capped_steps();
  o["steps_with_widened_alert"] = stepper.detection_diagnostics().steps_widened;
  o["max_alert_distance_over_d"] = value(stepper.detection_diagnostics().max_alert / p_.sample.mean_diameter);
  o["missed_contacts"]      = stepper.detection_diagnostics().missed_contacts;
  o["steps_with_missed_contacts"] = stepper.detection_diagnostics().steps_missed;
  o["max_missed_depth_over_d"]    = value(stepper.detection_diagnostics().max_missed_depth / p_.sample.mean_diameter);
  o["step_cuts"]            = stepper.step_cuts();
  o["mass_boosts"]          = stepper.mass_boosts();
  o["newton_iterations"]    = stepper.total_newton_iterations();
  o["factorisations"]       = stepper.total_factorisations();
  o["threads"]              = omp_get_max_threads();
  o["peak_memory_mb"]       = value(peak_resident_mb());
  o["mean_sweeps_per_step"] = value(double(stepper.total_sweeps()) / std::max(1ul, stepper.steps()));
  o["ns_per_contact_update"] = value(stepper.total_contact_updates() ? 1e9 * t.nlgs / stepper.total_contact_updates() : 0.);
  Json &w       = o["wall_time"];
  w["total"]    = value(wall_time);
  w["step_loop"] = value(t.total);
  w["fe"]        = value(t.fe);
  w["fe_exchange"] = value(stepper.exchange_seconds()); // MPI: the root's wait for the others' FE results
  w["detection"] = value(t.detection);
  w["nlgs"]      = value(t.nlgs);
  if (stepper.partitioned_steps() > 0)
    {
      // Subdomain ordering: this (the root) process's MPI exchanges inside the NLGS and its METIS
      // partitions; the contacts on the interface between parts, mean over the split steps.
      w["nlgs_exchange"] = value(stepper.nlgs_exchange_seconds());
      w["contact_partition"] = value(stepper.partition_seconds());
      o["contact_interface_fraction"] = value(stepper.mean_interface_fraction());
      o["partitioned_steps"]          = stepper.partitioned_steps();
      if (parallel::size() > 1 && !scene.deformable.empty())
        {
          // The FE work follows the parts: grains moved to another process, the root's time in it.
          o["fe_moves"]      = stepper.fe_moves();
          w["fe_move"]       = value(stepper.fe_move_seconds());
        }
    }
  w["analysis"]  = value(analysis);
  w["output"]    = value(output_seconds_);
  if (preparation_seconds_ >= 0.) // part of the total, outside the step loop
    w["preparation"] = value(preparation_seconds_);
  // Cantor 2020 analysis over the stable states so far: the Z-phi law on Z* (rattlers
  // excluded), Eq. 6 for phi_max with the single-grain b, and Eq. 2 / Eq. 7 against K.
  std::vector<double> phi, Z, P;
  for (const StableState &s : states_)
    if (p_.compaction.branch_of(s.level) == 0) // the first loading (the later branches are cycles)
      phi.push_back(s.obs.phi), Z.push_back(s.obs.Z_star), P.push_back(s.P_over_E);
  const ZPhiFit z   = fit_z_phi(phi, Z);
  const double  b   = p_.observables.single_grain_b;
  const Eq6Fit  eq6 = b > 0. ? fit_eq6(phi, P, b, z) : Eq6Fit();
  const double  phi_p_max = b > 0. ? p_.observables.single_grain_phi_max : 0.;
  o["analysis"] = {{"z_phi", {{"on", "Z_star"}, {"phi0", value(z.phi0)}, {"Z0", value(z.Z0)}, {"k", value(z.k)},
                              {"alpha", value(z.alpha)}, {"r2", value(z.r2)}, {"points", z.n}}},
                   {"eq6", {{"b", value(b)}, {"phi_max", value(eq6.phi_max)}, {"r2", value(eq6.r2)}}},
                   {"eq3_eq4", {{"b", value(b)}, {"phi_p_max", value(phi_p_max)}}}};
  // Göncü & Luding (seed 002) Eq. 1-3 on the last unloading branch so far, from the state it
  // starts from (the top of the loading before it).
  unsigned last_unloading = 0;
  for (const StableState &s : states_)
    if (p_.compaction.branch_of(s.level) % 2 == 1)
      last_unloading = std::max(last_unloading, p_.compaction.branch_of(s.level));
  if (last_unloading > 0)
    {
      std::vector<double> uphi, up, uZ, uZs, ur;
      for (std::size_t k = 0; k < states_.size(); ++k)
        {
          const unsigned br   = p_.compaction.branch_of(states_[k].level);
          const bool     from = k + 1 < states_.size() && br + 1 == last_unloading &&
                            p_.compaction.branch_of(states_[k + 1].level) == last_unloading;
          if (br == last_unloading || from)
            {
              const StateObservables &m = states_[k].obs;
              uphi.push_back(m.phi), up.push_back(states_[k].P_over_E), uZ.push_back(m.Z), uZs.push_back(m.Z_star),
                ur.push_back(m.rattler_fraction);
            }
        }
      const GoncuFit g = fit_goncu(uphi, up, uZ, uZs, ur);
      o["analysis"]["goncu2010"] = {{"branch", last_unloading},     {"points", uphi.size()},  {"pressure", "P_over_E"},
                                    {"phi_c", value(g.phi_c)},      {"lambda", value(g.lambda)}, {"gamma_p", value(g.gamma_p)},
                                    {"r2_p", value(g.r2_p)},        {"Z0", value(g.Z0)},      {"Z1", value(g.Z1)},
                                    {"alpha", value(g.alpha)},      {"r2_z", value(g.r2_z)},  {"phi_r_c", value(g.phi_r_c)},
                                    {"phi_v", value(g.phi_v)},      {"rattler_points", g.n_r},
                                    {"fitted", g.n_p > 0}};
      if (g.n_p == 0)
        o["analysis"]["goncu2010"]["why_not"] = uphi.size() < 6 ? "fewer than 6 states on the branch"
                                                                : "no phi_c gives Eq. 1 a lambda > 0";
    }
  Json states = Json::array();
  for (const StableState &s : states_)
    {
      const double K2 = eq6.phi_max > 0. ? eq7_K(s.obs.phi, b, z, eq6.phi_max) : 0.;
      Json         j;
      j["P_over_E"] = value(s.P_over_E);
      j["branch"]   = p_.compaction.branch_of(s.level);
      j["stable"]   = s.stable;
      if (!s.stable)
        j["reason"] = s.reason;
      j["phi"]                     = value(s.obs.phi);
      j["phi_bulk"]                = value(s.obs.phi_bulk);
      j["Z"]                       = value(s.obs.Z);
      j["Z_star"]                  = value(s.obs.Z_star);
      j["Z_star_bulk"]             = value(s.obs.Z_star_bulk);
      j["P_sigma_over_P"]          = value(s.obs.P_sigma / s.P);
      j["eq1_ratio"]               = value(s.obs.eq1_ratio);
      j["eps_v"]                   = value(s.eps_v);
      j["voronoi_strain"]          = value(s.voronoi_strain);
      j["solid_strain"]            = value(solid_strain(s, states_.front()));
      j["voronoi_strain_weighted"] = value(s.voronoi_strain_weighted);
      j["voronoi_strain_sd"]       = value(s.voronoi_strain_sd);
      j["K_over_E"]                = value(s.K_over_E);
      j["K_eq2_over_E"]            = value(eq2_K(s.obs.phi, s.obs.Z_star, z.phi0, z.Z0));
      j["K_eq7_over_E"]            = value(K2);
      j["P_eq4_over_E"]  = value(phi_p_max > 0. ? eq4_P(s.eps_v, s.obs.phi, s.obs.Z_star, b, phi_p_max) : 0.);
      j["K_eq3_over_E"]  = value(phi_p_max > 0. ? eq3_K(s.eps_v, s.obs.phi, s.obs.Z_star, b, phi_p_max) : 0.);
      j["eps_v_l"]       = value(s.obs.mean_l > 0. ? -2. * std::log(s.obs.mean_l / p_.sample.mean_diameter) : 0.);
      j["kinetic_energy"] = value(s.obs.kinetic_energy);
      j["wall_time"]      = value(s.wall_time);
      states.push_back(j);
    }
  o["states"] = states;
  o["units"]  = {{"mean_diameter", "m"}, {"young_modulus", "Pa"}, {"time_step", "s"}, {"wall_time", "s"}, {"peak_memory_mb", "MB"},
                 {"ns_per_contact_update", "ns"}, {"states.kinetic_energy", "J/m"}, {"states.wall_time", "s"},
                 {"other numbers", "1 (dimensionless; P and K over E); docs/outputs.md"}};
  return o.dump(2, ' ', false, Json::error_handler_t::replace) + "\n"; // bad UTF-8 in a path: U+FFFD
}

void RunOutput::record(const StableState &state, const Scene &scene, const MoreauJean &stepper)
{
  states_.push_back(state);
  fill_bulk_modulus(states_, p_.compaction); // K of the states so far (the last one one-sided until the next)
  write_state("compaction.csv", csv(), json(scene, stepper, state.wall_time, false), scene, stepper);
}

void RunOutput::write_state(const char *csv_name, const std::string &csv_text, const std::string &json_text,
                            const Scene &scene, const MoreauJean &stepper)
{
  write(csv_name, csv_text);
  write("summary.json", json_text);
  snapshot(scene, stepper);
}

void RunOutput::finish(const std::vector<StableState> &states, const Scene &scene, const MoreauJean &stepper,
                       double wall_time)
{
  states_ = states; // now with K
  write_file_atomically(dir_ + "/compaction.csv", csv());
  write_file_atomically(dir_ + "/summary.json", json(scene, stepper, wall_time, true));
  const StepTimings &t = stepper.timings();
  char line[256];
  std::snprintf(line, sizeof line,
                "done: %lu steps in %.2f s (detection %.2f s, NLGS %.2f s, %lu steps at the sweep cap)\n", stepper.steps(),
                wall_time, t.detection, t.nlgs, stepper.capped_steps());
  log() << line;
  if (!scene.deformable.empty())
    log() << "  " << stepper.step_cuts() << " step cuts, " << stepper.mass_boosts() << " mass boosts\n";
  if (stepper.partitioned_steps() > 0)
    {
      std::snprintf(line, sizeof line,
                    "  contact solve in subdomains: %.1f %% of the contacts between parts (mean over %lu step "
                    "attempts), METIS %.2f s, NLGS exchanges %.2f s\n",
                    100. * stepper.mean_interface_fraction(), stepper.partitioned_steps(), stepper.partition_seconds(),
                    stepper.nlgs_exchange_seconds());
      log() << line;
      if (parallel::size() > 1 && !scene.deformable.empty())
        {
          std::snprintf(line, sizeof line,
                        "  FE work with the parts: %lu grain moves to another process (%.2f s, kept matrices rebuilt)\n",
                        stepper.fe_moves(), stepper.fe_move_seconds());
          log() << line;
        }
    }
  warn_detection(stepper);
  plot("plot_compaction.py", "phi_P.png, Z_phi.png");
  log() << "results: " << dir_ << "/compaction.csv, summary.json" << (p_.snapshots ? ", snapshots.pvd (ParaView)" : "")
        << "\n";
  log().flush();
}

void RunOutput::snapshot(const Scene &scene, const MoreauJean &stepper)
{
  if (!snapshots_)
    return;
  const auto t0 = std::chrono::steady_clock::now();
  snapshots_->write(scene, stepper.contacts(), stepper.node_contacts(), stepper.last_step_size(), stepper.time());
  output_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void RunOutput::write(const std::string &name, const std::string &text)
{
  const auto t0 = std::chrono::steady_clock::now();
  write_file_atomically(dir_ + "/" + name, text);
  output_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void RunOutput::plot(const char *script, const char *outputs)
{
  if (!p_.plots || !parallel::is_root())
    return;
  const std::string path = data_directory() + "/scripts/" + script;
  const std::string cmd  = "/usr/bin/python3 '" + path + "' '" + dir_ + "' > '" + dir_ + "/plot.log' 2>&1";
  if (std::system(cmd.c_str()) != 0)
    log() << "warning: plots not written (see " << dir_ << "/plot.log; they need python3-matplotlib)\n";
  else
    log() << "plots: " << outputs << " in " << dir_ << "\n";
}

std::string RunOutput::calibration_csv() const
{
  std::ostringstream o;
  o << "increment,phi_p,P_p,P_p_over_E,eps_v,K_p_over_E,J_min,J_max,area_change,max_penetration_over_d,stable,steps,"
       "newton_iterations,wall_time,P_applied_over_E\n";
  for (const CalibrationState &s : calibration_)
    o << csv_line({double(s.increment), s.phi_p, s.P_p, s.P_over_E, s.eps_v, s.K_p_over_E, s.J_min, s.J_max,
                   s.area_change, s.max_penetration / p_.sample.mean_diameter, double(s.stable), double(s.steps),
                   double(s.newton_iterations), s.wall_time, s.P_applied_over_E});
  return o.str();
}

std::string RunOutput::calibration_json(const Scene &scene, const MoreauJean &stepper, double wall_time, bool final) const
{
  std::vector<double> phi, P;
  for (const CalibrationState &s : calibration_)
    phi.push_back(s.phi_p), P.push_back(s.P_over_E);
  const Eq5Fit           f = fit_eq5(phi, P, M_PI / 4.);
  const StepTimings     &t = stepper.timings();
  const DeformableGrain &g = scene.deformable.front();
  Json                   o;
  o["parameter_file"] = p_.file;
  o["driver"]         = "calibration";
  o["complete"]       = final;
  o["machine"]        = machine_description();
  o["processes"]        = parallel::size(); // MPI processes (core/parallel.h)
  o["source"]         = source_version();
  o["mesh"]           = g.mesh().name;
  o["element"]        = g.mesh().element_name();
  o["cells"]          = g.mesh().cells.size();
  o["dofs"]           = g.n_dofs();
  o["poisson_ratio"]  = value(p_.grain.poisson_ratio);
  o["time_step"]      = value(p_.time.h);
  o["steps"]          = stepper.steps();
  o["step_cuts"]      = stepper.step_cuts();
  o["mass_boosts"]    = stepper.mass_boosts();
  o["eq5_fit"] = {{"b", value(f.b)},           {"phi_p_max", value(f.phi_max)}, {"r2", value(f.r2)},
                  {"phi_p_from", value(f.phi_from)}, {"phi_p_to", value(f.phi_to)}, {"points", f.n}};
  o["all_stable"] = std::all_of(calibration_.begin(), calibration_.end(), [](const CalibrationState &s) { return s.stable; });
  Json bad        = Json::array();
  for (const CalibrationState &s : calibration_)
    if (!s.stable)
      bad.push_back({{"increment", s.increment}, {"reason", s.reason}});
  o["not_stable"] = bad;
  o["peak_memory_mb"] = value(peak_resident_mb());
  o["wall_time"]  = {{"total", value(wall_time)}, {"step_loop", value(t.total)}, {"fe", value(t.fe)},
                     {"detection", value(t.detection)}, {"nlgs", value(t.nlgs)}};
  o["units"]      = {{"time_step", "s"}, {"wall_time", "s"}, {"peak_memory_mb", "MB"}, {"other numbers", "1 (dimensionless); docs/outputs.md"}};
  return o.dump(2, ' ', false, Json::error_handler_t::replace) + "\n"; // bad UTF-8 in a path: U+FFFD
}

void RunOutput::record(const CalibrationState &state, const Scene &scene, const MoreauJean &stepper)
{
  calibration_.push_back(state);
  write_state("calibration.csv", calibration_csv(), calibration_json(scene, stepper, state.wall_time, false), scene,
              stepper);
}

void RunOutput::warn_detection(const MoreauJean &stepper)
{
  const DetectionDiagnostics &d = stepper.detection_diagnostics();
  if (d.missed_contacts == 0)
    return;
  char line[400];
  std::snprintf(line, sizeof line,
                "warning: %lu contacts in %lu steps were penetrating when first detected (up to %.2e d): they closed "
                "by more than the alert distance within a step. Raise 'Time stepping/Alert distance' or lower "
                "'Time step' (docs/accuracy_vs_cost.md, \"Rigid compaction: time step\")\n",
                d.missed_contacts, d.steps_missed, d.max_missed_depth / p_.sample.mean_diameter);
  log() << line;
}

void RunOutput::finish(const std::vector<CalibrationState> &states, const Scene &scene, const MoreauJean &stepper,
                       double wall_time)
{
  calibration_ = states; // now with K_p
  write_file_atomically(dir_ + "/calibration.csv", calibration_csv());
  write_file_atomically(dir_ + "/summary.json", calibration_json(scene, stepper, wall_time, true));
  char line[200];
  std::snprintf(line, sizeof line, "done: %lu steps, %lu step cuts, %.2f s (FE %.2f s, NLGS %.2f s)\n", stepper.steps(),
                stepper.step_cuts(), wall_time, stepper.timings().fe, stepper.timings().nlgs);
  log() << line;
  warn_detection(stepper);
  plot("plot_calibration.py", "calibration.png");
  log() << "results: " << dir_ << "/calibration.csv, summary.json (Eq. 5 fit)"
        << (p_.snapshots ? ", snapshots.pvd (ParaView)" : "") << "\n";
  log().flush();
}
} // namespace softgrains
