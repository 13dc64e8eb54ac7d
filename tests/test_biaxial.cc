// Biaxial compression (issue #24, Driver = biaxial) of small rigid samples, end to end through
// read_parameters and run_case: 150 polydisperse disks compacted isotropically to p0/E = 1e-4,
// then sheared to 8 % axial strain at an inertial number of 1e-3 with the lateral walls at p0.
// References (2D disk packings, e.g. Azéma & Radjai, Peyneau & Roux; the frictionless packings'
// macroscopic friction coefficient is about 0.1, frictional disks at mu = 0.5 reach a peak
// sin(phi) of about 0.3-0.4 and dilate):
//   - the lateral walls keep p0 and the isotropic state is stable (P_sigma/P within 1 %);
//   - frictionless: the mobilised friction stays small: residual sin(phi) < 0.15, peak < 0.25
//     (150 grains fluctuate: the peak is the largest of 17 rows, each the mean stress over
//     0.5 % of axial strain);
//   - mu = 0.5: the peak is at least 0.1 above the frictionless one and within 0.25-0.5, and the
//     sample dilates at the peak (sin psi > 0).
//   - Preparation friction = 0 at mu = 0.5: the isotropic compaction is the frictionless run's
//     (same sample, same walls), so its packing fraction equals that run's to the settling at p0
//     after the friction is switched on (1e-3); it is denser than the frictional compaction's
//     (by > 0.01: friction stops the compaction early; measured 0.791 against 0.809 here, where
//     the walls of a 150-disk box keep both below the bulk values),
//     and the shear has the friction (peak 0.1 above the frictionless) and dilates more than the
//     loose sample.
#include <softgrains/drivers/case_runner.h>
#include <softgrains/io/parameters.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>
#include <gtest/gtest.h>

#include "file_text.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace softgrains;
namespace fs = std::filesystem;

namespace
{
/// The tests' biaxial case: n polydisperse disks (s = 0.2) compacted to p0/E = 1e-4 (KE tolerance
/// 1e-5), sheared at rate 1 to final_strain with a row every 0.5 %, in a fresh folder dir; its
/// parameters, read as a user's .prm would be.
struct BiaxialCase
{
  double      mu          = 0.;
  std::string preparation = "grains"; ///< Biaxial/Preparation friction
  std::string rotations   = "free";   ///< Sample/Grain rotations
  double      final_strain = 0.08;
  unsigned    n            = 150;
  std::string preparation_file;       ///< Biaxial/Preparation file (empty: none)
  /// Deformable grains (disk_q20, nearly incompressible, from a rigid preparation), 1e-5 s steps
  /// and the deformable tests' contact tolerances; confining pressure p0/E.
  bool        deformable   = false;
  double      confining    = 1e-4;
  std::string tolerance;               ///< Contact solver/Tolerance of a rigid case (empty: the default)
  std::string isotropic_tolerance = "contact solver"; ///< Biaxial/Isotropic tolerance
};

RunParameters biaxial_case(const fs::path &dir, const BiaxialCase &c)
{
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string prm = (dir / "case.prm").string();
  std::ofstream(prm) << "set Driver = biaxial\n"
                     << (c.deformable ? "set Grain model = deformable\n"
                                        "subsection Deformable grains\n set Mesh = " SOFTGRAINS_SOURCE_DIR "/meshes/disk_q20.msh\n end\n"
                                        "subsection Time stepping\n set Time step = 1e-5\n set Alert distance = 0.02\n end\n"
                                        "subsection Contact solver\n set Tolerance = 1e-5\n set Maximum norm tolerance = 1e-4\n end\n"
                                      : "")
                     << (!c.deformable && !c.tolerance.empty()
                           ? "subsection Contact solver\n set Tolerance = " + c.tolerance + "\n set Maximum norm tolerance = " +
                               std::to_string(10. * std::stod(c.tolerance)) + "\n end\n"
                           : std::string())
                     << "subsection Sample\n set Number of grains = " << c.n << "\n set Size dispersion = 0.2\n"
                     << " set Grain rotations = " << c.rotations << "\n end\n"
                     << "subsection Materials\n set Grain friction = " << c.mu << "\n end\n"
                     << "subsection Compaction\n set Hold window = 200\n set Ramp steps = " << (c.deformable ? 200 : 300)
                     << "\n set Kinetic energy tolerance = 1e-5\n" << (c.deformable ? " set Preparation = rigid\n" : "") << " end\n"
                     << "subsection Biaxial\n set Confining pressure = " << c.confining << "\n set Axial strain rate = 1\n"
                     << " set Final axial strain = " << c.final_strain << "\n set Output interval = 0.005\n"
                     << " set Preparation friction = " << c.preparation << "\n"
                     << " set Preparation file = " << c.preparation_file << "\n"
                     << " set Isotropic tolerance = " << c.isotropic_tolerance << "\n end\n"
                     << "subsection Output\n set Directory = " << (dir / "run").string()
                     << "\n set Snapshots = false\n set Plots = false\n set Progress interval = 0\n end\n";
  return read_parameters(prm);
}

boost::property_tree::ptree run_biaxial(double mu, const std::string &preparation = "grains", const std::string &rotations = "free")
{
  const fs::path dir =
    fs::temp_directory_path() / ("softgrains_test_biaxial_" + std::to_string(mu) + "_" + preparation + "_" + rotations);
  BiaxialCase c;
  c.mu = mu, c.preparation = preparation, c.rotations = rotations;
  const RunParameters p = biaxial_case(dir, c);
  if (rotations == "free")
    EXPECT_EQ(run_case(p), 0);
  else
    EXPECT_THROW(run_case(p), NumericalError) << "a locked sample is no result";
  boost::property_tree::ptree s;
  boost::property_tree::read_json((dir / "run" / "summary.json").string(), s);
  std::ifstream csv(dir / "run" / "biaxial.csv");
  unsigned      lines = 0;
  for (std::string l; std::getline(csv, l);)
    ++lines;
  if (rotations == "free")
    EXPECT_EQ(lines, 1u + 17u) << "header + rows at eps_a = 0, 0.005, ..., 0.08";
  else
    EXPECT_LT(lines, 1u + 17u) << "a locked sample stops at its first locked row";
  std::printf("biaxial mu = %.1f (preparation %s, rotations %s): isotropic phi %.4f, peak sin(phi) %.4f at eps_a %.3f, residual %.4f, sin(psi) at the peak %.3f\n",
              mu, preparation.c_str(), rotations.c_str(), s.get<double>("isotropic.phi"), s.get<double>("peak.sin_phi"), s.get<double>("peak.eps_a"),
              s.get<double>("residual.sin_phi", NAN), s.get<double>("peak.sin_psi", NAN)); // null: NaN
  EXPECT_NEAR(s.get<double>("isotropic.P_sigma_over_P"), 1., 0.01);
  if (rotations == "free")
    EXPECT_LE(s.get<double>("inertial_number_max"), 1.5e-3);
  return s;
}
} // namespace

TEST(Biaxial, FrictionlessWeakFrictionalStrongAndDilatant)
{
  const auto s0 = run_biaxial(0.), s5 = run_biaxial(0.5);
  EXPECT_LT(s0.get<double>("residual.sin_phi"), 0.15);
  EXPECT_LT(s0.get<double>("peak.sin_phi"), 0.25);
  EXPECT_GT(s5.get<double>("peak.sin_phi"), s0.get<double>("peak.sin_phi") + 0.1);
  EXPECT_GT(s5.get<double>("peak.sin_phi"), 0.25);
  EXPECT_LT(s5.get<double>("peak.sin_phi"), 0.5);
  EXPECT_GT(s5.get<double>("peak.sin_psi"), 0.);

  const auto d5 = run_biaxial(0.5, "0");
  EXPECT_NEAR(d5.get<double>("isotropic.phi"), s0.get<double>("isotropic.phi"), 1e-3);
  EXPECT_GT(d5.get<double>("isotropic.phi"), s5.get<double>("isotropic.phi") + 0.01);
  EXPECT_DOUBLE_EQ(d5.get<double>("grain_friction"), 0.5);
  EXPECT_GT(d5.get<double>("peak.sin_phi"), s0.get<double>("peak.sin_phi") + 0.1);
  EXPECT_GT(d5.get<double>("peak.sin_psi"), s5.get<double>("peak.sin_psi"));
}

TEST(Biaxial, DenseDiscsThatCannotTurnLockAndTheRunSaysSo)
{
  // Discs that cannot turn (Sample/Grain rotations = fixed) lose rolling, the mechanism that
  // lets free discs yield: the dense 150-disc sample at mu = 0.5 locks against the kinematic top
  // wall (measured, run to the end: sigma_yy up to 2000 p0, sin phi 0.84 between the locks, and
  // above 1 where the Love-Weber tensor of grains out of moment balance has sigma2 < 0; the first
  // locked row, at 0.5 % strain, has sin phi 0.998 and sigma_yy 870 p0). The rows are written,
  // but the run is no result: it stops at the first locked row, exit code 3, summary.json
  // complete = false with the reason.
  const auto free_discs = run_biaxial(0.5, "0"), fixed = run_biaxial(0.5, "0", "fixed");
  EXPECT_NEAR(fixed.get<double>("isotropic.phi"), free_discs.get<double>("isotropic.phi"), 1e-3)
    << "frictionless preparation: no torque on a disc, rotations do not matter";
  EXPECT_FALSE(fixed.get<bool>("complete"));
  EXPECT_NE(fixed.get<std::string>("not_valid").find("the sample locked"), std::string::npos);
  EXPECT_TRUE(free_discs.get<bool>("complete"));
  EXPECT_GT(fixed.get<double>("peak.sin_phi"), 0.95);
}

namespace
{
/// A 150-disc dense biaxial case (frictionless preparation) with 'Preparation file' = prep; the
/// folder of its run.
fs::path run_with_preparation_file(const std::string &tag, double mu, const fs::path &prep, unsigned n = 150)
{
  const fs::path dir = fs::temp_directory_path() / ("softgrains_test_biaxial_prepfile_" + tag);
  BiaxialCase    c;
  c.mu = mu, c.preparation = "0", c.final_strain = 0.02, c.n = n, c.preparation_file = prep.string();
  const RunParameters p = biaxial_case(dir, c);
  EXPECT_EQ(run_case(p), 0);
  return dir / "run";
}
} // namespace

TEST(Biaxial, PreparationFileIsSharedAndExact)
{
  // A friction sweep compacts once: the first run writes the state after the frictionless
  // compaction, the others read it. The checkpoint restores the stepper exactly (warm start
  // included), so a run that reads it repeats the run that wrote it step for step: the same
  // biaxial.csv to the last digit. A run of another friction reads it too; a case with another
  // sample is refused with the parameter named, and the file is left as it was.
  const fs::path prep = fs::temp_directory_path() / "softgrains_test_biaxial_prepfile.state";
  fs::remove(prep);
  const fs::path a = run_with_preparation_file("write", 0.5, prep);
  ASSERT_TRUE(fs::exists(prep));
  EXPECT_NE(file_text(a / "log").find("preparation: written to"), std::string::npos);
  const fs::path b = run_with_preparation_file("read", 0.5, prep);
  EXPECT_NE(file_text(b / "log").find("read from"), std::string::npos);
  EXPECT_EQ(file_text(b / "log").find("isotropic compaction with friction 0 (grains and walls)"), std::string::npos)
    << "the run that reads the file does not compact";
  EXPECT_EQ(file_text(a / "biaxial.csv"), file_text(b / "biaxial.csv"));
  const fs::path c = run_with_preparation_file("other_mu", 0.2, prep);
  EXPECT_NE(file_text(c / "log").find("read from"), std::string::npos);
  EXPECT_NE(file_text(a / "biaxial.csv"), file_text(c / "biaxial.csv")) << "another friction, another shear";
  const auto before = fs::last_write_time(prep);
  try
    {
      run_with_preparation_file("other_sample", 0.5, prep, 120);
      ADD_FAILURE() << "a preparation of 150 discs was used for 120";
    }
  catch (const InputError &e)
    {
      EXPECT_NE(std::string(e.what()).find("parameter 'Preparation file'"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("Number of grains"), std::string::npos) << e.what();
    }
  EXPECT_EQ(fs::last_write_time(prep), before);
}

TEST(Biaxial, IsotropicToleranceHoldsTightShearsLoose)
{
  // 'Isotropic tolerance' solves the compaction and the hold at p0 after friction-on at its own
  // tolerance, the shear at the Contact solver's. Two runs from one Preparation file (150 discs,
  // mu = 0.5): the solver at 1e-4 throughout, and the solver at 1e-2 with the isotropic stages at
  // 1e-4. Their isotropic states are the same state step for step (the first row of biaxial.csv,
  // the state before the shear, to the last digit); the shears differ, and the loose one costs
  // fewer sweeps per step (measured: 32 against 735 per shear step).
  const fs::path prep = fs::temp_directory_path() / "softgrains_test_biaxial_isotol.state";
  fs::remove(prep);
  auto run = [&](const std::string &tag, const std::string &tol, const std::string &iso) {
    const fs::path dir = fs::temp_directory_path() / ("softgrains_test_biaxial_isotol_" + tag);
    BiaxialCase    c;
    c.mu = 0.5, c.preparation = "0", c.final_strain = 0.02, c.preparation_file = prep.string();
    c.tolerance = tol, c.isotropic_tolerance = iso;
    EXPECT_EQ(run_case(biaxial_case(dir, c)), 0);
    boost::property_tree::ptree s;
    boost::property_tree::read_json((dir / "run" / "summary.json").string(), s);
    return std::make_pair(dir / "run", s);
  };
  const auto [tight, st] = run("tight", "1e-4", "contact solver");
  const auto [loose, sl] = run("loose", "1e-2", "1e-4");
  auto row = [](const fs::path &d, unsigned k) {
    std::istringstream in(file_text(d / "biaxial.csv"));
    std::string        l;
    for (unsigned i = 0; i <= k + 1 && std::getline(in, l); ++i)
      ;
    return l;
  };
  EXPECT_EQ(row(tight, 0), row(loose, 0)) << "the same isotropic state";
  EXPECT_NE(row(tight, 4), row(loose, 4)) << "another shear";
  EXPECT_DOUBLE_EQ(sl.get<double>("isotropic.contact_solver_tolerance"), 1e-4);
  EXPECT_DOUBLE_EQ(sl.get<double>("shear_contact_solve.tolerance"), 1e-2);
  EXPECT_DOUBLE_EQ(st.get<double>("isotropic.contact_solver_tolerance"), 1e-4);
  EXPECT_EQ(sl.get<unsigned long>("steps") - sl.get<unsigned long>("shear_contact_solve.steps"),
            st.get<unsigned long>("steps") - st.get<unsigned long>("shear_contact_solve.steps"))
    << "the same hold";
  EXPECT_LT(sl.get<double>("shear_contact_solve.sweeps_per_step"), 0.5 * st.get<double>("shear_contact_solve.sweeps_per_step"));
  std::printf("shear sweeps per step: %.0f at 1e-4, %.0f at 1e-2\n", st.get<double>("shear_contact_solve.sweeps_per_step"),
              sl.get<double>("shear_contact_solve.sweeps_per_step"));
}

TEST(Biaxial, DeformableGrainsDenseFrictionalDilateAndShareTheirPreparation)
{
  // 80 deformable grains (disk_q20, neo-Hookean, nu = 0.4999) at p0/E = 1e-3, compacted frictionless
  // from a rigid preparation at the same friction, then sheared to 4 % at I ~ 3e-4. References:
  //   - the preparation is the same state whatever the grains' friction (a frictionless
  //     compaction, rigid preparation included: before 2026-12-22 the rigid one ran at the grains'
  //     friction, and 30 grains at mu = 0 and 0.5 started from phi 0.770 and 0.794): the run that
  //     reads the file starts from the writer's packing fraction to the settling of the hold (1e-4);
  //   - the checkpoint restores deformable grains exactly: a reading run at the writer's friction
  //     repeats its rows to the last digit (a 1 % run: its rows are the writer's first three);
  //   - the servo keeps the lateral stress: the side walls carry p0 within 2 % at every row (the
  //     wall force is set to p0 H before each step; what differs is the grains' inertia);
  //   - dense grains with friction (mu = 0.5) are stronger than frictionless ones and dilate at the
  //     peak, as rigid discs do (measured: peak sin phi 0.61 against 0.25, sin psi 0.37; another
  //     sample, Seed 5: 0.63 against 0.32, sin psi 0.38);
  //     the polygonal q20 grains, frictionless, still reach sin phi ~0.3 (angular shapes
  //     interlock: frictionless polygons have a macroscopic friction, e.g. Azema et al. 2007).
  const fs::path prep = fs::temp_directory_path() / "softgrains_test_biaxial_deformable_prep.state";
  fs::remove(prep);
  auto run = [&](const std::string &tag, double mu, double strain) {
    const fs::path dir = fs::temp_directory_path() / ("softgrains_test_biaxial_deformable_" + tag);
    BiaxialCase    c;
    c.mu = mu, c.preparation = "0", c.final_strain = strain, c.n = 80, c.preparation_file = prep.string();
    c.deformable = true, c.confining = 1e-3;
    EXPECT_EQ(run_case(biaxial_case(dir, c)), 0);
    boost::property_tree::ptree s;
    boost::property_tree::read_json((dir / "run" / "summary.json").string(), s);
    return std::make_pair(dir / "run", s);
  };
  const auto [a_dir, a] = run("write", 0.5, 0.04);
  const auto [b_dir, b] = run("read", 0.5, 0.01);
  const auto [c_dir, c] = run("frictionless", 0., 0.04);
  EXPECT_NE(file_text(a_dir / "log").find("preparation: written to"), std::string::npos);
  EXPECT_NE(file_text(b_dir / "log").find("read from"), std::string::npos);
  EXPECT_NE(file_text(c_dir / "log").find("read from"), std::string::npos);
  {
    std::istringstream       wa(file_text(a_dir / "biaxial.csv")), rb(file_text(b_dir / "biaxial.csv"));
    std::vector<std::string> la, lb;
    for (std::string l; std::getline(wa, l);)
      la.push_back(l);
    for (std::string l; std::getline(rb, l);)
      lb.push_back(l);
    ASSERT_EQ(la.size(), 1u + 9u);
    ASSERT_EQ(lb.size(), 1u + 3u);
    for (unsigned k = 0; k < lb.size(); ++k)
      EXPECT_EQ(la[k], lb[k]) << "row " << k;
  }
  const double P0 = a.get<double>("confining_pressure");
  for (const auto &[dir, s] : {std::make_pair(a_dir, a), std::make_pair(c_dir, c)})
    {
      EXPECT_EQ(s.get<std::string>("grain_model"), "deformable");
      EXPECT_TRUE(s.get<bool>("complete"));
      EXPECT_NEAR(s.get<double>("isotropic.P_sigma_over_P"), 1., 0.01);
      EXPECT_LE(s.get<double>("inertial_number_max"), 1e-3);
      EXPECT_EQ(s.get<unsigned>("shear_contact_solve.steps_at_sweep_cap"), 0u);
      std::istringstream csv(file_text(dir / "biaxial.csv"));
      std::string        line;
      std::getline(csv, line);
      std::vector<std::string> head;
      for (std::stringstream h(line); std::getline(h, line, ',');)
        head.push_back(line);
      const long side = std::find(head.begin(), head.end(), "sigma_side_walls") - head.begin();
      ASSERT_LT(side, long(head.size()));
      while (std::getline(csv, line))
        {
          std::vector<std::string> f;
          for (std::stringstream r(line); std::getline(r, line, ',');)
            f.push_back(line);
          EXPECT_NEAR(std::stod(f[side]) / P0, 1., 0.02) << dir << " row at eps_a " << f[0];
        }
    }
  std::printf("deformable biaxial: isotropic phi %.5f / %.5f; peak sin(phi) mu 0.5: %.4f at %.3f (sin psi %.3f), "
              "frictionless: %.4f at %.3f\n",
              a.get<double>("isotropic.phi"), c.get<double>("isotropic.phi"), a.get<double>("peak.sin_phi"),
              a.get<double>("peak.eps_a"), a.get<double>("peak.sin_psi"), c.get<double>("peak.sin_phi"),
              c.get<double>("peak.eps_a"));
  EXPECT_NEAR(a.get<double>("isotropic.phi"), c.get<double>("isotropic.phi"), 1e-4);
  EXPECT_GT(a.get<double>("peak.sin_phi"), c.get<double>("peak.sin_phi") + 0.15);
  EXPECT_GT(a.get<double>("peak.sin_psi"), 0.);
}
