// A column of disks under gravity in a frictionless box (fixed walls). Reference: statics of a
// stack: the contact between disk k and k+1 carries the weight of the disks above it, the floor
// the whole weight, the side walls nothing. Asserted to the solver tolerance (1e-8 relative,
// NLGS tolerance 1e-10 with a converged static state).
#include <softgrains/nscd/moreau_jean.h>

#include "column_scene.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace softgrains;

TEST(RigidColumn, ForcesEqualSupportedWeight)
{
  const unsigned n = 8;
  const double   R = 1e-3, g = 9.81, gap = 1e-5;
  Scene          s = column_scene(n, R, g, gap, 0.);
  const double h = 1e-4;
  MoreauJean   mj(s, TimeSettings{h, 0.5, 0.1 * R}, NlgsSettings{1e-10, 1e-10, 10000});
  for (int k = 0; k < 1000; ++k)
    mj.step();
  const double m = s.mass[0];
  unsigned     seen = 0;
  double       worst = 0.;
  for (const Contact &c : mj.contacts())
    {
      const double f = c.rn / h;
      if (c.b == s.wall_body(0))
        {
          EXPECT_NEAR(f / (n * m * g), 1., 1e-8) << "floor";
          worst = std::max(worst, std::abs(f / (n * m * g) - 1.));
          ++seen;
        }
      else if (s.is_wall(c.b))
        EXPECT_NEAR(f / (m * g), 0., 1e-8) << "side wall";
      else
        {
          const unsigned above = n - 1 - std::min(c.a, c.b);
          EXPECT_NEAR(f / (above * m * g), 1., 1e-8) << "pair " << c.a << "-" << c.b;
          worst = std::max(worst, std::abs(f / (above * m * g) - 1.));
          ++seen;
        }
    }
  EXPECT_EQ(seen, n);
  std::printf("column of %u disks: largest relative error of a contact force against the supported weight %.2e\n", n, worst);
  EXPECT_LT(s.kinetic_energy(), 1e-20);
}
