// Rigid-disk isotropic compaction, checked against independent references:
//  * statics of the box: at a stable state the Love–Weber stress equals the applied pressure,
//    P_sigma = P within 1 % (the wall forces are P x side length; inertia is negligible once
//    phi has stopped changing);
//  * the contact law: no penetration beyond 1e-4 d (theta = 1, see below), and
//    |f_t| <= mu f_n on every contact;
//  * 2D jamming of frictionless bidisperse disks (50:50, ratio 1.4): phi_J ~ 0.84 (Schreck,
//    O'Hern & Silbert, arXiv 1007.2162; 0.82-0.86 accepted) and isostatic Z* = 4 (Henkes et
//    al. arXiv 0907.3451; +-0.3 accepted) in the bulk; with mu = 0.8, lower phi and Z* towards
//    d + 1 = 3 (generalised isostaticity).
#include <softgrains/drivers/compaction_driver.h>
#include <softgrains/observables/state_observables.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <sstream>

using namespace softgrains;

namespace
{
std::vector<StableState> compact(double mu, unsigned n, std::vector<double> levels, double stress_tol = 0.,
                                 unsigned hold = 500, unsigned ramp = 500)
{
  SampleSpec spec;
  spec.n_grains       = n;
  spec.distribution   = SizeDistribution::bidisperse;
  spec.diameter_ratio = 1.4;
  spec.deposition_gap = 0.02;
  spec.seed           = 11;
  const DiskSample sample = deposit(spec);
  Scene s;
  s.materials = MaterialTable({Material{1000., mu}}, FrictionRule::geometric, 0.);
  for (unsigned i = 0; i < n; ++i)
    s.add_grain(i, sample.centres[i], sample.radii[i], 0);
  double m = 0.;
  for (double r : sample.radii)
    m += 1000. * M_PI * r * r;
  add_box_walls(s, sample.width, sample.height, WallMode::force, m / std::sqrt(double(n)));
  s.finalize();
  auto env = [](const char *n, double d) { const char *v = std::getenv(n); return v ? std::atof(v) : d; };
  MoreauJean mj(s, TimeSettings{env("H", 2e-5), env("THETA", 1.), 0.05 * spec.mean_diameter}, NlgsSettings{env("TOL", 1e-4), env("TOLMAX", 1e-3), 3000});
  CompactionSettings cs;
  cs.levels         = levels;
  cs.young_modulus  = 1e7;
  cs.ramp_steps     = ramp;
  cs.hold_window    = hold;
  cs.stress_tol     = stress_tol;
  cs.progress_every = 2000;
  ObservableSettings os;
  os.mean_diameter = spec.mean_diameter;
  CompactionDriver drv(s, mj, cs, os, std::cout);
  auto states = drv.run();
  const auto &t = mj.timings();
  std::printf("mu %.1f: %lu steps, %.2f s (detection %.2f, nlgs %.2f), capped steps %lu\n", mu, mj.steps(), t.total,
              t.detection, t.nlgs, mj.capped_steps());
  return states;
}
} // namespace

TEST(RigidCompaction, FrictionlessAndFrictionalBidisperse)
{
  const auto f0 = compact(0., 500, {1e-4, 1e-3});
  const auto f8 = compact(0.8, 500, {1e-4});
  for (const auto *run : {&f0, &f8})
    for (const StableState &st : *run)
      {
        const StateObservables &o = st.obs;
        std::printf("P/E %.1e: phi %.4f bulk %.4f Z %.3f Z* %.3f Z*bulk %.3f rattlers %.3f P_sigma/P %.5f "
                    "eq1 %.3f sliding %.3f pen/d %.2e cone %.1e\n",
                    st.P_over_E, o.phi, o.phi_bulk, o.Z, o.Z_star, o.Z_star_bulk, o.rattler_fraction,
                    o.P_sigma / st.P, o.eq1_ratio, o.sliding_fraction, o.max_penetration / 1e-3, o.max_cone_excess);
        EXPECT_TRUE(st.stable);
        EXPECT_NEAR(o.P_sigma / st.P, 1., 0.01);
        EXPECT_LT(o.max_cone_excess, 1e-9);
        // theta = 1: the gap term removes any penetration the solver tolerance leaves within a
        // step, so what remains is the last step's residual: 1e-4 d is 100x the NLGS tolerance
        // on the scale of the per-step closing h * v ~ 1e-6 d .. 1e-4 d seen in these runs.
        EXPECT_LT(o.max_penetration, 1e-4 * 1e-3);
      }
  const StateObservables &a = f0.front().obs, &b = f8.front().obs;
  EXPECT_GT(a.phi_bulk, 0.82);
  EXPECT_LT(a.phi_bulk, 0.86);
  EXPECT_NEAR(a.Z_star_bulk, 4., 0.3);
  EXPECT_LT(b.phi_bulk, a.phi_bulk);
  EXPECT_LT(std::abs(b.Z_star_bulk - 3.), std::abs(a.Z_star_bulk - 3.));
}

namespace
{
/// 150 frictionless bidisperse disks in a box of four force-driven walls, compacted to P/E = 1e-4.
struct Packing150
{
  SampleSpec         spec;
  Scene              s;
  std::unique_ptr<MoreauJean> mj;
  ObservableSettings os;
  CompactionSettings cs;
  StableState        state;
  Packing150()
  {
    spec.n_grains = 150, spec.distribution = SizeDistribution::bidisperse, spec.diameter_ratio = 1.4;
    spec.deposition_gap = 0.02, spec.seed = 11;
    const DiskSample sample = deposit(spec);
    s.materials = MaterialTable({Material{1000., 0.}}, FrictionRule::geometric, 0.);
    double m = 0.;
    for (unsigned i = 0; i < spec.n_grains; ++i)
      s.add_grain(i, sample.centres[i], sample.radii[i], 0), m += 1000. * M_PI * sample.radii[i] * sample.radii[i];
    add_box_walls(s, sample.width, sample.height, WallMode::force, m / std::sqrt(double(spec.n_grains)));
    s.finalize();
    mj = std::make_unique<MoreauJean>(s, TimeSettings{2e-5, 1., 0.05 * spec.mean_diameter}, NlgsSettings{1e-4, 1e-3, 3000});
    cs.levels = {1e-4}, cs.young_modulus = 1e7, cs.ramp_steps = 500, cs.hold_window = 500, cs.kinetic_tol = 1e-5;
    os.mean_diameter = spec.mean_diameter;
    CompactionDriver drv(s, *mj, cs, os, std::cout);
    state = drv.run().back();
  }
  StateObservables measure()
  {
    CompactionDriver drv(s, *mj, cs, os, std::cout);
    Vec2             lo, hi;
    drv.box(lo, hi);
    return measure_state(s, mj->contacts(), mj->node_contacts(), mj->last_step_size(), lo, hi, state.P, os);
  }
};
} // namespace

TEST(RigidCompaction, RattlersAndDriftKineticEnergy)
{
  // The kinetic energies a NOT STABLE level's reason splits out, against 1/2 m v^2 by hand at a
  // stable frictionless state (150 disks, P/E = 1e-4) with every grain at rest but two:
  //   - StateObservables::rattler_translational_kinetic_energy: one rattler moving at v_r and one
  //     network grain at v_n give exactly 1/2 m_r |v_r|^2;
  //   - the centre-of-mass frame ('Kinetic energy frame'): every grain at one velocity V gives
  //     V as the centre-of-mass velocity and no relative energy; one grain k faster by dv gives
  //     1/2 m_k |dv|^2 (1 - m_k / M).
  Packing150 p;
  ASSERT_TRUE(p.state.stable);
  ASSERT_GT(p.state.obs.rattler_fraction, 0.) << "the test needs a rattler";
  Scene &s = p.s;
  for (Vec3 &v : s.v)
    v.setZero();
  int rattler = -1, network = -1; // the observables' rattlers: found by moving each grain in turn
  for (unsigned i = 0; i < s.n_grains() && (rattler < 0 || network < 0); ++i)
    {
      s.v[i] = Vec3(0.3, -0.4, 2.);
      if (p.measure().rattler_translational_kinetic_energy > 0.)
        rattler = rattler < 0 ? int(i) : rattler;
      else
        network = network < 0 ? int(i) : network;
      s.v[i].setZero();
    }
  ASSERT_GE(rattler, 0);
  ASSERT_GE(network, 0);
  s.v[rattler] = Vec3(0.3, -0.4, 2.), s.v[network] = Vec3(-0.1, 0.2, 1.);
  const double mr = s.mass[rattler], mn = s.mass[network], M = s.total_grain_mass();
  EXPECT_NEAR(p.measure().rattler_translational_kinetic_energy, 0.5 * mr * 0.25, 1e-14 * mr) << "0.3^2 + 0.4^2 = 0.25";
  EXPECT_NEAR(s.translational_kinetic_energy(), 0.5 * mr * 0.25 + 0.5 * mn * 0.05, 1e-14 * (mr + mn));

  for (unsigned i = 0; i < s.n_grains(); ++i)
    s.v[i] = Vec3(0.05, -0.02, 0.);
  EXPECT_NEAR((s.centre_of_mass_velocity() - Vec2(0.05, -0.02)).norm(), 0., 1e-15);
  EXPECT_NEAR(s.relative_translational_kinetic_energy(), 0., 1e-15 * s.translational_kinetic_energy());
  s.v[network] += Vec3(0.3, 0.4, 0.);
  EXPECT_NEAR(s.relative_translational_kinetic_energy(), 0.5 * mn * 0.25 * (1. - mn / M), 1e-12 * mn);
  std::printf("rattler fraction %.3f: grain %d a rattler, grain %d in the network\n", p.state.obs.rattler_fraction, rattler,
              network);
}

TEST(RigidCompaction, DriftingSampleIsStaticInItsOwnFrame)
{
  // Four force-driven walls hold the sample nowhere: a stable packing given one velocity along
  // x, grains and side walls alike, drifts so for ever (nothing acts on the total momentum; the
  // frictionless top and bottom walls let it slide). Held at the same pressure its kinetic
  // energy stays 1/2 M V^2 = 1.0e-3 P V, 100 times the Kinetic energy tolerance: in the box
  // frame the level runs to its step cap NOT STABLE, the reason naming the drift; in the
  // centre-of-mass frame it is stable at the first check, at the packing fraction it had.
  double phi[2] = {0., 0.};
  for (const bool com : {false, true})
    {
      Packing150 p;
      ASSERT_TRUE(p.state.stable);
      const Vec2 V(0.05, 0.);
      for (unsigned i = 0; i < p.s.n_grains(); ++i)
        p.s.v[i] = Vec3(V.x(), V.y(), 0.);
      for (unsigned w = 0; w < p.s.walls.size(); ++w)
        if (std::abs(p.s.walls[w].normal.x()) > 0.5)
          p.s.v[p.s.wall_body(w)].head<2>() = V;
      CompactionSettings hold = p.cs;
      hold.initial_pressure_fraction = 1., hold.ramp_steps = 100, hold.max_level_steps = 2100;
      hold.kinetic_centre_of_mass_frame = com;
      std::ostringstream log;
      CompactionDriver   drv(p.s, *p.mj, hold, p.os, log);
      const StableState  st = drv.run().back();
      std::printf("%s frame: %s after %lu steps, phi %.5f (before %.5f)%s%s\n", com ? "centre-of-mass" : "box",
                  st.stable ? "stable" : "NOT STABLE", st.level_steps, st.obs.phi, p.state.obs.phi, st.stable ? "" : ": ",
                  st.reason.c_str());
      EXPECT_EQ(st.stable, com);
      if (!com)
        EXPECT_NE(st.reason.find("centre-of-mass motion 100 %"), std::string::npos) << st.reason;
      else
        EXPECT_EQ(st.level_steps, 600u) << "the first check: ramp 100 + hold 500";
      EXPECT_NEAR(st.obs.phi, p.state.obs.phi, 1e-4);
      phi[com] = st.obs.phi;
    }
  EXPECT_NEAR(phi[0], phi[1], 1e-4);
}

TEST(RigidCompaction, StressBalanceCriterion)
{
  // With `Stress balance tolerance`, a state is stable only once the Love-Weber pressure of
  // the contact forces matches the walls' within it. A fast ramp (20 steps) and a short hold
  // window (20 steps) let phi alone pass states that are still relaxing; the criterion must
  // hold them back.
  const double tol = 2e-3;
  double       worst_without = 0.;
  for (const double stress_tol : {0., tol})
    {
      const auto states = compact(0.4, 150, {1e-4, 1e-3, 1e-2}, stress_tol, 20, 20);
      for (const StableState &st : states)
        {
          const double off = std::abs(st.obs.P_sigma / st.P - 1.);
          std::printf("stress tolerance %g: P/E %g, |P_sigma/P - 1| = %.2e after %lu steps of the level\n", stress_tol,
                      st.P_over_E, off, st.level_steps);
          if (stress_tol > 0.)
            {
              EXPECT_TRUE(st.stable);
              EXPECT_LE(off, tol) << st.P_over_E;
            }
          else
            worst_without = std::max(worst_without, off);
        }
    }
  // The case is one where phi alone is not enough (measured: 1.6e-2 at the first level).
  EXPECT_GT(worst_without, tol);
}
