// Benchmark (not a test) for deformable grains. Writes two markdown tables to argv[1]:
//  1. cost of one Newton iteration per mesh template (assembly of f_int and K_t, plus the
//     factorisation of M + h^2 K_t), dense and sparse, median of 7 repetitions of 20;
//  2. accuracy against cost of the single-grain calibration: for each template, P_p/E at
//     phi_p = 0.90 and 0.95 against the finest template, the Eq. 5 fit, and the wall time;
//     then the same for three time steps on disk_q192;
//  3. a small multi-grain sample (20 grains, mu = 0.4, P/E 1e-3 and 1e-2): phi, Z* and
//     P_sigma/P against the tightest NLGS and Newton tolerances, with the wall time;
//  4. the same sample rigid and deformable on three templates at small P/E.
// Section 1 is followed by the cost of a chord iteration, one grain against 1500 round-robin.
// SAMPLE_ONLY=1 runs sections 3 and 4 only.
#include <softgrains/drivers/calibration_driver.h>
#include <softgrains/drivers/case_runner.h>
#include <softgrains/io/parameters.h>
#include <softgrains/drivers/compaction_driver.h>
#include <softgrains/io/atomic_file.h>
#include <softgrains/observables/compaction_fits.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

using namespace softgrains;
using Clock = std::chrono::steady_clock;

namespace
{
std::shared_ptr<const MeshTemplate> mesh(const std::string &name)
{
  return MeshTemplate::load(std::string(SOFTGRAINS_SOURCE_DIR) + "/meshes/" + name + ".msh");
}

/// A deformed state, as inside a compaction step: an affine squeeze (isochoric for s = 0) plus
/// a velocity field.
void squeeze(DeformableGrain &g, double s)
{
  for (unsigned a = 0; a < g.mesh().n_nodes(); ++a)
    {
      const Vec2 X = g.reference(a);
      g.u.segment<2>(2 * a) = Vec2((1. / (1.05 + s) - 1.) * X.x(), (0.05 + s) * X.y());
      g.v.segment<2>(2 * a) = Vec2(0.01 * X.y(), -0.01 * X.x()) * 1e3;
    }
}

double newton_iteration_us(const std::string &name, Factorisation f)
{
  DeformableGrain g(mesh(name), 0, Vec2::Zero(), 0.5e-3, 0, NeoHookean::from_young_poisson(1e7, 0.4999), 1000., f);
  squeeze(g, 0.);
  g.begin_step(1e-5, 1., Vec2::Zero());
  std::vector<double> t;
  const int           reps = std::getenv("FE_REPS") ? std::max(1, std::atoi(std::getenv("FE_REPS"))) : 20;
  for (int r = 0; r < 7; ++r)
    {
      const auto t0 = Clock::now();
      for (int k = 0; k < reps; ++k)
        g.newton_free_velocity(g.v);
      t.push_back(std::chrono::duration<double>(Clock::now() - t0).count() / reps);
    }
  std::sort(t.begin(), t.end());
  return 1e6 * t[3];
}

/// Cost of one chord iteration (force assembly and a solve with the kept factorisation, as in
/// `Iteration matrix = kept across steps`) per grain, on `copies` grains visited round-robin,
/// each with its own factorisation and boundary compliance as in a compaction step. With one
/// copy the grain's data stay in cache; with 1500 (the full study) they do not. Median of 7.
struct ChordCost
{
  double evaluate_us, solve_us, total_us;
};
ChordCost chord_iteration_us(const std::string &name, unsigned copies)
{
  const auto                   t = mesh(name);
  std::vector<DeformableGrain> g;
  g.reserve(copies);
  for (unsigned c = 0; c < copies; ++c)
    {
      g.emplace_back(t, c, Vec2::Zero(), 0.5e-3, 0, NeoHookean::from_young_poisson(1e7, 0.499), 1000.,
                     choose_factorisation(t->n_dofs()));
      DeformableGrain &d = g.back();
      squeeze(d, 1e-3 * (c % 17)); // states differ a little from grain to grain
      d.begin_step(1e-5, 1., Vec2::Zero());
      d.newton_free_velocity(d.v);
      d.keep_iteration_matrix();
      d.orient_kept_matrix(d.displacement_for(d.v));
    }
  const unsigned reps = std::max(1u, 3000u / copies);
  auto           median = [&](auto &&work) {
    std::vector<double> s;
    for (int r = 0; r < 7; ++r)
      {
        const auto t0 = Clock::now();
        for (unsigned k = 0; k < reps; ++k)
          for (DeformableGrain &d : g)
            work(d);
        s.push_back(std::chrono::duration<double>(Clock::now() - t0).count() / (reps * copies));
      }
    std::sort(s.begin(), s.end());
    return 1e6 * s[3];
  };
  double sink = 0.;
  ChordCost c;
  Eigen::VectorXd f;
  c.evaluate_us = median([&](DeformableGrain &d) { sink += d.evaluate(d.displacement_for(d.v), &f, nullptr).energy; });
  c.solve_us    = median([&](DeformableGrain &d) { sink += d.solve(d.v)(0); });
  c.total_us    = median([&](DeformableGrain &d) { sink += d.chord_free_velocity(d.v)(0); });
  if (!std::isfinite(sink))
    std::cerr << "non-finite chord iterate\n";
  return c;
}

struct Curve
{
  std::vector<CalibrationState> states;
  double                        seconds;
  Eq5Fit                        fit;
};

Curve calibrate(const std::string &name, double h)
{
  const double R = 0.5e-3, E = 1e7;
  Scene        s;
  s.materials = MaterialTable({Material{1000., 0.}}, FrictionRule::geometric, 0.);
  const auto t = mesh(name);
  s.deformable.emplace_back(t, 0, Vec2(R, R), R, 0, NeoHookean::from_young_poisson(E, 0.4999), 1000.,
                            choose_factorisation(t->n_dofs()), M_PI / t->boundary.size());
  add_box_walls(s, 2 * R, 2 * R, WallMode::velocity, 0.);
  s.finalize();
  MoreauJean          mj(s, TimeSettings{h, 1., 0.02 * R}, NlgsSettings{1e-6, 1e-5, 2000}, NewtonSettings{1e-7, 30, 8});
  CalibrationSettings cs;
  for (double p = 0.80; p < 0.9705; p += 0.01)
    cs.phi_targets.push_back(p);
  cs.phi_targets.push_back(0.975);
  cs.young_modulus = E;
  cs.ramp_steps    = unsigned(std::lround(50 * 1e-5 / h));
  cs.hold_window   = unsigned(std::lround(20 * 1e-5 / h));
  std::ostringstream quiet;
  const auto         t0 = Clock::now();
  Curve              c;
  c.states  = CalibrationDriver(s, mj, cs, quiet).run();
  c.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  std::vector<double> phi, P;
  for (const auto &st : c.states)
    phi.push_back(st.phi_p), P.push_back(st.P_over_E);
  c.fit = fit_eq5(phi, P, M_PI / 4.);
  return c;
}

double at(const Curve &c, double phi)
{
  for (const auto &s : c.states)
    if (std::abs(s.phi_p - phi) < 2e-3)
      return s.P_over_E;
  return NAN;
}
struct SampleRun
{
  std::vector<StableState> states;
  double                   seconds = 0.;
  unsigned long            steps = 0;
};

/// 20 grains (seed 3, uniform sizes +-10 %), mu = 0.4, h = 1e-5 s, through `levels`.
SampleRun run_sample(const std::string &model, const std::string &mesh, double nlgs_tol, double newton_tol,
                     const std::string &levels)
{
  const auto prm = std::filesystem::temp_directory_path() / "softgrains_benchmark_sample.prm";
  std::ofstream(prm) << "set Grain model = " << model << "\n"
                     << "subsection Sample\n set Number of grains = 20\n set Seed = 3\n end\n"
                     << "subsection Materials\n set Grain friction = 0.4\n end\n"
                     << "subsection Deformable grains\n set Mesh = meshes/" << mesh << ".msh\n set Newton tolerance = "
                     << newton_tol << "\n end\n"
                     << "subsection Time stepping\n set Time step = 1e-5\n set Alert distance = 0.02\n end\n"
                     << "subsection Contact solver\n set Tolerance = " << nlgs_tol << "\n set Maximum norm tolerance = "
                     << 10. * nlgs_tol << "\n end\n"
                     << "subsection Compaction\n set Pressure levels = " << levels
                     << "\n set Ramp steps = 300\n set Hold window = 200\n end\n";
  const RunParameters p = read_parameters(prm.string());
  Scene               s = build_scene(p);
  MoreauJean          mj(s, p.time, p.contact_solver, p.newton);
  std::ostringstream  quiet;
  const auto          t0 = Clock::now();
  SampleRun           r;
  r.states  = CompactionDriver(s, mj, p.compaction, p.observables, quiet).run();
  r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  r.steps   = mj.steps();
  std::filesystem::remove(prm);
  return r;
}

void sample_sections(std::ostringstream &o)
{
  o << "\n### Small deformable sample: NLGS and Newton tolerances (20 grains, disk_q48, mu = 0.4, "
       "P/E 1e-3 and 1e-2), reference NLGS 1e-7, Newton 1e-9\n\n"
    << "| NLGS tol (quad; max = 10x) | Newton tol | phi at 1e-3 | phi at 1e-2 | error at 1e-2 | Z* at 1e-2 | "
       "P_sigma/P at 1e-2 | steps | wall time, s |\n|---|---|---|---|---|---|---|---|---|\n";
  const std::string levels = "1e-3, 1e-2";
  const SampleRun   ref    = run_sample("deformable", "disk_q48", 1e-7, 1e-9, levels);
  const double      phi_ref = ref.states.back().obs.phi;
  auto row = [&](double nt, double wt, const SampleRun &r) {
    char line[300];
    std::snprintf(line, sizeof line, "| %.0e | %.0e | %.5f | %.5f | %+.3f %% | %.3f | %.5f | %lu | %.1f |\n", nt, wt,
                  r.states[0].obs.phi, r.states.back().obs.phi, 100. * (r.states.back().obs.phi / phi_ref - 1.),
                  r.states.back().obs.Z_star, r.states.back().obs.P_sigma / r.states.back().P, r.steps, r.seconds);
    o << line;
    std::cerr << line;
  };
  for (const auto &[nt, wt] : std::vector<std::pair<double, double>>{
         {1e-4, 1e-7}, {1e-5, 1e-7}, {1e-6, 1e-7}, {1e-5, 1e-5}, {1e-5, 1e-6}, {1e-5, 1e-9}})
    row(nt, wt, run_sample("deformable", "disk_q48", nt, wt, levels));
  row(1e-7, 1e-9, ref);

  o << "\n### Rigid against deformable at small P/E (the same 20 grains, NLGS 1e-5, Newton 1e-7)\n\n"
    << "| model | phi at 1e-4 | difference to rigid | phi at 1e-3 | difference to rigid | Z* at 1e-3 | steps | "
       "wall time, s |\n|---|---|---|---|---|---|---|---|\n";
  const std::string small = "1e-4, 1e-3";
  const SampleRun   rigid = run_sample("rigid", "disk_q48", 1e-5, 1e-7, small);
  for (const std::string m : {"rigid", "disk_q20", "disk_q48", "disk_q192"})
    {
      const SampleRun r = m == "rigid" ? rigid : run_sample("deformable", m, 1e-5, 1e-7, small);
      char            line[300];
      std::snprintf(line, sizeof line, "| %s | %.5f | %+.3f %% | %.5f | %+.3f %% | %.3f | %lu | %.1f |\n", m.c_str(),
                    r.states[0].obs.phi, 100. * (r.states[0].obs.phi / rigid.states[0].obs.phi - 1.),
                    r.states.back().obs.phi, 100. * (r.states.back().obs.phi / rigid.states.back().obs.phi - 1.),
                    r.states.back().obs.Z_star, r.steps, r.seconds);
      o << line;
      std::cerr << line;
    }
}
} // namespace

int main(int argc, char **argv)
{
  std::ostringstream o;
  o << "Machine: " << machine_description() << ". Release build.\n";
  if (std::getenv("SAMPLE_ONLY"))
    {
      sample_sections(o);
      std::cout << o.str();
      return 0;
    }
  o << "\n"
    << "### Newton iteration cost per template (assembly + factorisation), median of 7 x 20\n\n"
    << "| template | cells | DOFs | dense LLT, us | sparse LDLT, us |\n|---|---|---|---|---|\n";
  std::vector<std::string> fe_meshes = {"disk_q20", "disk_q48", "disk_q80", "disk_q192", "disk_q320", "disk_q768", "disk_q1280"};
  if (std::getenv("FE_MESH"))
    fe_meshes = {std::getenv("FE_MESH")};
  for (const std::string &m : fe_meshes)
    {
      const auto   t  = mesh(m);
      const double ds = t->n_dofs() <= 1000 ? newton_iteration_us(m, Factorisation::dense) : NAN;
      const double sp = newton_iteration_us(m, Factorisation::sparse);
      char         row[200];
      std::snprintf(row, sizeof row, "| %s | %zu | %u | %.1f | %.1f |\n", m.c_str(), t->cells.size(), t->n_dofs(), ds, sp);
      o << row;
      std::cerr << row;
    }
  o << "\n### Chord iteration per grain (force assembly + kept-factor solve), one grain against 1500 "
       "round-robin, median of 7\n\n"
    << "| template | grains | evaluate f, us | solve, us | chord iteration, us |\n|---|---|---|---|---|\n";
  for (const std::string m : {"disk_q48", "disk_q80"})
    for (unsigned n : {1u, 1500u})
      {
        const ChordCost c = chord_iteration_us(m, n);
        char            row[200];
        std::snprintf(row, sizeof row, "| %s | %u | %.1f | %.1f | %.1f |\n", m.c_str(), n, c.evaluate_us, c.solve_us,
                      c.total_us);
        o << row;
        std::cerr << row;
      }
  if (std::getenv("FE_ONLY"))
    {
      std::cout << o.str();
      return 0;
    }
  o << "\n### Single-grain calibration: mesh resolution (h = 1e-5 s), reference disk_q768\n\n"
    << "| template | cells | P_p/E at 0.90 | error | P_p/E at 0.95 | error | b | phi_p,max | R^2 | wall time, s |\n"
    << "|---|---|---|---|---|---|---|---|---|---|\n";
  const Curve ref = calibrate("disk_q768", 1e-5);
  for (const char *m : {"disk_q48", "disk_q80", "disk_q192", "disk_q320", "disk_q768"})
    {
      const Curve c = std::string(m) == "disk_q768" ? ref : calibrate(m, 1e-5);
      char        row[300];
      std::snprintf(row, sizeof row, "| %s | %zu | %.4f | %+.1f %% | %.4f | %+.1f %% | %.4f | %.4f | %.4f | %.1f |\n", m,
                    mesh(m)->cells.size(), at(c, 0.90), 100. * (at(c, 0.90) / at(ref, 0.90) - 1.), at(c, 0.95),
                    100. * (at(c, 0.95) / at(ref, 0.95) - 1.), c.fit.b, c.fit.phi_max, c.fit.r2, c.seconds);
      o << row;
      std::cerr << row;
    }
  o << "\n### Single-grain calibration: time step (disk_q192; ramp and hold cover the same physical time)\n\n"
    << "| h, s | P_p/E at 0.95 | difference to h = 2.5e-6 | b | wall time, s |\n|---|---|---|---|---|\n";
  const Curve fine = calibrate("disk_q192", 2.5e-6);
  for (double h : {2e-5, 1e-5, 5e-6, 2.5e-6})
    {
      const Curve c = h == 2.5e-6 ? fine : calibrate("disk_q192", h);
      char        row[200];
      std::snprintf(row, sizeof row, "| %.1e | %.4f | %+.2f %% | %.4f | %.1f |\n", h, at(c, 0.95),
                    100. * (at(c, 0.95) / at(fine, 0.95) - 1.), c.fit.b, c.seconds);
      o << row;
      std::cerr << row;
    }
  sample_sections(o);
  std::cout << o.str();
  if (argc > 1)
    write_file_atomically(argv[1], o.str());
  return 0;
}
