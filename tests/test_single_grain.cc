// Single-grain calibration (Cantor et al. 2020, Fig. 5 and Eq. 5): one incompressible
// neo-Hookean grain (nu = 0.4999) between four rigid frictionless walls, box side = diameter at
// the start (phi_p,0 = pi/4), driven through increasing phi_p.
// References and what is asserted:
//  * the curve P_p(phi_p) rises monotonically from pi/4 to at least phi_p = 0.97 (physics of a
//    confined incompressible body: the void space can only be filled at increasing pressure);
//  * Eq. 5 fits it over that whole range with R^2 > 0.99; b within 0.08-0.15 (the paper's
//    b = 0.12 depends on the range fitted; not tuned towards);
//  * incompressibility: the grain area changes by less than 0.1 % up to the end (P_p/E = 0.36
//    at phi_p = 0.975; beyond 0.975 this mesh's pressure stops rising, see docs/validation.md);
//  * no locking: two mesh resolutions give P_p within 2 % at phi_p = 0.95;
//  * robustness: no inverted element (J > 0 everywhere), penetration of the walls below 1e-3 d;
//  * hard case (pressure control): a sudden step of the wall pressure from P_p/E = 0.05 to 0.5
//    (one step, force-driven walls) ends in a stable state whose measured wall pressure is the
//    applied one within 1 % (statics of the box), with J > 0, the area within 0.1 % (at
//    P/E = 0.5 the bulk modulus kappa = E / (3 (1 - 2 nu)) = 1667 E allows 3e-4), phi_p <= 1
//    up to the penetration tolerance, and the walls penetrated by less than 1e-3 d;
//  * the modified iteration matrix K^ + alpha M (Maximum mass shift) changes the path of the
//    Newton loop, not its fixed point. The stable states of the two runs agree to 1e-5 where
//    the equilibrium is unique (P_p/E = 0.5: the polygon fills the box). At P_p/E = 0.05 they
//    differ by 2.5e-4 although each is stable to 1e-6: the runs take different substeps, and a
//    frictionless polygon in a square box has several equilibria that differ by its
//    orientation; 5e-4 bounds that.
//  * the chord iteration (Iteration matrix = once per step) and the matrix kept across steps
//    (modified Newton; one orientation of the grain excepted, see the test) also keep the
//    fixed point: under
//    strain control the pressures at phi_p = 0.85, 0.90, 0.95 agree with full Newton's to 1e-4
//    (measured: 8 digits at 0.85 and 0.90, 2.7e-6 at 0.95, where the runs took different
//    substeps; the hold criterion, P_p changing by less than 1e-4 over a window, bounds what a
//    different path may leave).
#include <softgrains/drivers/calibration_driver.h>
#include <softgrains/drivers/compaction_driver.h>
#include <softgrains/observables/compaction_fits.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>

using namespace softgrains;

namespace
{
std::vector<CalibrationState> calibrate(const std::string &mesh, std::vector<double> targets,
                                        CalibrationControl control = CalibrationControl::strain, unsigned ramp = 50,
                                        double max_shift = 0., IterationMatrix matrix = IterationMatrix::every_iteration)
{
  auto env = [](const char *n, double d) { const char *v = std::getenv(n); return v ? std::atof(v) : d; };
  const double R = 0.5e-3, E = 1e7;
  Scene        s;
  s.materials = MaterialTable({Material{1000., 0.}}, FrictionRule::geometric, 0.);
  const auto t = MeshTemplate::load(std::string(SOFTGRAINS_SOURCE_DIR) + "/meshes/" + mesh + ".msh");
  // A facet, not a vertex, faces each wall: a compressed polygon touching a frictionless wall
  // with a vertex is an unstable equilibrium (turning lowers its energy).
  s.deformable.emplace_back(t, 0, Vec2(R, R), R, 0, NeoHookean::from_young_poisson(E, 0.4999), 1000.,
                            choose_factorisation(t->n_dofs(), env("DENSE", 100)), M_PI / t->boundary.size());
  add_box_walls(s, 2 * R, 2 * R, WallMode::velocity, 0.);
  s.finalize();
  MoreauJean mj(s, TimeSettings{env("H", 1e-5), 1., 0.02 * R}, NlgsSettings{1e-6, 1e-5, 2000}, NewtonSettings{env("NTOL", 1e-7), 30, 8, max_shift, matrix});
  CalibrationSettings cs;
  cs.control = control;
  (control == CalibrationControl::strain ? cs.phi_targets : cs.pressure_levels) = targets;
  cs.young_modulus = E;
  cs.ramp_steps    = env("RAMP", ramp);
  cs.hold_window   = env("HOLD", 20);
  cs.stability_tol = env("STAB", 1e-4);
  CalibrationDriver drv(s, mj, cs, std::cout);
  auto out = drv.run();
  std::printf("final rotation of the grain %.6e rad\n", s.deformable[0].rotation(s.deformable[0].u));
  const StepTimings &tm = mj.timings();
  std::printf("%s: %lu steps, %.2f s (FE %.2f, NLGS %.2f), %lu step cuts, %lu Newton iterations, %lu factorisations\n",
              mesh.c_str(), mj.steps(), tm.total, tm.fe, tm.nlgs, mj.step_cuts(), mj.total_newton_iterations(),
              mj.total_factorisations());
  return out;
}
} // namespace

TEST(SingleGrain, CompactionCurveAndEq5)
{
  std::vector<double> targets;
  for (double p = 0.80; p < 0.9705; p += 0.01)
    targets.push_back(p);
  targets.push_back(0.975);
  const char *mesh = std::getenv("MESH") ? std::getenv("MESH") : "disk_q192";
  const auto  st   = calibrate(mesh, targets);
  std::vector<double> phi, P;
  for (const CalibrationState &s : st)
    {
      phi.push_back(s.phi_p);
      P.push_back(s.P_over_E);
      std::printf("phi_p %.5f P/E %.5e K/E %.4e J [%.4f %.4f] dA/A0 %.2e pen/d %.1e newton %u\n", s.phi_p, s.P_over_E,
                  s.K_p_over_E, s.J_min, s.J_max, s.area_change, s.max_penetration / 1e-3, s.newton_iterations);
      EXPECT_TRUE(s.stable) << s.phi_p;
      EXPECT_GT(s.J_min, 0.) << "no inverted element";
      EXPECT_LT(std::abs(s.area_change), 1e-3) << "incompressible: area within 0.1 %";
      EXPECT_LT(s.max_penetration, 1e-3 * 1e-3) << "penetration below 1e-3 d";
    }
  for (unsigned k = 1; k < P.size(); ++k)
    EXPECT_GT(P[k], P[k - 1]) << "monotonic at phi_p = " << phi[k];
  EXPECT_GE(phi.back(), 0.97);
  const Eq5Fit f = fit_eq5(phi, P, M_PI / 4.);
  std::printf("Eq. 5 fit over phi_p in [%.4f, %.4f]: b = %.4f, phi_p,max = %.5f, R^2 = %.5f\n", f.phi_from, f.phi_to, f.b,
              f.phi_max, f.r2);
  EXPECT_GT(f.r2, 0.99);
  EXPECT_GT(f.b, 0.08);
  EXPECT_LT(f.b, 0.15);
}

TEST(SingleGrain, NoLockingTwoMeshesAgreeAtPhi095)
{
  // Same targets on two resolutions; at phi_p = 0.95 the pressures agree within 2 %.
  const std::vector<double> targets = {0.80, 0.85, 0.90, 0.95};
  const auto a = calibrate("disk_q192", targets), b = calibrate("disk_q320", targets);
  const double Pa = a.back().P_over_E, Pb = b.back().P_over_E;
  std::printf("phi_p 0.95: P_p/E = %.5f (disk_q192), %.5f (disk_q320), relative difference %.2f %%\n", Pa, Pb,
              100. * std::abs(Pa - Pb) / Pb);
  EXPECT_NEAR(a.back().phi_p, 0.95, 1e-3);
  EXPECT_LT(std::abs(Pa - Pb) / Pb, 0.02);
}

TEST(SingleGrain, SuddenPressureStepToHalfE)
{
  for (const char *mesh : {"disk_q48", "disk_q80"})
    {
      const auto st = calibrate(mesh, {0.05, 0.5}, CalibrationControl::pressure, 1);
      ASSERT_EQ(st.size(), 2u);
      for (const CalibrationState &s : st)
        {
          std::printf("%s: applied P/E %.3f: measured %.6f phi_p %.6f J [%.4f %.4f] dA/A0 %.2e pen/d %.1e steps %lu\n", mesh,
                      s.P_applied_over_E, s.P_over_E, s.phi_p, s.J_min, s.J_max, s.area_change, s.max_penetration / 1e-3,
                      s.steps);
          EXPECT_TRUE(s.stable);
          EXPECT_TRUE(std::isfinite(s.P_over_E) && std::isfinite(s.phi_p));
          EXPECT_NEAR(s.P_over_E / s.P_applied_over_E, 1., 0.01);
          EXPECT_GT(s.J_min, 0.);
          EXPECT_LT(std::abs(s.area_change), 1e-3);
          EXPECT_LT(s.phi_p, 1. + 1e-5);
          EXPECT_LT(s.max_penetration, 1e-3 * 1e-3);
        }
      EXPECT_GT(st[1].phi_p, st[0].phi_p);
    }
}

TEST(SingleGrain, MassShiftReachesTheSameStates)
{
  const auto cut   = calibrate("disk_q48", {0.05, 0.5}, CalibrationControl::pressure, 1, 0.);
  const auto shift = calibrate("disk_q48", {0.05, 0.5}, CalibrationControl::pressure, 1, 1024.);
  ASSERT_EQ(cut.size(), shift.size());
  for (unsigned k = 0; k < cut.size(); ++k)
    {
      std::printf("P/E %.2f: phi_p %.6f (step cuts), %.6f (mass shift)\n", cut[k].P_applied_over_E, cut[k].phi_p,
                  shift[k].phi_p);
      EXPECT_TRUE(shift[k].stable);
      EXPECT_NEAR(shift[k].phi_p / cut[k].phi_p, 1., k + 1 == cut.size() ? 1e-5 : 5e-4);
      EXPECT_GT(shift[k].J_min, 0.);
    }
}

TEST(SingleGrain, ChordAndKeptIterationMatricesReachTheSameStates)
{
  const auto full = calibrate("disk_q48", {0.85, 0.90, 0.95});
  for (const IterationMatrix m : {IterationMatrix::once_per_step, IterationMatrix::kept_across_steps})
    {
      const auto other = calibrate("disk_q48", {0.85, 0.90, 0.95}, CalibrationControl::strain, 50, 0., m);
      ASSERT_EQ(full.size(), other.size());
      for (unsigned k = 0; k < full.size(); ++k)
        {
          std::printf("phi_p %.4f: P_p/E %.8f (full Newton), %.8f (%s)\n", full[k].phi_p, full[k].P_over_E,
                      other[k].P_over_E, m == IterationMatrix::once_per_step ? "chord" : "kept across steps");
          EXPECT_TRUE(other[k].stable);
          // At phi_p = 0.85 the polygon still turns in the box (0.16-0.23 rad by then) and
          // settles where the path leaves it: the kept-matrix run takes one step cut fewer and
          // stops at another orientation (0.164 against 0.226 rad), 0.74 % off in P_p, which
          // stays so with a 5x longer hold. 0.90 and 0.95 fill the box: one equilibrium.
          const bool unique = m == IterationMatrix::once_per_step || k > 0;
          EXPECT_NEAR(other[k].P_over_E / full[k].P_over_E, 1., unique ? 1e-4 : 1e-2);
        }
    }
}
