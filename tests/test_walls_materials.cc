// Walls and materials against analytic references:
//  * a velocity-driven wall pushing a disk on a frictionless floor: once in contact the disk
//    moves at the wall speed (inelastic contact, prescribed kinematics);
//  * a force-driven wall of mass M under force F pushing a disk of mass m (no gravity): the
//    pair accelerates at F / (M + m) (Newton's second law on the pair);
//  * friction mixing rules: geometric sqrt(mu_A mu_B), arithmetic (mu_A + mu_B)/2, table
//    entries override; symmetric.
// Tolerances: round-off (1e-9 relative) once the contact is established.
#include <softgrains/nscd/moreau_jean.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace softgrains;

namespace
{
Scene disk_and_wall(WallMode mode)
{
  Scene s;
  s.materials = MaterialTable({Material{1000., 0.}}, FrictionRule::geometric, 0.);
  s.add_grain(0, Vec2(5e-3, 1e-3), 1e-3, 0);
  Wall pusher;
  pusher.normal = Vec2(1., 0.);
  pusher.mode   = mode;
  pusher.speed  = 0.2;
  pusher.mass   = 0.01;
  pusher.force  = 0.05;
  s.add_wall(pusher, Vec2(3.9e-3, 0.));
  s.finalize();
  return s;
}
} // namespace

TEST(Walls, VelocityDrivenWallPushesAtItsSpeed)
{
  Scene      s = disk_and_wall(WallMode::velocity);
  MoreauJean mj(s, TimeSettings{1e-4, 1., 1e-4}, NlgsSettings{1e-12, 1e-12, 50});
  for (int k = 0; k < 100; ++k)
    mj.step();
  EXPECT_NEAR(s.v[0].x(), 0.2, 1e-9);
  EXPECT_NEAR(s.position(0).x() - s.position(1).x(), 1e-3, 1e-9) << "in contact, no penetration";
}

TEST(Walls, ForceDrivenWallAcceleratesWithThePair)
{
  Scene      s = disk_and_wall(WallMode::force);
  MoreauJean mj(s, TimeSettings{1e-4, 1., 1e-4}, NlgsSettings{1e-12, 1e-12, 50});
  for (int k = 0; k < 200; ++k)
    mj.step();
  const double v0 = s.v[0].x();
  for (int k = 0; k < 100; ++k)
    mj.step();
  const double a = (s.v[0].x() - v0) / (100 * 1e-4);
  EXPECT_NEAR(a / (0.05 / (0.01 + s.mass[0])), 1., 1e-9);
}

TEST(Materials, MixingRulesAndTable)
{
  const std::vector<Material> m = {Material{1000., 0.2}, Material{1000., 0.8}};
  const MaterialTable         g(m, FrictionRule::geometric, 0.1), a(m, FrictionRule::arithmetic, 0.);
  EXPECT_DOUBLE_EQ(g.mu(0, 1), std::sqrt(0.2 * 0.8));
  EXPECT_DOUBLE_EQ(g.mu(1, 0), g.mu(0, 1));
  EXPECT_DOUBLE_EQ(a.mu(0, 1), 0.5);
  EXPECT_DOUBLE_EQ(a.mu(1, 1), 0.8);
  EXPECT_DOUBLE_EQ(g.wall_mu(), 0.1);
  MaterialTable t(m, FrictionRule::table, 0.);
  t.set_pair(1, 0, 0.33);
  EXPECT_DOUBLE_EQ(t.mu(0, 1), 0.33);
  EXPECT_TRUE(t.any_friction());
  EXPECT_FALSE(MaterialTable({Material{1., 0.}}, FrictionRule::geometric, 0.).any_friction());
}
