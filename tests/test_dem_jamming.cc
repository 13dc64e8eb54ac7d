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
