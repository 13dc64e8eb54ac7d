// Rigid limit: at small P/E a deformable sample reproduces the rigid sample's packing
// fraction. Reference: the rigid-disk run of the same sample (same seed, same deposition,
// same driver), phi within 0.5 %. At P/E = 1e-4 the grains' contact strains are ~1e-4, so their
// areas and shapes differ from the disks' by far less than 0.5 %.
#include <softgrains/drivers/case_runner.h>
#include <softgrains/drivers/compaction_driver.h>
#include <softgrains/io/parameters.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>

using namespace softgrains;

namespace
{
double phi_at_small_pressure(const char *model)
{
  const auto prm = std::filesystem::temp_directory_path() / (std::string("softgrains_rigid_limit_") + model + ".prm");
  {
    std::ofstream f(prm);
    f << "set Grain model = " << model << "\n"
      << "subsection Sample\n set Number of grains = 12\n set Seed = 3\n end\n"
      << "subsection Deformable grains\n set Mesh = meshes/disk_q48.msh\n end\n"
      << "subsection Time stepping\n set Time step = 1e-5\n set Alert distance = 0.02\n end\n"
      << "subsection Contact solver\n set Tolerance = 1e-5\n set Maximum norm tolerance = 1e-4\n end\n"
      << "subsection Compaction\n set Pressure levels = 1e-4\n set Ramp steps = 300\n set Hold window = 200\n end\n";
  }
  const RunParameters p = read_parameters(prm.string());
  Scene               s = build_scene(p);
  MoreauJean          mj(s, p.time, p.contact_solver, p.newton);
  std::ostringstream  quiet;
  const auto          st = CompactionDriver(s, mj, p.compaction, p.observables, quiet).run();
  std::filesystem::remove(prm);
  std::printf("%s: phi %.5f Z* %.3f P_sigma/P %.5f\n", model, st.back().obs.phi, st.back().obs.Z_star,
              st.back().obs.P_sigma / st.back().P);
  EXPECT_TRUE(st.back().stable);
  return st.back().obs.phi;
}
} // namespace

TEST(RigidLimit, DeformableMatchesRigidAtSmallPressure)
{
  const double rigid = phi_at_small_pressure("rigid"), deformable = phi_at_small_pressure("deformable");
  EXPECT_NEAR(deformable / rigid, 1., 0.005);
}
