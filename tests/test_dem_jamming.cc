// Frictionless jamming of a polydisperse sphere packing (3D DEM, linear spring-dashpot, w = 1.5),
// end to end through the "isotropic cycle" protocol (cases/spheres/isotropic_cycle.prm, 500
// spheres, a cycle 2.5 times faster than the paper's slowest). References, Göncü & Luding (seed 002),
// Table 2, mu = 0:
//   - the jamming fraction of the decompression, v_c = 0.650 (energy criterion and the
//     extrapolation of Eq. 1): ours in [0.63, 0.66], the range of frictionless polydisperse
//     random close packing (the band; RCP of equal spheres 0.634-0.64, w = 1.5 higher);
//   - isostaticity: Z* at jamming (Z0 of the Eq. 2 fit) within 0.2 of 2d = 6 (the paper: 5.95);
//   - Eq. 1's prefactor lambda = 0.0426-0.0430, independent of mu in the paper: ours within 10 %.
// The margins were measured (2026-12-24): seeds 1-3 at 500 spheres gave Z0 5.89-5.96, v_c
// 0.648-0.652, lambda 0.0417-0.0443; a cycle 4 times faster gives Z0 5.2-5.4 (the test would fail:
// the packing must be near quasi-static, which is what it checks). Also: the run's three
// snapshots (snapshots.pvd, 500 points each).
#include <softgrains/drivers/case_runner.h>
#include <softgrains/io/parameters.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

using namespace softgrains;
namespace fs = std::filesystem;

TEST(DemJamming, FrictionlessPolydisperseSpheresJamIsostatically)
{
  const fs::path dir = fs::temp_directory_path() / "softgrains_test_dem_jamming";
  fs::remove_all(dir);
  RunParameters p = read_parameters(std::string(SOFTGRAINS_SOURCE_DIR) + "/cases/spheres/isotropic_cycle.prm",
                                    {"Spheres/Number of spheres=500", "Spheres/Seed=3", "Isotropic cycle/Half period=1",
                                     "DEM/Translational damping=1e-2", "DEM/Rotational damping=1e-2",
                                     "Output/Progress interval=0", "Output/Plots=false", "Output/Directory=" + dir.string()});
  ASSERT_EQ(run_case(p), 0);
  boost::property_tree::ptree s;
  boost::property_tree::read_json((dir / "summary.json").string(), s);
  const double v_c = s.get<double>("v_c_energy"), phi_c = s.get<double>("fit.phi_c");
  const double Z0 = s.get<double>("fit.Z0"), lambda = s.get<double>("fit.lambda");
  std::printf("v_c (energy) %.4f, phi_c (Eq. 1) %.4f, Z0 %.3f, lambda %.4f\n", v_c, phi_c, Z0, lambda);
  EXPECT_GE(v_c, 0.63);
  EXPECT_LE(v_c, 0.66);
  EXPECT_GE(phi_c, 0.63);
  EXPECT_LE(phi_c, 0.66);
  EXPECT_NEAR(Z0, 6., 0.2);
  EXPECT_NEAR(lambda / 0.0428, 1., 0.1);
  // Snapshots for ParaView: the relaxed state, v_max and the end, 500 points each.
  std::ifstream pvd(dir / "snapshots.pvd");
  std::string   index((std::istreambuf_iterator<char>(pvd)), std::istreambuf_iterator<char>());
  EXPECT_NE(index.find("snapshots/spheres_0002.vtu"), std::string::npos);
  std::ifstream vtu(dir / "snapshots" / "spheres_0002.vtu");
  std::string   last((std::istreambuf_iterator<char>(vtu)), std::istreambuf_iterator<char>());
  EXPECT_NE(last.find("NumberOfPoints=\"500\""), std::string::npos);
  fs::remove_all(dir);
}

// The same protocol in 2D (`Spheres/Dimension = 2`, cases/spheres/isotropic_cycle_disks.prm): 500
// frictionless disks, w = 1.5, the 3D test's cycle and damping in contact times (the case scales the
// stiffness and the damping coefficients with the disk's mass). References: frictionless disks
// jam at the random close packing of 2D, 0.84 (O'Hern et al. 2003: 0.842 for a 1:1.4 binary
// mixture; a broader size distribution packs a little denser), isostatic at Z* = 2d = 4; the disks
// stay in their plane exactly (every z position 0 in the last snapshot). The margins were measured
// (2026-12-25): seeds 1-3 at 500 disks gave v_c 0.8451-0.8480, phi_c 0.8441-0.8471, Z0 3.75-3.99
// (seed 1: 3.75; a 2D packing of 500 is noisier than the 3D one: 0.35 on Z0).
TEST(DemJamming, FrictionlessPolydisperseDisksJamIsostatically)
{
  const fs::path dir = fs::temp_directory_path() / "softgrains_test_dem_jamming_disks";
  fs::remove_all(dir);
  RunParameters p = read_parameters(std::string(SOFTGRAINS_SOURCE_DIR) + "/cases/spheres/isotropic_cycle_disks.prm",
                                    {"Spheres/Number of spheres=500", "Spheres/Seed=1", "Isotropic cycle/Half period=1",
                                     "DEM/Translational damping=7.5", "DEM/Rotational damping=7.5",
                                     "Output/Progress interval=0", "Output/Plots=false", "Output/Directory=" + dir.string()});
  ASSERT_EQ(run_case(p), 0);
  boost::property_tree::ptree s;
  boost::property_tree::read_json((dir / "summary.json").string(), s);
  const double v_c = s.get<double>("v_c_energy"), phi_c = s.get<double>("fit.phi_c"), Z0 = s.get<double>("fit.Z0");
  std::printf("disks: v_c (energy) %.4f, phi_c (Eq. 1) %.4f, Z0 %.3f\n", v_c, phi_c, Z0);
  EXPECT_EQ(s.get<unsigned>("dimension"), 2u);
  EXPECT_GE(v_c, 0.83);
  EXPECT_LE(v_c, 0.86);
  EXPECT_GE(phi_c, 0.83);
  EXPECT_LE(phi_c, 0.86);
  EXPECT_NEAR(Z0, 4., 0.35);
  std::ifstream vtu(dir / "snapshots" / "spheres_0002.vtu");
  std::string   line;
  bool          points = false;
  unsigned      n = 0, off_plane = 0;
  while (std::getline(vtu, line))
    {
      if (line.find("<Points>") != std::string::npos)
        {
          points = true;
          std::getline(vtu, line); // the DataArray line
          continue;
        }
      if (points && line.find("</DataArray>") != std::string::npos)
        break;
      if (points)
        {
          double x, y, z;
          if (std::sscanf(line.c_str(), "%lf %lf %lf", &x, &y, &z) == 3)
            {
              ++n;
              off_plane += z != 0.;
            }
        }
    }
  EXPECT_EQ(n, 500u);
  EXPECT_EQ(off_plane, 0u);
  fs::remove_all(dir);
}
