// The contact solver and the detection around it (issue #20), against independent references:
//  * over-relaxation does not move the solution: a frictionless and a frictional column of
//    disks under gravity carry the weight above each contact (statics), to the solver
//    tolerance, for omega = 0.7, 1 and 1.5;
//  * a capped solve is reported, never silent: with a sweep cap far below what the problem
//    needs, the report says not converged and the stepper counts the step;
//  * a SIGINT/SIGTERM during a solve lets a short step finish (the driver answers the signal
//    after it) and drops a step still solving interrupt_grace_seconds later (the reference: the
//    wall clock; core/interrupt.h);
//  * the adaptive alert distance: at a step long enough that bodies close by far more than the
//    alert distance, the fixed distance misses contacts (found penetrating when first detected,
//    the reference: geometry) and the adaptive one misses none and keeps penetrations at the
//    solver's round-off level (theta = 1 leaves none by construction);
//  * the coloured ordering's result does not depend on the thread count: one and two threads
//    give the same stable state bit for bit (the sums of the convergence norms go by fixed
//    chunks);
//  * the Newton correction (nlgs-newton) does not move the solution either (the frictionless
//    column's statics), and it does what it is for: the 1000-disk jamming below reaches the same
//    kind of state (phi_J, Z* = 4) with several times fewer NLGS sweeps per step than NLGS
//    alone (measured 44 against 554 at h = 2e-4 s, docs/performance.md; the test asks for 3x,
//    so only corrections that do nothing or are all rejected fail it);
//  * the subdomain ordering (Ordering = subdomains, the contact solve MPI splits between the
//    processes) reaches the same jammed state as the detection ordering (below), its result
//    does not depend on the thread count (its parts swept side by side), and its partition of
//    the contact graph is right (a lattice whose cuts are known);
//  * 2D jamming of 1000 frictionless bidisperse disks (50:50, ratio 1.4) at a long step:
//    bulk phi_J = 0.84 +- 0.005 (O'Hern et al. PRE 68, 011306 (2003): 0.842 for large N) and
//    isostatic bulk Z* = 4 within 0.05 (Henkes et al. arXiv 0907.3451). The 0.05 is what the
//    measurement shows at this protocol (3.96-4.00 over three seeds, docs/accuracy_vs_cost.md,
//    "Rigid compaction: time step"); the long step is what makes this test cheap.
#include <softgrains/core/interrupt.h>
#include <softgrains/drivers/compaction_driver.h>
#include <softgrains/nscd/moreau_jean.h>

#include "column_scene.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <omp.h>

using namespace softgrains;

namespace
{
/// n disks stacked under gravity on a floor between two frictionless side walls, brought to
/// rest; returns the largest |f / supported weight - 1| over the floor and the pairs, and the
/// largest side-wall and tangential force over the disk weight (test_rigid_column's statics).
struct ColumnErrors
{
  double normal = 0., side = 0., tangential = 0.;
  unsigned seen = 0;
};
ColumnErrors column(double mu, double omega, unsigned n = 8, bool newton = false)
{
  const double R = 1e-3, g = 9.81, gap = 1e-5;
  Scene        s = column_scene(n, R, g, gap, mu);
  NlgsSettings ns{1e-10, 1e-10, 20000};
  ns.relaxation  = omega;
  ns.newton      = newton;
  const double h = 1e-4;
  MoreauJean   mj(s, TimeSettings{h, 1., 0.1 * R}, ns);
  for (int k = 0; k < 1000; ++k)
    mj.step();
  EXPECT_EQ(mj.capped_steps(), 0u);
  const double mg = s.mass[0] * g;
  ColumnErrors e;
  for (const Contact &c : mj.contacts())
    {
      const double f = c.rn / h;
      e.tangential   = std::max(e.tangential, std::abs(c.rt / h) / mg);
      if (c.b == s.wall_body(0))
        e.normal = std::max(e.normal, std::abs(f / (n * mg) - 1.)), ++e.seen;
      else if (s.is_wall(c.b))
        e.side = std::max(e.side, f / mg);
      else
        e.normal = std::max(e.normal, std::abs(f / ((n - 1 - std::min(c.a, c.b)) * mg) - 1.)), ++e.seen;
    }
  return e;
}

/// Bidisperse disks compacted at P/E = 1e-4 with the step h; ramp and hold window of 0.01 s.
struct Compacted
{
  StableState          state;
  DetectionDiagnostics detection;
  double               sweeps_per_step = 0.;
};
Compacted compact(unsigned n, double h, bool adaptive, unsigned seed, bool coloured = false, bool newton = false,
                  unsigned subdomains = 0)
{
  SampleSpec spec;
  spec.n_grains       = n;
  spec.distribution   = SizeDistribution::bidisperse;
  spec.diameter_ratio = 1.4;
  spec.seed           = seed;
  const DiskSample sample = deposit(spec);
  Scene            s;
  s.materials = MaterialTable({Material{1000., 0.}}, FrictionRule::geometric, 0.);
  double m    = 0.;
  for (unsigned i = 0; i < n; ++i)
    s.add_grain(i, sample.centres[i], sample.radii[i], 0), m += 1000. * M_PI * sample.radii[i] * sample.radii[i];
  add_box_walls(s, sample.width, sample.height, WallMode::force, m / std::sqrt(double(n)));
  s.finalize();
  TimeSettings ts{h, 1., 0.05 * spec.mean_diameter};
  ts.adaptive_alert = adaptive;
  NlgsSettings ns{1e-4, 1e-3, 3000};
  ns.coloured = coloured;
  ns.newton   = newton;
  ns.subdomains = subdomains;
  MoreauJean         mj(s, ts, ns);
  CompactionSettings cs;
  cs.levels         = {1e-4};
  cs.young_modulus  = 1e7;
  cs.ramp_steps     = unsigned(std::lround(0.01 / h));
  cs.hold_window    = cs.ramp_steps;
  cs.max_level_steps = 200 * cs.hold_window;
  cs.progress_every = 0;
  ObservableSettings os;
  os.mean_diameter = spec.mean_diameter;
  CompactionDriver drv(s, mj, cs, os, std::cout);
  const auto       st = drv.run();
  const auto      &d  = mj.detection_diagnostics();
  std::printf("N %u h %.1e adaptive %d newton %d subdomains %u: %.1f sweeps/step, %lu steps, phi_bulk %.5f, Z*_bulk %.3f, max penetration %.2e d, missed %lu "
              "(deepest %.2e d), widened %lu steps (to %.2f d)\n",
              n, h, int(adaptive), int(newton), subdomains, double(mj.total_sweeps()) / mj.steps(), mj.steps(), st.back().obs.phi_bulk, st.back().obs.Z_star_bulk,
              st.back().obs.max_penetration / spec.mean_diameter, d.missed_contacts, d.max_missed_depth / spec.mean_diameter,
              d.steps_widened, d.max_alert / spec.mean_diameter);
  return {st.back(), d, double(mj.total_sweeps()) / mj.steps()};
}
} // namespace

TEST(ContactSolver, RelaxationKeepsTheStaticForces)
{
  for (const double mu : {0., 0.5})
    for (const double omega : {0.7, 1., 1.5})
      {
        const ColumnErrors e = column(mu, omega);
        std::printf("column mu %.1f omega %.1f: normal %.2e, side wall %.2e, tangential %.2e (relative)\n", mu, omega,
                    e.normal, e.side, e.tangential);
        EXPECT_EQ(e.seen, 8u);
        EXPECT_LT(e.normal, 1e-8) << "mu " << mu << " omega " << omega;
        EXPECT_LT(e.side, 1e-8);
        EXPECT_LT(e.tangential, 1e-8);
      }
}

TEST(ContactSolver, CappedSolveIsReported)
{
  SampleSpec spec;
  spec.n_grains = 200;
  const DiskSample sample = deposit(spec);
  Scene            s;
  s.materials = MaterialTable({Material{1000., 0.4}}, FrictionRule::geometric, 0.);
  s.gravity   = Vec2(0., -9.81);
  for (unsigned i = 0; i < spec.n_grains; ++i)
    s.add_grain(i, sample.centres[i], sample.radii[i], 0);
  add_box_walls(s, sample.width, sample.height, WallMode::fixed, 1.);
  s.finalize();
  MoreauJean   mj(s, TimeSettings{1e-4, 1., 0.05e-3}, NlgsSettings{1e-12, 1e-12, 3});
  SolverReport last;
  for (int k = 0; k < 300; ++k)
    last = mj.step();
  EXPECT_FALSE(last.converged);
  EXPECT_EQ(last.sweeps, 3u);
  EXPECT_GT(last.quad_norm, 1e-12);
  EXPECT_GT(mj.capped_steps(), 100u);
}

TEST(ContactSolver, AdaptiveAlertMissesNoContact)
{
  // h = 4e-4 s is 0.4 d sqrt(rho / P): walls and grains close by up to ~0.9 d per step in the
  // collapse of the deposit, 18 times the 0.05 d alert distance.
  const Compacted fixed = compact(300, 4e-4, false, 3), adaptive = compact(300, 4e-4, true, 3);
  EXPECT_GT(fixed.detection.missed_contacts, 0u) << "the hazard the adaptive distance removes";
  EXPECT_EQ(adaptive.detection.missed_contacts, 0u);
  EXPECT_GT(adaptive.detection.steps_widened, 0u);
  EXPECT_TRUE(adaptive.state.stable);
  EXPECT_LT(adaptive.state.obs.max_penetration, 1e-3 * 1e-3);
}

TEST(ContactSolver, NewtonCorrectionKeepsTheStaticForces)
{
  const ColumnErrors e = column(0., 1., 8, true);
  std::printf("nlgs-newton column: worst relative error %.2e, side walls %.2e\n", e.normal, e.side);
  EXPECT_EQ(e.seen, 8u);
  EXPECT_LT(e.normal, 1e-8);
  EXPECT_LT(e.side, 1e-8);
}

TEST(ContactSolver, FrictionlessJammingIsIsostatic)
{
  const Compacted plain  = compact(1000, 4e-4, true, 11);
  const Compacted newton = compact(1000, 4e-4, true, 11, false, true);
  // The subdomain ordering (8 parts of the contact graph, interiors then the interface, as an
  // MPI run sweeps them): another order of the same Gauss-Seidel, the same kind of state.
  const Compacted parts = compact(1000, 4e-4, true, 11, false, false, 8);
  for (const Compacted *c : {&plain, &newton, &parts})
    {
      EXPECT_TRUE(c->state.stable);
      EXPECT_EQ(c->detection.missed_contacts, 0u);
      EXPECT_GE(c->state.obs.phi_bulk, 0.835);
      EXPECT_LE(c->state.obs.phi_bulk, 0.845);
      EXPECT_NEAR(c->state.obs.Z_star_bulk, 4., 0.05);
    }
  EXPECT_LT(3. * newton.sweeps_per_step, plain.sweeps_per_step) << "the Newton correction cuts the sweeps";
}

/// The same compaction on one thread and on two gives the same stable state bit for bit.
static void expect_thread_independent(bool coloured, unsigned subdomains)
{
  omp_set_num_threads(1);
  const Compacted one = compact(600, 4e-4, true, 5, coloured, false, subdomains);
  omp_set_num_threads(2);
  const Compacted two = compact(600, 4e-4, true, 5, coloured, false, subdomains);
  omp_set_num_threads(1);
  EXPECT_EQ(one.state.step, two.state.step);
  EXPECT_EQ(one.state.obs.phi, two.state.obs.phi);
  EXPECT_EQ(one.state.obs.Z_star, two.state.obs.Z_star);
  EXPECT_EQ(one.state.obs.P_sigma, two.state.obs.P_sigma);
  EXPECT_EQ(one.state.nlgs.sweeps, two.state.nlgs.sweeps);
  EXPECT_TRUE(one.state.stable);
}

TEST(ContactSolver, ColouredOrderingIndependentOfThreads) { expect_thread_independent(true, 0); }

// The subdomain ordering with threads: this process's parts are swept side by side, and the
// result is the one-thread result bit for bit (the norms are merged in part order), as it is at
// any MPI process count (tests/check_mpi.py).
TEST(ContactSolver, SubdomainOrderingIndependentOfThreads) { expect_thread_independent(false, 4); }

TEST(ContactSolver, SignalDropsAStepThatKeepsSolving)
{
  SampleSpec spec;
  spec.n_grains = 200;
  const DiskSample sample = deposit(spec);
  auto scene = [&] {
    Scene s;
    s.materials = MaterialTable({Material{1000., 0.4}}, FrictionRule::geometric, 0.);
    s.gravity   = Vec2(0., -9.81);
    for (unsigned i = 0; i < spec.n_grains; ++i)
      s.add_grain(i, sample.centres[i], sample.radii[i], 0);
    add_box_walls(s, sample.width, sample.height, WallMode::fixed, 1.);
    s.finalize();
    return s;
  };
  // Settled for 300 steps (contacts carry the weight), then a short solve with the flag raised
  // returns as usual.
  Scene      a = scene();
  MoreauJean mj(a, TimeSettings{1e-4, 1., 0.05e-3}, NlgsSettings{1e-4, 1e-3, 100});
  for (int k = 0; k < 300; ++k)
    mj.step();
  ASSERT_GT(mj.contacts().size(), 100u);
  set_interrupt_requested(true);
  EXPECT_NO_THROW(mj.step());
  const unsigned long steps = mj.steps();
  // A tolerance no sweep can meet (< 0) and no cap: only the signal ends the solve.
  mj.set_contact_solver(std::make_shared<NlgsSolver>(NlgsSettings{-1., -1., 2000000000u}));
  MoreauJean &endless = mj;
  const auto t0 = std::chrono::steady_clock::now();
  try
    {
      endless.step();
      ADD_FAILURE() << "the endless solve returned";
    }
  catch (const Interrupted &e)
    {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf("dropped after %.2f s: %s\n", s, e.what());
      EXPECT_GE(s, interrupt_grace_seconds);
      EXPECT_LT(s, interrupt_grace_seconds + 3.);
      EXPECT_NE(std::string(e.what()).find("still running 5 s after the signal"), std::string::npos);
      EXPECT_EQ(endless.steps(), steps) << "the dropped step is not counted";
    }
  set_interrupt_requested(false);
}

// The split of a contact problem between MPI processes (contact_partition.h), checked on a
// graph whose best cut is known: a 24 x 24 square lattice of bodies with a contact between each
// pair of neighbours and a floor of imposed velocity under the bottom row. Every contact goes to
// exactly one list; an interior contact's bodies are in its part, an interface contact's in two
// parts; the floor (no contact moves it) is no vertex, so its contacts are never on the
// interface but in the passive list of their disk's part (swept after the part's others, so
// that threads on different parts never write to the floor); the boundary bodies are exactly
// those an interface contact touches. A balanced
// bisection of the lattice cuts at least 24 of its 1104 edges, a split into p strips 24 (p - 1):
// METIS is asked for no more than 4x that, with the parts' interior work within 15 % of each
// other (its recursive bisection balances the vertex weights to 0.1 %; a part's interior share
// differs by its cut).
TEST(ContactSolver, PartitionSplitsTheContactGraphAtItsInterface)
{
  const unsigned n = 24, floor = n * n;
  std::vector<Contact> contacts;
  auto link = [&](unsigned a, unsigned b, bool moved_b) {
    Contact c;
    c.a = a, c.b = b;
    c.gn_a = Vec3(1., 0., 0.);
    c.gn_b = moved_b ? Vec3(-1., 0., 0.) : Vec3::Zero();
    contacts.push_back(c);
  };
  for (unsigned i = 0; i < n; ++i)
    for (unsigned j = 0; j < n; ++j)
      {
        const unsigned b = i * n + j;
        if (j + 1 < n)
          link(b, b + 1, true);
        if (i + 1 < n)
          link(b, b + n, true);
        if (i == 0)
          link(b, floor, false);
      }
  const std::vector<NodeContact>  none;
  const std::vector<ContactBlock> no_blocks;
  EXPECT_EQ(partition_contacts(contacts, none, floor + 1, no_blocks, 1, false).parts, 1u);
  // Too few contacts per process: solved replicated.
  EXPECT_EQ(partition_contacts(contacts, none, floor + 1, no_blocks, contacts.size() / kMinContactsPerPart + 1, false).parts,
            1u);
  for (const unsigned parts : {2u, 3u})
    {
      const ContactPartition P = partition_contacts(contacts, none, floor + 1, no_blocks, parts, false);
      ASSERT_EQ(P.parts, parts);
      std::vector<int> seen(contacts.size(), 0);
      std::size_t      least = contacts.size(), most = 0;
      for (unsigned p = 0; p < parts; ++p)
        {
          for (const std::uint32_t i : P.rigid[p])
            {
              ++seen[i];
              const Contact &c = contacts[i];
              EXPECT_NE(c.b, floor) << "a contact with the passive floor among the part's others";
              EXPECT_EQ(P.body_part[c.a], p);
              EXPECT_EQ(P.body_part[c.b], p);
            }
          for (const std::uint32_t i : P.rigid_passive[p])
            {
              ++seen[i];
              EXPECT_EQ(contacts[i].b, floor);
              EXPECT_EQ(P.body_part[contacts[i].a], p);
            }
          const std::size_t mine = P.rigid[p].size() + P.rigid_passive[p].size();
          least = std::min(least, mine), most = std::max(most, mine);
        }
      std::vector<char> on_interface(floor + 1, 0);
      for (const std::uint32_t i : P.rigid_interface)
        {
          ++seen[i];
          const Contact &c = contacts[i];
          EXPECT_NE(c.b, floor) << "a contact with the passive floor is on the interface";
          EXPECT_NE(P.body_part[c.a], P.body_part[c.b]);
          on_interface[c.a] = on_interface[c.b] = 1;
        }
      for (std::size_t i = 0; i < contacts.size(); ++i)
        EXPECT_EQ(seen[i], 1) << "contact " << i;
      for (unsigned p = 0; p < parts; ++p)
        {
          for (const std::uint32_t b : P.boundary_bodies[p])
            EXPECT_TRUE(on_interface[b] && P.body_part[b] == p && b != floor);
          for (const std::uint32_t b : P.inner_bodies[p])
            EXPECT_TRUE(!on_interface[b] && P.body_part[b] == p && b != floor);
        }
      std::size_t boundary = 0;
      for (unsigned p = 0; p < parts; ++p)
        boundary += P.boundary_bodies[p].size() + P.inner_bodies[p].size();
      EXPECT_EQ(boundary, std::size_t(n * n)) << "every lattice body is in one list of its part";
      const double minimum_cut = double(n * (parts - 1)) / double(contacts.size());
      std::printf("%u parts: interface %.3f of the contacts (strips %.3f), interior %zu to %zu\n", parts,
                  P.interface_fraction(), minimum_cut, least, most);
      EXPECT_LE(P.interface_fraction(), 4. * minimum_cut);
      EXPECT_LE(double(most), 1.15 * double(least));
    }
}

// Deformable grains in an 8 x 32 lattice (node contacts between neighbours), the first eight
// columns of grains with ten times the FE work of the others (finer meshes): with the grains' FE
// work as a second constraint (under MPI a grain's FE work goes to its part's process) both the
// NLGS work and the FE work are balanced between two parts, where the NLGS work alone cuts the
// lattice in two halves with 704 against 128 units of FE work. Given the previous
// partition's labels, the same cut keeps them (no grain changes process for a relabelling).
TEST(ContactSolver, PartitionBalancesTheFiniteElementWorkAndKeepsLabels)
{
  const unsigned            rows = 8, n = 32, G = rows * n;
  std::vector<NodeContact>  nodes;
  std::vector<ContactBlock> blocks(G);
  auto link = [&](unsigned a, unsigned b) {
    NodeContact c;
    c.ga = a, c.b = b, c.target = NodeContact::Target::segment;
    c.row_a = blocks[a].add_row({}), c.row_b = blocks[b].add_row({});
    nodes.push_back(c);
  };
  for (unsigned i = 0; i < rows; ++i)
    for (unsigned j = 0; j < n; ++j)
      {
        if (j + 1 < n)
          link(i * n + j, i * n + j + 1);
        if (i + 1 < rows)
          link(i * n + j, (i + 1) * n + j);
      }
  std::vector<std::uint32_t> fe(G);
  for (unsigned g = 0; g < G; ++g)
    fe[g] = g % n < 8 ? 10 : 1;
  const std::vector<Contact> none;
  auto fe_sums = [&](const ContactPartition &P) {
    std::array<double, 2> sum{0., 0.};
    for (unsigned g = 0; g < G; ++g)
      sum[P.grain_part[g]] += fe[g];
    return sum;
  };
  const ContactPartition alone = partition_contacts(none, nodes, 0, blocks, 2, false);
  const ContactPartition both  = partition_contacts(none, nodes, 0, blocks, 2, false, fe);
  ASSERT_EQ(alone.parts, 2u);
  ASSERT_EQ(both.parts, 2u);
  const auto a = fe_sums(alone), b = fe_sums(both);
  std::printf("FE work per part: NLGS weights alone %.0f / %.0f, with the FE constraint %.0f / %.0f; interface %.3f / %.3f\n",
              a[0], a[1], b[0], b[1], alone.interface_fraction(), both.interface_fraction());
  EXPECT_GT(std::max(a[0], a[1]), 2. * std::min(a[0], a[1])) << "the lattice's halves: no FE balance";
  EXPECT_LE(std::max(b[0], b[1]), 1.1 * std::min(b[0], b[1]));
  std::size_t work[2] = {0, 0};
  for (unsigned q = 0; q < 2; ++q)
    work[q] = both.node[q].size();
  EXPECT_LE(double(std::max(work[0], work[1])), 1.15 * double(std::min(work[0], work[1])));
  EXPECT_LT(both.interface_fraction(), 0.25);

  // The previous partition with its labels swapped: the new one (the same graph, the same cut)
  // takes them over.
  ContactPartition swapped = both;
  for (std::uint32_t &q : swapped.grain_part)
    q = 1 - q;
  const ContactPartition again = partition_contacts(none, nodes, 0, blocks, 2, false, fe, &swapped);
  EXPECT_EQ(again.grain_part, swapped.grain_part);
  const ContactPartition fresh = partition_contacts(none, nodes, 0, blocks, 2, false, fe);
  EXPECT_EQ(fresh.grain_part, both.grain_part) << "METIS is deterministic";
}
