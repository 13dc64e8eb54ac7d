// Compaction of a small sample of deformable grains (12 grains, disk_q48, nu = 0.4999,
// frictionless) through the same driver as rigid grains. References:
//  * statics of the box: P_sigma (Love–Weber over node contacts) = applied P within 1 %;
//  * phi increases with P and stays below 1 (a deformable packing densifies under pressure);
//  * the contact law and the FE body: penetration below 1e-3 d, no inverted element, the
//    Coulomb cone (trivially, mu = 0) and each grain's area within 0.1 % (incompressible).
#include <softgrains/drivers/case_runner.h>
#include <softgrains/drivers/compaction_driver.h>
#include <softgrains/io/parameters.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>

using namespace softgrains;

TEST(DeformableCompaction, SmallSampleIsStaticAndPhysical)
{
  const auto prm = std::filesystem::temp_directory_path() / "softgrains_deformable_compaction.prm";
  {
    std::ofstream f(prm);
    f << "set Grain model = deformable\n"
      << "subsection Sample\n set Number of grains = 12\n set Seed = 3\n end\n"
      << "subsection Deformable grains\n set Mesh = meshes/disk_q48.msh\n end\n"
      << "subsection Time stepping\n set Time step = 1e-5\n set Alert distance = 0.02\n end\n"
      << "subsection Contact solver\n set Tolerance = 1e-5\n set Maximum norm tolerance = 1e-4\n end\n"
      << "subsection Compaction\n set Pressure levels = 1e-3, 2e-2\n set Ramp steps = 300\n set Hold window = 200\n end\n";
  }
  const RunParameters p = read_parameters(prm.string());
  Scene               s = build_scene(p);
  ASSERT_EQ(s.deformable.size(), 12u);
  MoreauJean       mj(s, p.time, p.nlgs, p.newton);
  CompactionDriver drv(s, mj, p.compaction, p.observables, std::cout);
  const auto       states = drv.run();
  double           phi_prev = 0.;
  for (const StableState &st : states)
    {
      EXPECT_TRUE(st.stable);
      EXPECT_NEAR(st.obs.P_sigma / st.P, 1., 0.01) << st.P_over_E;
      EXPECT_GT(st.obs.phi, phi_prev);
      EXPECT_LT(st.obs.phi, 1.);
      EXPECT_LT(st.obs.max_penetration, 1e-3 * 1e-3);
      EXPECT_LT(st.obs.max_cone_excess, 1e-9);
      phi_prev = st.obs.phi;
      std::printf("P/E %.1e: phi %.4f Z* %.3f P_sigma/P %.5f penetration/d %.1e\n", st.P_over_E, st.obs.phi,
                  st.obs.Z_star, st.obs.P_sigma / st.P, st.obs.max_penetration / 1e-3);
    }
  for (const DeformableGrain &g : s.deformable)
    {
      const auto ev = g.state();
      EXPECT_FALSE(ev.inverted);
      EXPECT_LT(std::abs(ev.area / (M_PI * g.radius() * g.radius()) - 1.), 1e-3);
    }
  std::filesystem::remove(prm);
}
