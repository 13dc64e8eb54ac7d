// Two-disk inelastic head-on collision (Moreau–Jean, velocity Signorini, no restitution).
// Reference: momentum conservation and the perfectly inelastic impact law (Moreau 1988):
// after impact m1 v1 + m2 v2 is unchanged and the relative normal velocity is zero.
#include <softgrains/nscd/moreau_jean.h>

#include <gtest/gtest.h>

#include <cstdio>

using namespace softgrains;

namespace
{
Scene two_disks(double mu, double r2, double offset)
{
  Scene s;
  s.materials = MaterialTable({Material{1000., mu}}, FrictionRule::geometric, 0.);
  s.add_grain(0, Vec2(0., 0.), 1e-3, 0);
  s.add_grain(1, Vec2(3.5e-3, offset), r2, 0);
  s.finalize();
  s.v[0] = Vec3(1.0, 0., 0.);
  s.v[1] = Vec3(-0.5, offset > 0. ? 0.1 : 0., offset > 0. ? 3. : 0.);
  return s;
}
} // namespace

TEST(RigidCollision, MomentumConservedAndNormalVelocityZero)
{
  for (double offset : {0., 0.2e-3}) // head-on, then oblique (off-centre)
  for (double mu : {0., 0.5})
    {
      Scene s = two_disks(mu, 1.5e-3, offset);
      const Vec2 p0 = s.mass[0] * s.v[0].head<2>() + s.mass[1] * s.v[1].head<2>();
      MoreauJean mj(s, TimeSettings{1e-5, 0.5, 1e-4}, NlgsSettings{1e-12, 1e-12, 100});
      bool hit = false;
      for (int k = 0; k < 200 && !hit; ++k)
        {
          mj.step();
          for (const Contact &c : mj.contacts())
            if (c.rn > 0.)
              {
                hit = true;
                // Relative normal velocity after impact, at the contact point.
                const double un = c.hn_a.dot(s.v[c.a]) + c.hn_b.dot(s.v[c.b]);
                // The impact is resolved in one step: u_n + g~/(h theta) = 0 with g~ of order
                // h*u, so u_n is at most the gap closing rate (gap here < alert = 1e-4 m).
                EXPECT_NEAR(un, -c.gap_term, 1e-12) << "mu=" << mu;
              }
        }
      ASSERT_TRUE(hit);
      const Vec2 p1 = s.mass[0] * s.v[0].head<2>() + s.mass[1] * s.v[1].head<2>();
      // Momentum: the impulse enters both disks with opposite signs, conserved to round-off.
      EXPECT_NEAR((p1 - p0).norm() / p0.norm(), 0., 1e-13);
      std::printf("collision offset=%g mu=%g: relative momentum change %.2e\n", offset, mu, (p1 - p0).norm() / p0.norm());
      if (offset > 0.)
        continue; // oblique: the disks slide apart after the impact, as they should
      // Head-on: a few steps later the disks move together, no bounce.
      for (int k = 0; k < 20; ++k)
        mj.step();
      const Vec2 n = (s.position(0) - s.position(1)).normalized();
      const double un = n.dot(s.v[0].head<2>() - s.v[1].head<2>());
      EXPECT_NEAR(un, 0., 1e-12) << "mu=" << mu;
      // Penetration bound of the theta-method with the inelastic impact law: the step after
      // the impact moves by h (1 - theta) times the closing speed (1.5 m/s here) before u_n = 0
      // holds: 1e-5 * 0.5 * 1.5 = 7.5e-6 m.
      const double gap = (s.position(0) - s.position(1)).norm() - 1e-3 - 1.5e-3;
      EXPECT_GT(gap, -7.5e-6 * 1.0001) << "penetration within the scheme's bound";
    }
}
