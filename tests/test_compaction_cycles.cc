// Isotropic compression-decompression cycles (Compaction/Unloading levels and Cycles; seed 002's
// protocol) of 30 frictional deformable grains (disk_q20, mu = 0.3), end to end through
// read_parameters and run_case. References:
//   - the order of the levels the parameters describe: 4 loading, 3 unloading, then for Cycles = 2
//     the reloading through the loading levels above the last unloading one (3) and a second
//     unloading (3), numbered 0-3 in compaction.csv's column 'branch';
//   - irreversibility (a frictional packing unloaded from a higher pressure keeps part of its
//     densification: friction holds the rearranged contacts; Göncü & Luding's Fig. 2 cycle):
//     phi on the unloading branch is at least the loading one at the same pressure, less 2e-4
//     (the spread of phi between two stable states of one level, the stability tolerance 5e-4
//     over a hold window), and phi decreases along the unloading;
//   - the bulk modulus K = dP/d eps_v is positive on every branch (pressure and strain fall
//     together on unloading): a K taken across the turning point would mix the branches;
//   - the seed 002 fit of the last unloading branch is not claimed from its 4 states (it needs 6:
//     three parameters and phi_c), and says why.
#include <softgrains/drivers/case_runner.h>
#include <softgrains/io/parameters.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

using namespace softgrains;
namespace fs = std::filesystem;

namespace
{
struct Row
{
  double P, phi, K;
  int    branch;
};

std::vector<Row> read_rows(const fs::path &csv)
{
  std::ifstream            in(csv);
  std::string              line;
  std::getline(in, line);
  std::vector<std::string> head;
  for (std::stringstream h(line); std::getline(h, line, ',');)
    head.push_back(line);
  auto col = [&](const std::string &name) { return int(std::find(head.begin(), head.end(), name) - head.begin()); };
  const int        iP = col("P_over_E"), iphi = col("phi"), iK = col("K_over_E"), ib = col("branch");
  std::vector<Row> rows;
  while (std::getline(in, line))
    {
      std::vector<std::string> f;
      for (std::stringstream s(line); std::getline(s, line, ',');)
        f.push_back(line);
      rows.push_back({std::stod(f[iP]), std::stod(f[iphi]), std::stod(f[iK]), std::stoi(f[ib])});
    }
  return rows;
}

boost::property_tree::ptree run_cycles(unsigned cycles, std::vector<Row> &rows)
{
  const fs::path dir = fs::temp_directory_path() / ("softgrains_test_cycles_" + std::to_string(cycles));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string prm = (dir / "case.prm").string();
  std::ofstream(prm) << "set Grain model = deformable\n"
                     << "subsection Sample\n set Number of grains = 30\n set Seed = 5\n end\n"
                     << "subsection Materials\n set Grain friction = 0.3\n end\n"
                     << "subsection Deformable grains\n set Mesh = " << SOFTGRAINS_SOURCE_DIR << "/meshes/disk_q20.msh\n end\n"
                     << "subsection Time stepping\n set Time step = 1e-5\n set Alert distance = 0.02\n end\n"
                     << "subsection Contact solver\n set Tolerance = 1e-5\n set Maximum norm tolerance = 1e-4\n end\n"
                     << "subsection Compaction\n set Pressure levels = 1e-4, 1e-3, 1e-2, 5e-2\n"
                     << " set Unloading levels = 1e-2, 1e-3, 1e-4\n set Cycles = " << cycles << "\n"
                     << " set Ramp steps = 200\n set Hold window = 200\n set Kinetic energy tolerance = 1e-5\n"
                     << " set Preparation = rigid\n set Maximum steps per level = 20000\n end\n"
                     << "subsection Output\n set Directory = " << (dir / "run").string()
                     << "\n set Snapshots = false\n set Plots = false\n set Progress interval = 0\n end\n";
  const RunParameters p = read_parameters(prm);
  EXPECT_EQ(run_case(p), 0);
  rows = read_rows(dir / "run" / "compaction.csv");
  boost::property_tree::ptree s;
  boost::property_tree::read_json((dir / "run" / "summary.json").string(), s);
  return s;
}
} // namespace

TEST(CompactionCycles, UnloadingKeepsTheDensificationAndFitsSeed002)
{
  std::vector<Row> rows;
  const auto       s = run_cycles(2, rows);
  const std::vector<double> P      = {1e-4, 1e-3, 1e-2, 5e-2, 1e-2, 1e-3, 1e-4, 1e-3, 1e-2, 5e-2, 1e-2, 1e-3, 1e-4};
  const std::vector<int>    branch = {0, 0, 0, 0, 1, 1, 1, 2, 2, 2, 3, 3, 3};
  ASSERT_EQ(rows.size(), P.size());
  std::map<double, double> loading;
  for (unsigned k = 0; k < rows.size(); ++k)
    {
      const Row &r = rows[k];
      std::printf("branch %d  P/E %.0e  phi %.5f  K/E %.4f\n", r.branch, r.P, r.phi, r.K);
      EXPECT_DOUBLE_EQ(r.P, P[k]);
      EXPECT_EQ(r.branch, branch[k]);
      EXPECT_GT(r.K, 0.) << "row " << k;
      if (r.branch == 0)
        loading[r.P] = r.phi;
      if (r.branch % 2 == 1)
        {
          EXPECT_GE(r.phi, loading[r.P] - 2e-4) << "row " << k;
          EXPECT_LT(r.phi, rows[k - 1].phi) << "row " << k;
        }
    }
  EXPECT_EQ(s.get<unsigned>("analysis.goncu2010.branch"), 3u);
  EXPECT_EQ(s.get<unsigned>("analysis.goncu2010.points"), 4u) << "the top state and the three unloading ones";
  EXPECT_FALSE(s.get<bool>("analysis.goncu2010.fitted"));
  EXPECT_EQ(s.get<std::string>("analysis.goncu2010.why_not"), "fewer than 6 states on the branch");
}

TEST(CompactionCycles, MassScalingCoversTheRampOfAnUnloadingLevel)
{
  // Compaction/Mass scaling sets a level's masses from the highest pressure its ramp sees, s =
  // max(1, 4 c^2 P h^2 / (rho R^2)) (the step limit of a grain pre-stressed at P is R sqrt(s rho /
  // (4 P)) = c h): a loading level's target, an unloading level's start, the level before it. By
  // hand for c = 1.5, h = 1e-5 s, rho = 1000, R = 5e-4 m, E = 1e7: s = max(1, 36 P/E), so the
  // levels 0.01, 0.05, 0.1 and the unloading 0.05, 0.01 get 1, 1.8, 3.6, then 3.6 (its ramp starts
  // at 0.1) and 1.8 (from 0.05; at its own target it would be 1).
  const fs::path dir = fs::temp_directory_path() / "softgrains_test_cycles_mass_scaling";
  fs::create_directories(dir);
  const std::string prm = (dir / "case.prm").string();
  std::ofstream(prm) << "set Grain model = deformable\n"
                     << "subsection Deformable grains\n set Mesh = " SOFTGRAINS_SOURCE_DIR "/meshes/disk_q20.msh\n end\n"
                     << "subsection Sample\n set Mean diameter = 1e-3\n end\n"
                     << "subsection Materials\n set Density = 1000\n set Young modulus = 1e7\n end\n"
                     << "subsection Time stepping\n set Time step = 1e-5\n end\n"
                     << "subsection Compaction\n set Pressure levels = 0.01, 0.05, 0.1\n set Unloading levels = 0.05, 0.01\n"
                     << " set Mass scaling = 1.5\n end\n";
  const RunParameters p = read_parameters(prm);
  const std::vector<double> expected = {1., 1.8, 3.6, 3.6, 1.8};
  ASSERT_EQ(p.compaction.mass_scale.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k)
    EXPECT_NEAR(p.compaction.mass_scale[k], expected[k], 1e-9 * expected[k]) << "level " << k;
}
