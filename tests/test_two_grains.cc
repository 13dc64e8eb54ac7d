// Two deformable grains side by side, squeezed between two velocity-driven walls
// (frictionless, nu = 0.4999), node-to-segment contact in both directions; fixed top and
// bottom walls touch both grains so that the two-grain chain cannot buckle sideways. References:
//  * statics: at rest, the force the left wall takes, the force between the grains and the
//    force on the right wall are equal (a chain of two bodies), within 1 %;
//  * the contact law: no node of one grain inside the other beyond 1e-3 d, no inverted
//    element, the area of each grain kept within 0.1 % (incompressible).
#include <softgrains/drivers/compaction_driver.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace softgrains;

namespace
{
const double R = 0.5e-3, E = 1e7, h = 1e-5;

/// The two grains between the four walls; their facets face the walls and each other, so the
/// boundary nodes of the two grains face each other in pairs (mirror images); grain 1 is
/// turned further by `offset` of a facet.
void build_pair(Scene &s, double offset = 0.)
{
  s.materials = MaterialTable({Material{1000., 0.}}, FrictionRule::geometric, 0.);
  const auto t = MeshTemplate::load(std::string(SOFTGRAINS_SOURCE_DIR) + "/meshes/disk_q192.msh");
  const double turn = M_PI / t->boundary.size(); // facets face the walls and each other
  s.deformable.emplace_back(t, 0, Vec2(R, R), R, 0, NeoHookean::from_young_poisson(E, 0.4999), 1000.,
                            choose_factorisation(t->n_dofs()), turn);
  s.deformable.emplace_back(t, 1, Vec2(3. * R + 1e-6, R), R, 0, NeoHookean::from_young_poisson(E, 0.4999), 1000.,
                            choose_factorisation(t->n_dofs()), turn + offset * 2. * turn);
  add_box_walls(s, 4. * R + 1e-6, 2. * R, WallMode::velocity, 0.); // top and bottom walls keep the chain straight
  s.finalize();
}
} // namespace

TEST(TwoGrains, NodeToSegmentForceChain)
{
  Scene s;
  build_pair(s);
  MoreauJean mj(s, TimeSettings{h, 1., 0.02 * R}, NlgsSettings{1e-7, 1e-6, 5000}, NewtonSettings{1e-8, 30, 8});
  // Left (wall 3) and right (wall 1) walls move in by 2 % of the diameter each, then hold.
  s.walls[1].speed = s.walls[3].speed = 0.02 * 2 * R / (100 * h);
  for (int k = 0; k < 100; ++k)
    mj.step();
  s.walls[1].speed = s.walls[3].speed = 0.;
  for (int k = 0; k < 300; ++k)
    mj.step();
  double f_left = 0., f_right = 0., f_between = 0.;
  const double hh = mj.last_step_size();
  for (const NodeContact &c : mj.node_contacts())
    {
      const Vec2 f = (c.rn * c.n + c.rt * c.t) / hh; // on grain c.ga
      if (c.target == NodeContact::Target::segment)
        f_between += (c.ga == 0 ? -f.x() : f.x()) * 0.5; // each direction counts half of the pair
      else if (c.b == s.wall_body(3))
        f_left += f.x();
      else if (c.b == s.wall_body(1))
        f_right -= f.x();
    }
  // Two-sided node-to-segment: each grain's nodes push on the other; the pair force is the sum
  // over both directions on one grain, which is what f_between (halves of the two
  // directions, signed on grain 1 pushing right) accumulates twice.
  f_between *= 2.;
  std::printf("forces per unit thickness: left wall %.6e, between grains %.6e, right wall %.6e N/m; cuts %lu\n", f_left,
              f_between, f_right, mj.step_cuts());
  EXPECT_GT(f_left, 0.);
  EXPECT_NEAR(f_right / f_left, 1., 0.01);
  EXPECT_NEAR(f_between / f_left, 1., 0.01);
  // Penetration of nodes into the other grain: signed distance of every boundary node of one
  // grain to the other's polygon (negative = inside), via the detection itself.
  double worst = 0.;
  for (const NodeContact &c : mj.node_contacts())
    if (c.target == NodeContact::Target::segment)
      {
        const DeformableGrain &A = s.deformable[c.ga], &B = s.deformable[c.b];
        const Vec2 q0 = B.position(c.node0), q1 = B.position(c.node1);
        const Vec2 e  = (q1 - q0).normalized();
        worst = std::min(worst, (A.position(c.node) - q0).dot(Vec2(e.y(), -e.x())));
      }
  EXPECT_GT(worst, -1e-3 * 2 * R);
  for (const DeformableGrain &g : s.deformable)
    {
      const auto ev = g.state();
      EXPECT_FALSE(ev.inverted);
      EXPECT_GT(ev.J_min, 0.);
      EXPECT_LT(std::abs(ev.area / (M_PI * R * R) - 1.), 1e-3);
    }
}

// Grain 1 turned by 6 % of a facet: each boundary node of one grain faces a node of the other
// at an offset of about 0.06 of a segment, so the two directions of node-to-segment give pairs
// of nearly identical rows (docs/design.md, "Mutual node-to-segment pairs"). Gauss-Seidel finds
// the split between them only slowly; link_mutual_pairs and the 2x2 solve of each pair in the
// NLGS take that work away. Measured when written: 9274 sweeps with the pairs separate, 3239
// with the pairs solved together, the right wall's force 86.27210 and 86.27242 N/m
// (86.27164 both with a maximum norm of 1e-8).
TEST(TwoGrains, MutualPairsSolvedTogether)
{
  struct Run
  {
    unsigned      most_pairs = 0;
    unsigned long sweeps = 0, capped = 0;
    double        f_right = 0.;
  };
  auto run = [](bool mutual_pairs) {
    Scene s;
    build_pair(s, 0.06);
    NlgsSettings nlgs{1e-7, 1e-6, 50000};
    nlgs.mutual_pairs = mutual_pairs;
    MoreauJean mj(s, TimeSettings{h, 1., 0.02 * R}, nlgs, NewtonSettings{1e-8, 30, 8});
    s.walls[1].speed = s.walls[3].speed = 0.02 * 2 * R / (100 * h);
    Run r;
    for (int k = 0; k < 200; ++k)
      {
        if (k == 100)
          s.walls[1].speed = s.walls[3].speed = 0.;
        mj.step();
        unsigned pairs = 0;
        for (const NodeContact &c : mj.node_contacts())
          pairs += (c.mate != 0);
        r.most_pairs = std::max(r.most_pairs, pairs / 2);
      }
    r.sweeps = mj.total_sweeps(), r.capped = mj.capped_steps();
    for (const NodeContact &c : mj.node_contacts())
      if (c.target == NodeContact::Target::rigid && c.b == s.wall_body(1))
        r.f_right -= (c.rn * c.n.x() + c.rt * c.t.x()) / mj.last_step_size();
    // Pairs are linked both ways, between a segment contact of A on B and one of B on A.
    const auto &nc = mj.node_contacts();
    for (std::size_t i = 0; i < nc.size(); ++i)
      if (nc[i].mate != 0)
        {
          const NodeContact &m = nc[nc[i].mate - 1];
          EXPECT_EQ(m.mate, i + 1);
          EXPECT_EQ(m.ga, nc[i].b);
          EXPECT_EQ(m.b, nc[i].ga);
        }
    std::printf("pairs %s: mutual pairs (most in a step) %u, NLGS sweeps %lu, capped steps %lu, right wall %.6e N/m\n",
                mutual_pairs ? "linked" : "separate", r.most_pairs, r.sweeps, r.capped, r.f_right);
    return r;
  };
  const Run separate = run(false), linked = run(true);
  EXPECT_GE(linked.most_pairs, 2u);
  EXPECT_EQ(linked.capped, 0u);
  EXPECT_LT(linked.sweeps, separate.sweeps / 2);
  // The same statics to well below the NLGS tolerances' effect (1e-6 max norm).
  EXPECT_NEAR(linked.f_right / separate.f_right, 1., 1e-5);
}
