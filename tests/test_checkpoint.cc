// Checkpoint and restart (io/checkpoint.h). A compaction interrupted in the middle of a level
// (by the flag a SIGINT/SIGTERM raises) and resumed from its checkpoint in a fresh scene and
// stepper must repeat the uninterrupted run exactly: the same steps, the same stable states
// bit for bit (phi, Z*, P_sigma, Voronoi strain, K) and the same final positions. That holds
// because the checkpoint carries everything a step depends on: the bodies and grains, the
// clock and step subdivision, and the last step's impulses (the next step's warm start).
// Checked on 12 frictional deformable grains (node contacts, tangential impulses), once more
// with the iteration matrices kept across steps (rebuilt from the checkpoint), and on 60
// rigid disks. Bad checkpoints stop with a message naming the file: other parameters (with
// the first line that differs), a truncated file, a file that is not a checkpoint.
#include <softgrains/drivers/case_runner.h>
#include <softgrains/drivers/compaction_driver.h>
#include <softgrains/io/checkpoint.h>
#include <softgrains/io/parameters.h>

#include <gtest/gtest.h>

#include "file_text.h"
#include <omp.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

using namespace softgrains;

namespace
{
RunParameters parameters(const std::string &name, const std::string &body, const std::vector<std::string> &overrides = {})
{
  const auto prm = std::filesystem::temp_directory_path() / ("softgrains_ckpt_" + name + ".prm");
  std::ofstream(prm) << body;
  RunParameters p = read_parameters(prm.string(), overrides);
  std::filesystem::remove(prm);
  return p;
}

struct Finished
{
  std::vector<StableState> states;
  unsigned long            steps = 0;
  std::vector<Vec3>        q;
  std::vector<Eigen::VectorXd> u;
  unsigned long            cuts = 0, boosts = 0;
};

Finished finish(const Scene &s, const MoreauJean &mj, std::vector<StableState> states)
{
  Finished f{std::move(states), mj.steps(), s.q, {}, mj.step_cuts(), mj.mass_boosts()};
  for (const DeformableGrain &g : s.deformable)
    f.u.push_back(g.u);
  return f;
}

void expect_same(const Finished &a, const Finished &b)
{
  ASSERT_EQ(a.states.size(), b.states.size());
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.cuts, b.cuts);
  EXPECT_EQ(a.boosts, b.boosts);
  for (std::size_t k = 0; k < a.states.size(); ++k)
    {
      const StableState &x = a.states[k], &y = b.states[k];
      EXPECT_EQ(x.step, y.step) << k;
      EXPECT_EQ(x.level_steps, y.level_steps) << k;
      EXPECT_EQ(x.obs.phi, y.obs.phi) << k;
      EXPECT_EQ(x.obs.Z_star, y.obs.Z_star) << k;
      EXPECT_EQ(x.obs.P_sigma, y.obs.P_sigma) << k;
      EXPECT_EQ(x.eps_v, y.eps_v) << k;
      EXPECT_EQ(x.voronoi_strain, y.voronoi_strain) << k;
      EXPECT_EQ(x.K_over_E, y.K_over_E) << k;
      EXPECT_EQ(x.mean_sweeps, y.mean_sweeps) << k;
    }
  ASSERT_EQ(a.q.size(), b.q.size());
  for (std::size_t i = 0; i < a.q.size(); ++i)
    EXPECT_EQ(a.q[i], b.q[i]) << "body " << i;
  ASSERT_EQ(a.u.size(), b.u.size());
  for (std::size_t g = 0; g < a.u.size(); ++g)
    EXPECT_EQ(a.u[g], b.u[g]) << "grain " << g;
}

/// Runs the case uninterrupted, then again with a checkpoint at every step and an interrupt
/// `after` steps into the run, then resumed from the checkpoint; the two must agree exactly.
/// boosts_before, if given: the mass boosts done before the interrupt.
void interrupt_and_resume(const RunParameters &p, unsigned long after, unsigned long *boosts_before = nullptr)
{
  const std::string path = (std::filesystem::temp_directory_path() / "softgrains_test_checkpoint").string();
  Finished          reference;
  {
    Scene            s = build_scene(p);
    MoreauJean       mj(s, p.time, p.contact_solver, p.newton);
    CompactionDriver drv(s, mj, p.compaction, p.observables, std::cout);
    reference = finish(s, mj, drv.run());
  }
  ASSERT_GT(reference.steps, after + 10);
  CompactionSettings every_step = p.compaction;
  every_step.checkpoint_seconds = 1e-12;
  unsigned long written = 0, interrupted_at = 0;
  {
    Scene            s = build_scene(p);
    MoreauJean       mj(s, p.time, p.contact_solver, p.newton);
    CompactionDriver drv(s, mj, every_step, p.observables, std::cout);
    set_interrupt_requested(false);
    try
      {
        drv.run({}, [&](const CompactionProgress &progress) {
          write_checkpoint(path, p.fingerprint, mj, progress);
          ++written;
          if (mj.steps() == after)
            set_interrupt_requested(true); // as a signal would
        });
        FAIL() << "the run was not interrupted";
      }
    catch (const Interrupted &e)
      {
        interrupted_at = mj.steps();
        if (boosts_before)
          *boosts_before = mj.mass_boosts();
        std::printf("%s (%lu checkpoints written)\n", e.what(), written);
      }
    set_interrupt_requested(false);
  }
  EXPECT_EQ(interrupted_at, after + 1);
  Scene            s = build_scene(p);
  MoreauJean       mj(s, p.time, p.contact_solver, p.newton);
  CompactionDriver drv(s, mj, p.compaction, p.observables, std::cout);
  const CompactionProgress progress = read_checkpoint(path, p.fingerprint, mj);
  EXPECT_EQ(mj.steps(), interrupted_at);
  EXPECT_GT(progress.level_steps, 0u); // inside a level, not at a stable state
  drv.resume_from(progress);
  const Finished resumed = finish(s, mj, drv.run());
  expect_same(reference, resumed);
  std::filesystem::remove(path);
}

const std::string deformable_case = "set Grain model = deformable\n"
                                    "subsection Sample\n set Number of grains = 12\n set Seed = 3\n end\n"
                                    "subsection Materials\n set Grain friction = 0.4\n end\n"
                                    "subsection Deformable grains\n set Mesh = meshes/disk_q20.msh\n end\n"
                                    "subsection Time stepping\n set Time step = 1e-5\n set Alert distance = 0.02\n end\n"
                                    "subsection Contact solver\n set Tolerance = 1e-5\n end\n"
                                    "subsection Compaction\n set Pressure levels = 1e-3, 1e-2\n set Ramp steps = 100\n"
                                    " set Hold window = 100\n end\n"
                                    "subsection Observables\n set Voronoi cells = true\n end\n";
} // namespace

TEST(Checkpoint, DeformableRunResumesExactly)
{
  // Level 1 takes a few hundred steps: step 150 is inside it, past the ramp.
  interrupt_and_resume(parameters("deformable", deformable_case), 150);
}

TEST(Checkpoint, DeformableRunWithKeptIterationMatricesResumesExactly)
{
  // The kept matrices are part of the state: the checkpoint stores where each was assembled
  // and the resumed run rebuilds them, so that it repeats the uninterrupted run bit for bit.
  interrupt_and_resume(parameters("deformable_kept", deformable_case,
                                  {"Deformable grains/Iteration matrix=kept across steps"}),
                       150);
}

TEST(Checkpoint, MassScaledRunResumesExactly)
{
  // Compaction/Mass scaling = 10 scales the masses by 1.6 at level 1 and by 16 at level 2:
  // the interrupt falls inside level 1, so the checkpoint must carry the scale (and the kept
  // matrices, which hold M, be rebuilt with it), and the resumed run then scales for level 2.
  const RunParameters p = parameters("deformable_mass_scaled", deformable_case,
                                     {"Deformable grains/Iteration matrix=kept across steps", "Compaction/Mass scaling=10"});
  ASSERT_EQ(p.compaction.mass_scale.size(), 2u);
  EXPECT_NEAR(p.compaction.mass_scale[0], 1.6, 1e-12);
  EXPECT_NEAR(p.compaction.mass_scale[1], 16., 1e-12);
  interrupt_and_resume(p, 150);
}

TEST(Checkpoint, MassBoostedRunResumesExactly)
{
  // Deformable grains/Maximum mass boost: grains whose K^ is indefinite get 4, 16, 64 times
  // their mass. The second level (P/E 0.1 at h = 1e-5 s, beyond the rotation mode's h*) boosts
  // grains again after the reset at its start; the interrupt at step 150 falls inside level 1
  // after its first boosts, so the checkpoint must carry each grain's factor (and rebuild the
  // kept matrices with it).
  const RunParameters p = parameters("deformable_boost", deformable_case,
                                     {"Deformable grains/Iteration matrix=kept across steps",
                                      "Deformable grains/Maximum mass boost=64", "Compaction/Pressure levels=1e-3, 0.1"});
  unsigned long boosts = 0;
  interrupt_and_resume(p, 150, &boosts);
  EXPECT_GT(boosts, 0u) << "no boost before the interrupt: the test checks nothing";
}

TEST(Checkpoint, RunStoppedJustBeforeTheReturnToTheLongerStepResumesExactly)
{
  // P/E = 0.1 at h = 1e-5 s cuts steps (the rotation mode's h*, as above, without boosts); 20
  // clean steps later the stepper returns to the longer step, and the next step's warm start
  // scales the carried impulses by h_new / h_old. A checkpoint taken at the step before that
  // return must carry the substep the step ended with (last_step_size), not the one the next
  // step takes: taken from the level instead, the resumed run started that step from half the
  // uninterrupted run's impulses, and its results differed in the tenth digit (CI, 2026-12-25:
  // an MPI run stopped by SIGTERM at such a step).
  const RunParameters p = parameters("deformable_cuts", deformable_case, {"Compaction/Pressure levels=1e-3, 0.1"});
  std::vector<double> h; // h[s]: the substep of step s, for the steps a checkpoint follows
  {
    Scene              s = build_scene(p);
    MoreauJean         mj(s, p.time, p.contact_solver, p.newton);
    CompactionSettings every_step = p.compaction;
    every_step.checkpoint_seconds = 1e-12;
    CompactionDriver drv(s, mj, every_step, p.observables, std::cout);
    drv.run({}, [&](const CompactionProgress &) {
      h.resize(mj.steps() + 1, 0.);
      h[mj.steps()] = mj.last_step_size();
    });
  }
  // The checkpoint is to follow the last such step: at the second level, where the grains carry
  // the load (early in the first ramp the contacts carry nothing, the scaling does not show).
  unsigned long stop = 0;
  for (unsigned long s = 2; s + 1 < h.size(); ++s)
    if (h[s] > 0. && h[s] < h[s + 1])
      stop = s;
  ASSERT_GT(stop, 0u) << "no return to the longer step inside a level: the test checks nothing";
  // The interrupt raised after step stop - 1 is answered after step stop, with its checkpoint.
  interrupt_and_resume(p, stop - 1);
}

TEST(Checkpoint, RigidRunResumesExactly)
{
  interrupt_and_resume(parameters("rigid", "subsection Sample\n set Number of grains = 60\n set Seed = 2\n end\n"
                                           "subsection Materials\n set Grain friction = 0.3\n end\n"
                                           "subsection Compaction\n set Pressure levels = 1e-4, 1e-3, 1e-2\n"
                                           " set Ramp steps = 200\n set Hold window = 200\n end\n"),
                       700);
}

TEST(Checkpoint, BadCheckpointsStopWithAMessage)
{
  const RunParameters p    = parameters("bad", deformable_case);
  const std::string   path = (std::filesystem::temp_directory_path() / "softgrains_test_bad_checkpoint").string();
  Scene               s    = build_scene(p);
  MoreauJean          mj(s, p.time, p.contact_solver, p.newton);
  CompactionProgress  progress;
  write_checkpoint(path, p.fingerprint, mj, progress);
  EXPECT_NO_THROW(read_checkpoint(path, p.fingerprint, mj));

  const RunParameters other = parameters("bad", deformable_case, {"Materials/Grain friction=0.2"});
  try
    {
      read_checkpoint(path, other.fingerprint, mj);
      ADD_FAILURE() << "other parameters accepted";
    }
  catch (const InputError &e)
    {
      const std::string m = e.what();
      std::printf("%s\n", m.c_str());
      EXPECT_NE(m.find(path), std::string::npos);
      EXPECT_NE(m.find("Grain friction = 0.4"), std::string::npos);
      EXPECT_NE(m.find("Grain friction = 0.2"), std::string::npos);
    }

  const std::string bytes = file_text(path);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() / 2);
  EXPECT_THROW(
    {
      try
        {
          read_checkpoint(path, p.fingerprint, mj);
        }
      catch (const InputError &e)
        {
          EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
          throw;
        }
    },
    InputError);
  std::ofstream(path, std::ios::trunc) << "set Driver = compaction\n";
  EXPECT_THROW(read_checkpoint(path, p.fingerprint, mj), InputError);
  std::filesystem::remove(path);
}

TEST(Checkpoint, FingerprintListsChangedParametersOnly)
{
  // A checkpoint written before a parameter existed lists every parameter but that one; the
  // parameter, added later at its default, must not make the checkpoint unreadable. The
  // fingerprint therefore keeps only values that differ from the defaults (and never Output).
  const std::string old_listing = "subsection Deformable grains\n"
                                  "  set Maximum mass shift = 0\n"
                                  "  set Mesh               = meshes/disk_q20.msh\n"
                                  "end\n"
                                  "subsection Output\n  set Directory = results/x\nend\n";
  const std::string expected    = "set Deformable grains/Mesh = meshes/disk_q20.msh\n";
  EXPECT_EQ(canonical_fingerprint(old_listing), expected);
  EXPECT_EQ(canonical_fingerprint(expected), expected);
  const RunParameters p = parameters("fp", "subsection Deformable grains\n set Mesh = meshes/disk_q20.msh\n"
                                           " set Iteration matrix = every iteration\n end\n"
                                           "set Grain model = deformable\n");
  EXPECT_NE(p.fingerprint.find(expected), std::string::npos) << p.fingerprint;
  EXPECT_EQ(p.fingerprint.find("Iteration matrix"), std::string::npos) << "a default value is listed";
}

TEST(Checkpoint, MutualPairsSwitchReachesTheSolverAndTheFingerprint)
{
  // Contact solver/Mutual pairs (default true) selects the frictionless 2x2 pair solve; off, the
  // NLGS takes other iterates to the same fixed point, so a checkpoint of one must not resume
  // as the other.
  const std::string body = "set Grain model = deformable\n";
  const RunParameters on = parameters("pairs_on", body), off = parameters("pairs_off", body, {"Contact solver/Mutual pairs=false"});
  EXPECT_TRUE(dynamic_cast<const NlgsSolver &>(*on.contact_solver).settings().mutual_pairs);
  EXPECT_FALSE(dynamic_cast<const NlgsSolver &>(*off.contact_solver).settings().mutual_pairs);
  EXPECT_EQ(on.fingerprint.find("Mutual pairs"), std::string::npos) << on.fingerprint;
  EXPECT_NE(off.fingerprint.find("set Contact solver/Mutual pairs = false"), std::string::npos) << off.fingerprint;
  // The rigid preparation has no node contacts: both start from the same prepared disks.
  EXPECT_EQ(preparation_fingerprint(on.fingerprint), preparation_fingerprint(off.fingerprint));
}

TEST(Checkpoint, ResultsDoNotDependOnTheThreadCount)
{
  // The FE work of a step is spread over the grains (OpenMP); each grain's arithmetic is the
  // same on any thread, so one thread and two give the same run bit for bit (which is also why
  // the fingerprint of a checkpoint leaves out Threads).
  const RunParameters p = parameters("threads", deformable_case, {"Deformable grains/Iteration matrix=kept across steps"});
  Finished            run[2];
  for (int k = 0; k < 2; ++k)
    {
      omp_set_num_threads(k + 1);
      Scene            s = build_scene(p);
      MoreauJean       mj(s, p.time, p.contact_solver, p.newton);
      CompactionDriver drv(s, mj, p.compaction, p.observables, std::cout);
      run[k] = finish(s, mj, drv.run());
    }
  expect_same(run[0], run[1]);
}

TEST(Checkpoint, ResumedRunReadsTheRigidPreparation)
{
  // A resumed run with Preparation = rigid reads the prepared disks from <dir>/preparation
  // instead of repeating the preparation (minutes at 1500 grains), and ends as the first run.
  const auto dir = std::filesystem::temp_directory_path() / "softgrains_test_preparation";
  std::filesystem::remove_all(dir);
  const RunParameters p = parameters("prep", deformable_case,
                                     {"Compaction/Preparation=rigid", "Compaction/Pressure levels=1e-3", "Output/Directory=" + dir.string(),
                                      "Output/Snapshots=false", "Output/Plots=false"});
  ASSERT_EQ(run_case(p), 0);
  const std::string prep = preparation_path(dir.string());
  ASSERT_TRUE(std::filesystem::exists(prep));
  const auto read = file_text;
  const std::string first_csv = read(dir / "compaction.csv");

  DiskSample sample = initial_sample(p), prepared = sample;
  ASSERT_TRUE(read_preparation(prep, preparation_fingerprint(p.fingerprint), prepared));
  double moved = 0.;
  for (std::size_t i = 0; i < sample.centres.size(); ++i)
    moved = std::max(moved, (prepared.centres[i] - sample.centres[i]).norm());
  EXPECT_GT(moved, 0.); // the compacted disks, not the deposit
  const RunParameters other = parameters("prep", deformable_case, {"Materials/Grain friction=0.2"});
  EXPECT_FALSE(read_preparation(prep, preparation_fingerprint(other.fingerprint), prepared)); // then the preparation is repeated

  // The rigid preparation reads neither the Poisson ratio nor the mass scaling: a case that
  // differs only there starts from the same disks, and --resume without a checkpoint reads
  // them. Another mesh sizes the disks differently (they circumscribe its polygon).
  const std::vector<std::string> base = {"Compaction/Preparation=rigid", "Compaction/Pressure levels=1e-3",
                                         "Output/Snapshots=false", "Output/Plots=false"};
  const auto with = [&](std::vector<std::string> extra) {
    extra.insert(extra.end(), base.begin(), base.end());
    return parameters("prep_variant", deformable_case, extra);
  };
  const auto dir2 = std::filesystem::temp_directory_path() / "softgrains_test_preparation_nu";
  std::filesystem::remove_all(dir2);
  const RunParameters softer = with({"Deformable grains/Poisson ratio=0.49", "Compaction/Mass scaling=1.5",
                                     "Output/Directory=" + dir2.string()});
  EXPECT_TRUE(read_preparation(prep, preparation_fingerprint(softer.fingerprint), prepared));
  EXPECT_FALSE(read_preparation(prep, preparation_fingerprint(with({"Deformable grains/Mesh=meshes/disk_q48.msh"}).fingerprint), prepared));
  std::filesystem::create_directories(dir2);
  std::filesystem::copy_file(prep, preparation_path(dir2.string()));
  ASSERT_EQ(run_case(softer, true), 0);
  const std::string log2 = read(dir2 / "log");
  EXPECT_NE(log2.find("rigid preparation read from"), std::string::npos) << log2;
  EXPECT_EQ(log2.find("rigid preparation:"), std::string::npos) << log2; // not repeated
  // Its wall time has no preparation in it, and its summary does not claim one.
  EXPECT_EQ(read(dir2 / "summary.json").find("\"preparation\":"), std::string::npos);
  std::filesystem::remove_all(dir2);

  // A run stopped during its rigid preparation (here after its first step, and once more after
  // the resumed one's first step) leaves the preparation's own checkpoint and no preparation
  // file; resumed, it continues from that step and ends with the same disks, byte for byte.
  const auto dir3 = std::filesystem::temp_directory_path() / "softgrains_test_preparation_interrupted";
  std::filesystem::remove_all(dir3);
  const RunParameters p3 = with({"Output/Directory=" + dir3.string()});
  set_interrupt_requested(true); // as a signal would
  try
    {
      run_case(p3);
      ADD_FAILURE() << "the preparation was not interrupted";
    }
  catch (const Interrupted &e)
    {
      EXPECT_EQ(std::string(e.what()).rfind("rigid preparation interrupted at step 1 ", 0), 0u) << e.what();
    }
  EXPECT_TRUE(std::filesystem::exists(preparation_checkpoint_path(dir3.string())));
  EXPECT_FALSE(std::filesystem::exists(preparation_path(dir3.string())));
  set_interrupt_requested(true);
  EXPECT_THROW(run_case(p3, true), Interrupted);
  set_interrupt_requested(false);
  ASSERT_EQ(run_case(p3, true), 0);
  const std::string log3 = read(dir3 / "log");
  EXPECT_NE(log3.find("rigid preparation resumed from " + preparation_checkpoint_path(dir3.string()) + " at step 1\n"),
            std::string::npos) << log3;
  EXPECT_NE(log3.find("at step 2\n"), std::string::npos) << log3; // the second resume went on from there
  EXPECT_EQ(read(preparation_path(dir3.string())), read(prep));
  EXPECT_FALSE(std::filesystem::exists(preparation_checkpoint_path(dir3.string()))); // superseded
  // summary.json splits the preparation's wall time out, within the total.
  for (const auto &d : {dir, dir3})
    {
      const std::string summary = read(d / "summary.json");
      const auto        at      = summary.find("\"preparation\": ");
      ASSERT_NE(at, std::string::npos) << d;
      const double prep_s  = std::stod(summary.substr(at + 15));
      const double total_s = std::stod(summary.substr(summary.find("\"total\": ") + 9));
      EXPECT_GT(prep_s, 0.) << d;
      EXPECT_LE(prep_s, total_s) << d;
    }
  // The same case run with snapshots, then resumed (complete) without them: the checkpoint's
  // snapshot list is skipped, and the preparation time stored behind it is either read right or
  // not claimed, never read from the wrong bytes.
  const auto prep_time = [&](const std::filesystem::path &d) {
    const std::string summary = read(d / "summary.json");
    const auto        at      = summary.find("\"preparation\": ");
    return at == std::string::npos ? -1. : std::stod(summary.substr(at + 15));
  };
  const RunParameters with_snapshots = parameters("prep_variant", deformable_case,
                                                  {"Compaction/Preparation=rigid", "Compaction/Pressure levels=1e-3",
                                                   "Output/Plots=false", "Output/Directory=" + dir3.string()});
  std::filesystem::remove_all(dir3);
  ASSERT_EQ(run_case(with_snapshots), 0);
  const double with_s = prep_time(dir3);
  EXPECT_GT(with_s, 0.);
  ASSERT_EQ(run_case(p3, true), 0); // p3: Output/Snapshots = false
  const double after = prep_time(dir3);
  EXPECT_TRUE(after == -1. || after == with_s) << after << " (stored " << with_s << ")";
  std::filesystem::remove_all(dir3);

  // Resuming the finished run from its last checkpoint: the preparation is read, not repeated.
  ASSERT_EQ(run_case(p, true), 0);
  const std::string log = read(dir / "log");
  EXPECT_NE(log.find("rigid preparation read from " + prep), std::string::npos) << log;
  EXPECT_EQ(log.find("repeating the rigid preparation"), std::string::npos);
  EXPECT_EQ(read(dir / "compaction.csv"), first_csv);
  EXPECT_NE(read(dir / "summary.json").find("\"preparation\": "), std::string::npos); // from the checkpoint

  const std::string bytes = read(prep);
  std::ofstream(prep, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() - 5);
  EXPECT_THROW(read_preparation(prep, preparation_fingerprint(p.fingerprint), prepared), InputError);
  std::filesystem::remove_all(dir);
}

TEST(Checkpoint, PreparationKineticEnergyFactorReachesThePreparationAndItsFingerprint)
{
  // Compaction/Preparation kinetic energy factor loosens the kinetic energy criterion of the
  // rigid preparation alone. On 60 frictional disks at P/E 1e-3 with a tolerance of 1e-8, where
  // that criterion is the last to pass (600 steps with the factor 1, one hold window more than
  // with 100, on the AMD EPYC vm; 1e-9 never passes), a factor of 100 ends the preparation
  // earlier. At 1e-7 it was 700 against 600 on the Intel Xeon vm but 500 against 500 on the
  // AMD one: round-off differences between the hosts move the step at which the kinetic energy
  // passes. 1e-8 is tighter for both runs (not yet measured on the Intel host). Both end in
  // stable states (phi to 'Stability tolerance' = 5e-4 over a hold window, the stress balance as
  // the levels), so their packing fractions may differ by about that much. A stored preparation
  // of one is not read by the other.
  const std::string body = "set Grain model = deformable\n"
                           "subsection Sample\n set Number of grains = 60\n set Seed = 3\n end\n"
                           "subsection Materials\n set Grain friction = 0.4\n end\n"
                           "subsection Deformable grains\n set Mesh = meshes/disk_q20.msh\n end\n"
                           "subsection Compaction\n set Pressure levels = 1e-3\n set Ramp steps = 100\n"
                           " set Hold window = 100\n set Preparation = rigid\n set Kinetic energy tolerance = 1e-8\n"
                           " set Stress balance tolerance = 5e-3\n end\n";
  const auto with_factor = [&](const std::string &factor) {
    return parameters("prep_factor", body, {"Compaction/Preparation kinetic energy factor=" + factor});
  };
  // The preparation's steps and phi, from its last log line ("... phi P, Z* Z, N steps, T s").
  const auto prepare = [](const RunParameters &p, double &phi) {
    std::ostringstream log;
    prepare_rigid(p, initial_sample(p), log);
    const std::string text = log.str();
    const auto        at   = text.find("rigid preparation done: phi ");
    EXPECT_NE(at, std::string::npos) << text;
    phi = std::stod(text.substr(at + 28));
    const auto steps_at = text.find(" steps, ", at);
    return std::stoul(text.substr(text.rfind(", ", steps_at - 1) + 2));
  };
  const RunParameters one = with_factor("1"), hundred = with_factor("100");
  double              phi_strict = 0., phi_loose = 0.;
  const unsigned long strict = prepare(one, phi_strict), loose = prepare(hundred, phi_loose);
  std::cout << "preparation: " << strict << " steps (factor 1, phi " << phi_strict << "), " << loose
            << " (factor 100, phi " << phi_loose << ")\n";
  EXPECT_LT(loose, strict) << "steps of the preparation";
  EXPECT_NEAR(phi_loose, phi_strict, 5e-4 * phi_strict);
  EXPECT_EQ(one.fingerprint.find("kinetic energy factor"), std::string::npos) << one.fingerprint;
  EXPECT_NE(preparation_fingerprint(one.fingerprint), preparation_fingerprint(hundred.fingerprint));
  // Without a rigid preparation or without the criterion it has nothing to loosen: refused.
  EXPECT_THROW(parameters("prep_factor", body, {"Compaction/Preparation=none", "Compaction/Preparation kinetic energy factor=10"}),
               InputError);
  EXPECT_THROW(parameters("prep_factor", body, {"Compaction/Kinetic energy tolerance=0", "Compaction/Preparation kinetic energy factor=10"}),
               InputError);
  EXPECT_THROW(with_factor("0.5"), InputError);
}
