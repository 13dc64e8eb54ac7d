// Rigid disk on an incline, analytic references (rigid-body mechanics with Coulomb friction):
//   mu >= tan(theta)/3 : rolls without slipping, a = 2/3 g sin(theta), omega R = v, contact sticks
//   mu <  tan(theta)/3 : slides, a = g (sin(theta) - mu cos(theta)), contact slides
//   theta = 0          : stays at rest (sticks)
// Tolerance 1 %: Moreau–Jean with constant forces reproduces a constant acceleration to
// round-off once the contact is established; 1 % leaves room for the first step's impact.
#include <softgrains/nscd/moreau_jean.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace softgrains;

namespace
{
struct Outcome
{
  double        accel; // along the slope, downhill positive
  double        roll;  // omega R / v (1 when rolling without slip)
  ContactStatus status;
};

Outcome run_incline(double theta, double mu)
{
  const double R = 5e-3, g = 9.81;
  Scene        s;
  s.materials = MaterialTable({Material{2500., mu}}, FrictionRule::geometric, mu);
  s.gravity   = Vec2(0., -g);
  const Vec2 m(-std::sin(theta), std::cos(theta)); // plane normal, into the domain
  s.add_grain(0, R * m, R, 0);
  Wall plane;
  plane.name   = "incline";
  plane.normal = m;
  s.add_wall(plane, Vec2::Zero());
  s.finalize();
  const double T = 0.05, h = 1e-4;
  MoreauJean   mj(s, TimeSettings{h, 0.5, 1e-4}, NlgsSettings{1e-12, 1e-12, 50});
  for (int k = 0; k < int(std::round(T / h)); ++k)
    mj.step();
  const Vec2   down(-std::cos(theta), -std::sin(theta));
  const double v = s.v[0].head<2>().dot(down);
  Outcome      o;
  o.accel  = v / T;
  o.roll   = v != 0. ? std::abs(s.v[0].z()) * R / v : 0.;
  o.status = mj.contacts().empty() ? ContactStatus::open : mj.contacts()[0].status;
  std::printf("incline theta=%.1f deg mu=%.4f: a = %.6f m/s^2, omega R / v = %.6f, status %d\n", theta * 180. / M_PI, mu,
              o.accel, o.roll, int(o.status));
  EXPECT_NEAR(s.wall_distance(0, s.position(0)) - R, 0., 1e-9) << "stays on the plane";
  return o;
}
} // namespace

TEST(RigidIncline, RollsWithoutSlipping)
{
  const double th = M_PI / 6, g = 9.81;
  const Outcome o = run_incline(th, 0.3); // tan(30deg)/3 = 0.192 < 0.3
  EXPECT_NEAR(o.accel / (2. / 3. * g * std::sin(th)), 1., 0.01);
  EXPECT_NEAR(o.roll, 1., 0.01);
  EXPECT_EQ(o.status, ContactStatus::stick);
}

TEST(RigidIncline, RollsAtTheThreshold)
{
  const double th = M_PI / 6, g = 9.81;
  const Outcome o = run_incline(th, std::tan(th) / 3. * 1.02);
  EXPECT_NEAR(o.accel / (2. / 3. * g * std::sin(th)), 1., 0.01);
}

TEST(RigidIncline, Slides)
{
  const double th = M_PI / 6, g = 9.81;
  for (double mu : {0., 0.1, std::tan(th) / 3. * 0.95})
    {
      const Outcome o = run_incline(th, mu);
      EXPECT_NEAR(o.accel / (g * (std::sin(th) - mu * std::cos(th))), 1., 0.01) << "mu=" << mu;
      if (mu > 0.)
        {
          EXPECT_LT(o.roll, 0.99) << "slips";
          EXPECT_NE(o.status, ContactStatus::stick);
        }
    }
}

TEST(RigidIncline, FlatGroundRest)
{
  const Outcome o = run_incline(0., 0.5);
  EXPECT_NEAR(o.accel, 0., 1e-12);
}
