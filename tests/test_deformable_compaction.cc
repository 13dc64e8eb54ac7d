// Compaction of a small sample of deformable grains (12 grains, disk_q48, nu = 0.4999,
// frictionless) through the same driver as rigid grains. References:
//  * statics of the box: P_sigma (Love–Weber over node contacts) = applied P within 1 %;
//  * phi increases with P and stays below 1 (a deformable packing densifies under pressure);
//  * the contact law and the FE body: penetration below 1e-3 d, no inverted element, the
//    Coulomb cone (trivially, mu = 0) and each grain's area within 0.1 % (incompressible).
// Hard case (DESIGN.md, issue #3): 50 grains (disk_q20) with mu = 0.8 taken from P/E = 1e-2
// to 0.5 in a 50-step ramp (a 50-fold pressure jump, the top of Cantor's range) must end
// stable and physical with the same checks: at P/E = 0.5 the area change allowed by the bulk
// modulus kappa = 1667 E is 3e-4, within the 0.1 % bound; the Coulomb cone holds exactly.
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
  MoreauJean       mj(s, p.time, p.nlgs, p.newton);
  CompactionDriver drv(s, mj, p.compaction, p.observables, std::cout);
  const auto       states = drv.run();
  ASSERT_EQ(states.size(), p.compaction.levels.size());
  const double d = p.sample.mean_diameter;
  double       phi_prev = 0.;
  for (const StableState &st : states)
    {
      EXPECT_TRUE(st.stable);
      EXPECT_TRUE(std::isfinite(st.obs.phi) && std::isfinite(st.obs.P_sigma));
      EXPECT_NEAR(st.obs.P_sigma / st.P, 1., 0.01) << st.P_over_E;
      EXPECT_GT(st.obs.phi, phi_prev);
      EXPECT_LT(st.obs.phi, 1.);
      EXPECT_LT(st.obs.max_penetration, 1e-3 * d);
      EXPECT_LT(st.obs.max_cone_excess, 1e-9);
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
