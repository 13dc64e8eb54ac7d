// Benchmark (not a test) for deformable grains. Writes two markdown tables to argv[1]:
//  1. cost of one Newton iteration per mesh template (assembly of f_int and K_t, plus the
//     factorisation of M + h^2 K_t), dense and sparse, median of 7 repetitions of 20;
//  2. accuracy against cost of the single-grain calibration: for each template, P_p/E at
//     phi_p = 0.90 and 0.95 against the finest template, the Eq. 5 fit, and the wall time;
//     then the same for three time steps on disk_q192.
#include <softgrains/drivers/calibration_driver.h>
#include <softgrains/drivers/compaction_driver.h>
#include <softgrains/io/atomic_file.h>
#include <softgrains/observables/compaction_fits.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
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

double newton_iteration_us(const std::string &name, Factorisation f)
{
  DeformableGrain g(mesh(name), 0, Vec2::Zero(), 0.5e-3, 0, NeoHookean::from_young_poisson(1e7, 0.4999), 1000., f);
  // A deformed state: affine squeeze plus a velocity field, as inside a compaction step.
  for (unsigned a = 0; a < g.mesh().n_nodes(); ++a)
    {
      const Vec2 X = g.reference(a);
      g.u.segment<2>(2 * a) = Vec2((1. / 1.05 - 1.) * X.x(), 0.05 * X.y()); // isochoric squeeze
      g.v.segment<2>(2 * a) = Vec2(0.01 * X.y(), -0.01 * X.x()) * 1e3;
    }
  g.begin_step(1e-5, 1., Vec2::Zero());
  std::vector<double> t;
  for (int r = 0; r < 7; ++r)
    {
      const auto t0 = Clock::now();
      for (int k = 0; k < (std::getenv("FE_REPS") ? std::atoi(std::getenv("FE_REPS")) : 20); ++k)
        g.newton_free_velocity(g.v);
      t.push_back(std::chrono::duration<double>(Clock::now() - t0).count() / 20);
    }
  std::sort(t.begin(), t.end());
  return 1e6 * t[3];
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
} // namespace

int main(int argc, char **argv)
{
  std::ostringstream o;
  o << "Machine: " << machine_description() << ". Release build.\n\n"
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
  std::cout << o.str();
  if (argc > 1)
    write_file_atomically(argv[1], o.str());
  return 0;
}
