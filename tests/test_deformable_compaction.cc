// Compaction of a small sample of deformable grains (12 grains, disk_q48, nu = 0.4999,
// frictionless) through the same driver as rigid grains. References:
//  * statics of the walls: on each wall the normal contact forces balance the applied force
//    within 1 % (the Love-Weber P_sigma is a stability criterion, so not asserted);
//  * phi increases with P and stays below 1 (a deformable packing densifies under pressure);
//  * the contact law and the FE body: penetration below 1e-3 d, no inverted element, and each
//    grain's area within 0.1 % (incompressible). Friction physics: test_deformable_friction.
// Hard case (DESIGN.md, issue #3): 50 grains (disk_q20) with mu = 0.8 taken from P/E = 1e-2
// to 0.5 in a 50-step ramp (a 50-fold pressure jump, the top of Cantor's range) must end
// stable and physical with the same checks: at P/E = 0.5 the area change allowed by the bulk
// modulus kappa = 1667 E is 3e-4, within the 0.1 % bound.
// Rigid preparation (Compaction/Preparation = rigid): the same 12 grains, first compacted as
// circumscribing rigid disks, must start without overlaps and pass the same checks, with the
// kinetic-energy criterion on (translational KE <= 1e-6 P V).
// The hard case also computes the radical Voronoi cells: they tile the box (sum = box area to
// 1e-9 relative), the mean per-grain Voronoi strain follows eps_v = -ln(phi0/phi) within 10 %
// (not exactly: the plain mean of -ln(V_l/V_l,0) differs from -ln(sum V/sum V0) by the spread
// of the cell strains, 2-5 % here), and the bulk modulus K = dP/d eps_v is positive.
#include <softgrains/drivers/case_runner.h>
#include <softgrains/drivers/compaction_driver.h>
#include <softgrains/io/parameters.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

using namespace softgrains;

namespace
{
/// Runs the compaction described by `body` (the .prm text) and checks every stable state.
void compact_and_check(const std::string &name, const std::string &body, unsigned n_grains)
{
  const auto prm = std::filesystem::temp_directory_path() / ("softgrains_" + name + ".prm");
  std::ofstream(prm) << "set Grain model = deformable\n" << body;
  const RunParameters p = read_parameters(prm.string());
  Scene               s = prepared_scene(p, initial_sample(p), std::cout);
  ASSERT_EQ(s.deformable.size(), n_grains);
  MoreauJean       mj(s, p.time, p.contact_solver, p.newton);
  CompactionDriver drv(s, mj, p.compaction, p.observables, std::cout);
  const auto       states = drv.run();
  ASSERT_EQ(states.size(), p.compaction.levels.size());
  const double d = p.sample.mean_diameter;
  double       phi_prev = 0.;
  for (const StableState &st : states)
    {
      EXPECT_TRUE(st.stable);
      EXPECT_TRUE(std::isfinite(st.obs.phi) && std::isfinite(st.obs.P_sigma));
      // P_sigma/P is part of the stability criterion (Stress balance tolerance) and so not
      // asserted here; the walls' own balance is, at the end (below).
      EXPECT_GT(st.obs.phi, phi_prev);
      EXPECT_LT(st.obs.phi, 1.);
      // A box under 2 x 'Bulk margin' + 4 diameters has no bulk window: undefined, not 0.
      if ((st.obs.box_hi - st.obs.box_lo).minCoeff() < (2. * p.observables.bulk_margin + 4.) * d)
        EXPECT_TRUE(std::isnan(st.obs.phi_bulk) && std::isnan(st.obs.Z_star_bulk)) << st.obs.phi_bulk;
      EXPECT_LT(st.obs.max_penetration, 1e-3 * d);
      phi_prev = st.obs.phi;
      std::printf("P/E %.1e: phi %.4f Z* %.3f P_sigma/P %.5f penetration/d %.1e eps_v %.4f <eps_c> %.4f K/E %.3f\n",
                  st.P_over_E, st.obs.phi, st.obs.Z_star, st.obs.P_sigma / st.P, st.obs.max_penetration / d, st.eps_v,
                  st.voronoi_strain, st.K_over_E);
      if (p.observables.voronoi)
        {
          EXPECT_NEAR(st.obs.voronoi_total / (st.obs.box_hi - st.obs.box_lo).prod(), 1., 1e-9);
          if (st.level > 0)
            {
              EXPECT_NEAR(st.voronoi_strain / st.eps_v, 1., 0.1);
            }
          EXPECT_GT(st.K_over_E, 0.);
        }
    }
  // Statics of each wall at the last state, independent of the grains' Love-Weber stress: the
  // normal contact forces on a wall balance the force applied to it (P x its side), within 1 %.
  {
    std::vector<double> f(s.walls.size(), 0.);
    for (const NodeContact &c : mj.node_contacts())
      if (c.target == NodeContact::Target::rigid && s.is_wall(c.b))
        f[c.b - s.n_grains()] += c.rn / mj.last_step_size();
    for (unsigned w = 0; w < s.walls.size(); ++w)
      EXPECT_NEAR(f[w] / s.walls[w].force, 1., 0.01) << "wall " << s.walls[w].name;
  }
  // Each deformed grain stays (nearly) inside its radical Voronoi cell (power distance
  // |x - c|^2 - R^2 with the centroid c and the radius R of a disk of the grain's area, as the
  // Voronoi strain uses), checked from the definition, not from the cells: for every node, how
  // far beyond the radical line of its nearest competitor it lies, (pow_own - pow_min) / (2 |c - c_m|),
  // in diameters. Two grains of equal size meet on the bisector; with the 10 % size spread the
  // contact face moves off the radical line by a fraction of the contact width, which 0.05 d
  // bounds up to P/E = 0.05 (measured 2026-12-18: 0.008 d for the 12-grain samples, 0.010 d at
  // mu = 2). Not asserted at P/E = 0.5: there the grains fill the box (phi 0.96) as polygons of
  // their contacts, which the tessellation of equal-area disks only approximates (0.13-0.15 d
  // measured with disk_q20's 8 boundary segments).
  {
    std::vector<Vec2>   c;
    std::vector<double> R2;
    for (const DeformableGrain &g : s.deformable)
      c.push_back(g.centroid()), R2.push_back(g.state().area / M_PI);
    double worst = 0.;
    for (unsigned l = 0; l < s.deformable.size(); ++l)
      for (unsigned a : s.deformable[l].mesh().boundary)
        {
          const Vec2   x   = s.deformable[l].position(a);
          const double own = (x - c[l]).squaredNorm() - R2[l];
          for (unsigned m = 0; m < s.deformable.size(); ++m)
            if (m != l)
              worst = std::max(worst, (own - ((x - c[m]).squaredNorm() - R2[m])) / (2. * (c[l] - c[m]).norm()) / d);
        }
    std::printf("%s: nodes beyond their radical Voronoi cell by at most %.4f d\n", name.c_str(), worst);
    if (p.compaction.levels.back() <= 0.05)
      EXPECT_LT(worst, 0.05);
  }
  double J_min = HUGE_VAL, dA = 0.;
  for (const DeformableGrain &g : s.deformable)
    {
      const auto ev = g.state();
      ASSERT_FALSE(ev.inverted);
      ASSERT_TRUE(g.u.allFinite() && g.v.allFinite());
      J_min = std::min(J_min, ev.J_min);
      dA    = std::max(dA, std::abs(ev.area / (M_PI * g.radius() * g.radius()) - 1.));
    }
  std::printf("%s: J_min %.4f, max |dA/A0| %.2e, %lu steps, %lu step cuts\n", name.c_str(), J_min, dA, mj.steps(),
              mj.step_cuts());
  EXPECT_GT(J_min, 0.);
  EXPECT_LT(dA, 1e-3);
  std::filesystem::remove(prm);
}
} // namespace

TEST(DeformableCompaction, SmallSampleIsStaticAndPhysical)
{
  compact_and_check("deformable_compaction",
                    "subsection Sample\n set Number of grains = 12\n set Seed = 3\n end\n"
                    "subsection Deformable grains\n set Mesh = meshes/disk_q48.msh\n end\n"
                    "subsection Time stepping\n set Time step = 1e-5\n set Alert distance = 0.02\n end\n"
                    "subsection Contact solver\n set Tolerance = 1e-5\n set Maximum norm tolerance = 1e-4\n end\n"
                    "subsection Compaction\n set Pressure levels = 1e-3, 2e-2\n set Ramp steps = 300\n"
                    " set Hold window = 200\n end\n",
                    12);
}

TEST(DeformableCompaction, RigidPreparationStartsWithoutOverlaps)
{
  compact_and_check("deformable_compaction_prepared",
                    "subsection Sample\n set Number of grains = 12\n set Seed = 3\n end\n"
                    "subsection Deformable grains\n set Mesh = meshes/disk_q48.msh\n end\n"
                    "subsection Time stepping\n set Time step = 1e-5\n set Alert distance = 0.02\n end\n"
                    "subsection Contact solver\n set Tolerance = 1e-5\n set Maximum norm tolerance = 1e-4\n end\n"
                    "subsection Compaction\n set Pressure levels = 1e-3, 2e-2\n set Ramp steps = 300\n"
                    " set Hold window = 200\n set Kinetic energy tolerance = 1e-6\n set Preparation = rigid\n"
                    " set Maximum steps per level = 20000\n end\n",
                    12);
}

const std::string hard_case = "subsection Sample\n set Number of grains = 50\n set Seed = 5\n end\n"
                              "subsection Materials\n set Grain friction = 0.8\n end\n"
                              "subsection Deformable grains\n set Mesh = meshes/disk_q20.msh\n end\n"
                              "subsection Time stepping\n set Time step = 1e-5\n set Alert distance = 0.02\n end\n"
                              "subsection Contact solver\n set Tolerance = 1e-5\n set Maximum norm tolerance = 1e-4\n end\n"
                              "subsection Observables\n set Voronoi cells = true\n end\n";

const std::string hard_levels = "subsection Compaction\n set Pressure levels = 1e-2, 5e-1\n set Ramp steps = 50\n"
                                " set Hold window = 100\n";

TEST(DeformableCompaction, FrictionalSampleToHalfEStaysPhysical)
{
  compact_and_check("deformable_hard_case", hard_case + hard_levels + "end\n", 50);
}

// The same jump with quasi-static mass scaling (Compaction/Mass scaling = 1.5: masses x 18 at
// P/E = 0.5, set at the start of the level): the same checks must hold. The state it ends in is
// another static state of this sudden 50-fold jump (phi 0.980 against 0.9715 unscaled, on
// 2026-12-15), so it is not compared here; the quasi-static curves are, in
// docs/accuracy_vs_cost.md ("Quasi-static mass scaling").
TEST(DeformableCompaction, MassScaledSampleToHalfEStaysPhysical)
{
  compact_and_check("deformable_hard_case_mass_scaled", hard_case + hard_levels + " set Mass scaling = 1.5\nend\n", 50);
}

// Quasi-static mass scaling acts and keeps the static state (12 grains, disk_q48, mu = 0.4, a slow
// ramp to P/E = 5e-2): with Compaction/Mass scaling = 3 the masses of level 2 are scaled by
// s = 4 c^2 P h^2 / (rho R^2) = 7.2 (level 1: s = 1). Asserted: the grains' mass matrix is s
// times the unscaled one at the end (M v of the same velocity field), the scaled run's path
// differs from the unscaled one (a scaling that did nothing would repeat it bit for bit), and
// both end in the same static state: phi within 5e-4 (measured 2026-12-18: 6.7e-5, Z* equal;
// the reduced Cantor curves agree to 4.3e-5 at mu = 0.4, docs/accuracy_vs_cost.md) and Z* within
// 0.2. Level 1 is unscaled and identical in both runs.
TEST(DeformableCompaction, MassScalingActsAndKeepsTheStaticState)
{
  const std::string body = "subsection Sample\n set Number of grains = 12\n set Seed = 3\n end\n"
                           "subsection Materials\n set Grain friction = 0.4\n end\n"
                           "subsection Deformable grains\n set Mesh = meshes/disk_q48.msh\n end\n"
                           "subsection Time stepping\n set Time step = 1e-5\n set Alert distance = 0.02\n end\n"
                           "subsection Contact solver\n set Tolerance = 1e-5\n set Maximum norm tolerance = 1e-4\n end\n"
                           "subsection Compaction\n set Pressure levels = 1e-3, 5e-2\n set Ramp steps = 400\n"
                           " set Hold window = 200\n set Kinetic energy tolerance = 1e-6\n";
  struct Run
  {
    std::vector<StableState> states;
    double                   Mv = 0.; ///< sum of M v over the nodes of grain 0, v = 1 everywhere
    unsigned long            steps = 0;
  };
  auto run = [&](const char *scaling) {
    const auto prm = std::filesystem::temp_directory_path() / (std::string("softgrains_mass_scaling_") + scaling + ".prm");
    std::ofstream(prm) << "set Grain model = deformable\n" << body << " set Mass scaling = " << scaling << "\nend\n";
    const RunParameters p = read_parameters(prm.string());
    std::filesystem::remove(prm);
    Scene      s = build_scene(p);
    MoreauJean mj(s, p.time, p.contact_solver, p.newton);
    std::ostringstream quiet;
    Run        r;
    r.states = CompactionDriver(s, mj, p.compaction, p.observables, quiet).run();
    r.Mv     = s.deformable[0].mass_times(Eigen::VectorXd::Ones(s.deformable[0].n_dofs())).sum();
    r.steps  = mj.steps();
    return r;
  };
  const Run plain = run("0"), scaled = run("3");
  ASSERT_EQ(plain.states.size(), 2u);
  ASSERT_EQ(scaled.states.size(), 2u);
  for (const Run *r : {&plain, &scaled})
    for (const StableState &st : r->states)
      EXPECT_TRUE(st.stable) << st.reason;
  const double s = 4. * 9. * 5e-2 * 1e7 * 1e-10 / (1000. * 0.5e-3 * 0.5e-3);
  std::printf("mass scaling: s %.3f, M ratio %.6f, steps %lu / %lu, phi %.6f / %.6f, Z* %.3f / %.3f (unscaled / scaled)\n", s,
              scaled.Mv / plain.Mv, plain.steps, scaled.steps, plain.states[1].obs.phi, scaled.states[1].obs.phi,
              plain.states[1].obs.Z_star, scaled.states[1].obs.Z_star);
  EXPECT_NEAR(scaled.Mv / plain.Mv, s, 1e-9 * s);
  EXPECT_EQ(plain.states[0].obs.phi, scaled.states[0].obs.phi) << "level 1 is unscaled in both";
  EXPECT_TRUE(plain.steps != scaled.steps || plain.states[1].obs.phi != scaled.states[1].obs.phi)
    << "the scaled masses must change the path";
  EXPECT_NEAR(scaled.states[1].obs.phi, plain.states[1].obs.phi, 5e-4);
  EXPECT_NEAR(scaled.states[1].obs.Z_star, plain.states[1].obs.Z_star, 0.2);
}

// Extreme friction (mu = 2, 12 grains, disk_q48): stable states whose walls balance, physical
// grains (issue #22 found mu = 2 levels of the 200-grain case called stable at P_sigma/P = 0.79
// when the stress balance was off by default; it is on now, and the walls' balance is checked
// here independently of it).
TEST(DeformableCompaction, HighFrictionStaysStaticAndPhysical)
{
  compact_and_check("deformable_mu2",
                    "subsection Sample\n set Number of grains = 12\n set Seed = 3\n end\n"
                    "subsection Materials\n set Grain friction = 2\n end\n"
                    "subsection Deformable grains\n set Mesh = meshes/disk_q48.msh\n end\n"
                    "subsection Time stepping\n set Time step = 1e-5\n set Alert distance = 0.02\n end\n"
                    "subsection Contact solver\n set Tolerance = 1e-5\n set Maximum norm tolerance = 1e-4\n end\n"
                    "subsection Compaction\n set Pressure levels = 1e-3, 2e-2\n set Ramp steps = 300\n"
                    " set Hold window = 200\n set Maximum steps per level = 20000\n end\n",
                    12);
}
