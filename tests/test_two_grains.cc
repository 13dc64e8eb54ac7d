// Two deformable grains side by side, squeezed between two velocity-driven walls
// (frictionless, nu = 0.4999), node-to-segment contact in both directions; fixed top and
// bottom walls touch both grains so that the two-grain chain cannot buckle sideways. References:
//  * statics: at rest, the force the left wall takes, the force between the grains and the
//    force on the right wall are equal (a chain of two bodies), within 1 %;
//  * the contact law: no node of one grain inside the other beyond 1e-3 d, no inverted
//    element, the area of each grain kept within 0.1 % (incompressible).
#include <softgrains/drivers/compaction_driver.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace softgrains;

TEST(TwoGrains, NodeToSegmentForceChain)
{
  const double R = 0.5e-3, E = 1e7, h = 1e-5;
  Scene        s;
  s.materials = MaterialTable({Material{1000., 0.}}, FrictionRule::geometric, 0.);
  const auto t = MeshTemplate::load(std::string(SOFTGRAINS_SOURCE_DIR) + "/meshes/disk_q192.msh");
  const double turn = M_PI / t->boundary.size(); // facets face the walls and each other
  s.deformable.emplace_back(t, 0, Vec2(R, R), R, 0, NeoHookean::from_young_poisson(E, 0.4999), 1000.,
                            choose_factorisation(t->n_dofs()), turn);
  s.deformable.emplace_back(t, 1, Vec2(3. * R + 1e-6, R), R, 0, NeoHookean::from_young_poisson(E, 0.4999), 1000.,
                            choose_factorisation(t->n_dofs()), turn);
  add_box_walls(s, 4. * R + 1e-6, 2. * R, WallMode::velocity, 0.); // top and bottom walls keep the chain straight
  s.finalize();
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
