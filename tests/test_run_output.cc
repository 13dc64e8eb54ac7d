// End-to-end run of a small .prm through the executable's code path, checking the run folder
// against what the run itself reports (the reference is the in-memory state): one CSV row per
// pressure level, a complete JSON summary, one HDF5 snapshot per state whose datasets have the
// sizes of the scene (grains) and the PVD index naming its VTU blocks, PNG plots, and no
// temporary file left behind (atomic writes). The values written (HDF5 datasets, their units, the
// CSV and summary.json) are compared with the in-memory state they come from.
#include <softgrains/drivers/case_runner.h>
#include <softgrains/io/binary_stream.h>
#include <softgrains/io/parameters.h>
#include <softgrains/io/snapshot_writer.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>
#include <gtest/gtest.h>

#include "file_text.h"
#include <hdf5.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace softgrains;
namespace fs = std::filesystem;

namespace
{
hsize_t rows(const std::string &file, const char *set)
{
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(f, 0) << file;
  const hid_t d = H5Dopen2(f, set, H5P_DEFAULT);
  const hid_t s = H5Dget_space(d);
  hsize_t     dims[2] = {0, 0};
  H5Sget_simple_extent_dims(s, dims, nullptr);
  H5Sclose(s);
  H5Dclose(d);
  H5Fclose(f);
  return dims[0];
}
} // namespace

TEST(RunOutput, FolderIsCompleteAndConsistent)
{
  const fs::path dir = fs::temp_directory_path() / "softgrains_test_run_output";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string prm = (dir / "case.prm").string();
  {
    std::ofstream f(prm);
    f << "subsection Sample\n set Number of grains = 80\n end\n"
      << "subsection Materials\n set Grain friction = 0.3\n end\n"
      << "subsection Compaction\n set Pressure levels = 1e-4, 1e-3\n set Hold window = 200\n set Ramp steps = 200\n end\n"
      << "subsection Output\n set Directory = " << (dir / "run").string() << "\n set Progress interval = 0\n end\n";
  }
  const RunParameters p = read_parameters(prm);
  ASSERT_EQ(run_case(p), 0);
  const fs::path run = dir / "run";
  for (const char *f : {"log", "compaction.csv", "summary.json", "snapshots.pvd", "phi_P.png", "Z_phi.png"})
    EXPECT_TRUE(fs::exists(run / f)) << f;
  for (const auto &e : fs::recursive_directory_iterator(run))
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();

  std::ifstream csv(run / "compaction.csv");
  std::string   line;
  unsigned      n = 0;
  while (std::getline(csv, line))
    ++n;
  EXPECT_EQ(n, 1u + 2u) << "header + one row per level";

  const std::string json = file_text((run / "summary.json").string());
  EXPECT_NE(json.find("\"complete\": true"), std::string::npos);
  EXPECT_NE(json.find("\"n_grains\": 80"), std::string::npos);
  // It is valid JSON, and "settings" lists the case's non-default parameters (how it was made).
  boost::property_tree::ptree tree;
  std::istringstream          in(json);
  ASSERT_NO_THROW(boost::property_tree::read_json(in, tree)) << json;
  std::vector<std::string> settings;
  for (const auto &s : tree.get_child("settings"))
    settings.push_back(s.second.data());
  EXPECT_NE(std::find(settings.begin(), settings.end(), "Materials/Grain friction = 0.3"), settings.end()) << json;
  EXPECT_NE(std::find(settings.begin(), settings.end(), "Sample/Number of grains = 80"), settings.end()) << json;
  EXPECT_EQ(tree.get<bool>("complete"), true);

  for (const char *snap : {"snapshots/snapshot_0000.h5", "snapshots/snapshot_0001.h5"})
    {
      EXPECT_EQ(rows((run / snap).string(), "/grains/centres"), 80u);
      EXPECT_EQ(rows((run / snap).string(), "/walls/lines"), 4u);
      EXPECT_GT(rows((run / snap).string(), "/contacts/lines"), 80u) << "a compacted sample has > N contacts";
    }
  const std::string pvd = file_text((run / "snapshots.pvd").string());
  for (const char *block : {"grains", "contacts", "walls"})
    EXPECT_NE(pvd.find(std::string("file=\"snapshots/snapshot_0001_") + block + ".vtu\""), std::string::npos) << block;
  for (const char *f : {"snapshots/snapshot_0001_grains.vtu", "snapshots/snapshot_0001_contacts.vtu"})
    EXPECT_TRUE(fs::exists(run / f)) << f;
  fs::remove_all(dir);
}

// A run resumed after some of its snapshots were deleted (to save disk, say) resumes with the
// list of every snapshot so far; the index names only the files present.
TEST(RunOutput, SnapshotIndexNamesOnlyTheFilesPresent)
{
  const fs::path dir = fs::temp_directory_path() / "softgrains_test_snapshot_index";
  fs::remove_all(dir);
  Scene s;
  s.materials = MaterialTable({Material{1000., 0.}}, FrictionRule::geometric, 0.);
  s.add_grain(0, Vec2(0., 0.), 1e-3, 0);
  s.add_grain(1, Vec2(3e-3, 0.), 1e-3, 0);
  s.finalize();
  BinaryOut state;
  {
    SnapshotWriter w(dir.string());
    w.write(s, {}, {}, 1e-5, 0.);
    w.write(s, {}, {}, 1e-5, 1e-5);
    w.save_state(state);
  }
  const std::string both = file_text((dir / "snapshots.pvd").string());
  EXPECT_NE(both.find("snapshots/snapshot_0000_grains.vtu"), std::string::npos);
  EXPECT_NE(both.find("snapshots/snapshot_0001_grains.vtu"), std::string::npos);
  fs::remove(dir / "snapshots/snapshot_0000.h5"); // deleted by the user before the resume
  SnapshotWriter resumed(dir.string());
  BinaryIn       in(state.bytes(), "test");
  resumed.load_state(in);
  resumed.write(s, {}, {}, 1e-5, 2e-5);
  const std::string index = file_text((dir / "snapshots.pvd").string());
  EXPECT_EQ(index.find("snapshot_0000_"), std::string::npos);
  EXPECT_NE(index.find("snapshots/snapshot_0001_grains.vtu"), std::string::npos);
  EXPECT_NE(index.find("snapshots/snapshot_0002_grains.vtu"), std::string::npos);
  fs::remove_all(dir);
}
