// DEM contact laws and the explicit stepper against independent references:
// - a head-on collision with the linear spring-dashpot: restitution e_n = exp(-eta t_c) and
//   duration t_c = pi / omega, omega = sqrt(k_n/m_eff - eta^2), eta = gamma_n / (2 m_eff)
//   (Luding 2008, Eq. 4-5; the analytic solution of the damped oscillator);
// - the Hertz law: the force on two spheres at rest against F = 4/3 E* sqrt(R*) delta^1.5 with
//   E*, R* by hand; an elastic Hertz collision's duration against 2.868 (m*^2/(R* E*^2 v))^(1/5)
//   (Johnson 1985, Eq. 11.24); Tsuji's damping gives the restitution it is set to;
// - a collision across a periodic boundary is the same collision (images);
// - momentum and angular momentum of a frictional free cluster without damping are conserved to
//   round-off, and its energy to the time-integration error;
// - a sphere on an incline rolls at 5/7 g sin(theta) (mu > 2/7 tan) and slides at
//   g (sin(theta) - mu cos(theta)) (mu < 2/7 tan) (rigid-body mechanics);
// - a plane wall moving onto a sphere at rest from 20 skins away bounces it off at twice its
//   speed (elastic impact on an infinite mass): the wall's contact candidates follow the wall;
// - hard cases stop clearly instead of integrating garbage: a time step 10 times the collision
//   time, a sphere crushed into a floor by a load its contact cannot carry.
#include "dem_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

using namespace softgrains;
using namespace softgrains::test;

namespace
{
struct Collision
{
  double restitution = 0., duration = 0.;
};

/// Two equal spheres meeting head-on at relative speed v (along x), starting 0.1 R apart; the
/// duration from the first to the last step with an overlap, each end refined by the linear
/// interpolation of the overlap between the steps around it.
Collision head_on(const ContactLaws &laws, double R, double v, double dt, Domain d, Vec3 x0, Vec3 x1)
{
  Particles p;
  p.add_sphere(x0, R, 1000., 0);
  p.add_sphere(x1, R, 1000., 0);
  p.v[0] = Vec3(0.5 * v, 0., 0.);
  p.v[1] = Vec3(-0.5 * v, 0., 0.);
  Walls       w;
  DemSettings s;
  s.dt   = dt;
  s.skin = 0.5 * R;
  DemStepper st(p, d, w, laws, s);
  auto overlap = [&] { return 2. * R - d.minimum_image(p.x[1] - p.x[0]).norm(); };
  double t_in = -1., t_out = -1., prev = overlap();
  for (int k = 0; k < 1000000 && t_out < 0.; ++k)
    {
      st.step();
      const double o = overlap();
      if (prev <= 0. && o > 0.)
        t_in = st.time() - st.settings().dt * o / (o - prev);
      if (prev > 0. && o <= 0. && t_in >= 0.)
        t_out = st.time() - st.settings().dt * o / (o - prev);
      prev = o;
    }
  Collision c;
  c.duration    = t_out - t_in;
  c.restitution = d.minimum_image(p.v[1] - p.v[0]).x() / v;
  return c;
}
} // namespace

TEST(DemContact, LinearSpringDashpotRestitutionAndDuration)
{
  const double R = 1e-3, m = 4. / 3. * M_PI * 1000. * R * R * R, m_eff = 0.5 * m;
  for (double gamma : {0., 2e-3, 1e-2})
    {
      LinearSpringDashpot::Constants k;
      k.kn      = 1e3;
      k.gamma_n = gamma;
      auto laws = one_law(std::make_shared<LinearSpringDashpot>(k), 0., 0.);
      const double eta = gamma / (2. * m_eff), omega = std::sqrt(k.kn / m_eff - eta * eta);
      const double tc = M_PI / omega, e = std::exp(-eta * tc);
      const double dt = tc / 200.;
      const Collision c = head_on(laws, R, 0.1, dt, open_domain(), Vec3(0., 0., 0.), Vec3(2.1 * R, 0., 0.));
      // Velocity Verlet is second order for the spring ((omega dt)^2/24 ~ 1e-5 at 200 steps per
      // contact), but the dashpot sees the half-step velocity (as in LAMMPS' nve/sphere): an error
      // of order eta dt, measured 9e-4 in t_c and e at gamma_n = 1e-2 (e_n = 0.71), 2e-4 at 2e-3.
      std::printf("linear, gamma_n %g: t_c %.6e s (analytic %.6e), e %.6f (analytic %.6f)\n", gamma, c.duration, tc,
                  c.restitution, e);
      EXPECT_NEAR(c.duration / tc, 1., 2e-3) << "gamma_n " << gamma;
      EXPECT_NEAR(c.restitution, e, 2e-3) << "gamma_n " << gamma;
      EXPECT_NEAR(laws.laws[0]->contact_time(0, m_eff, 0.5 * R), tc, 1e-12 * tc);
    }
}

TEST(DemContact, MovingWallMeetsASphereFarAhead)
{
  // The sphere does not move before the impact, so its list is never rebuilt: only the wall's
  // travel (a candidate update every half skin) lets the wall find it.
  const double R = 1e-3, v = 0.1, skin = 0.1 * R;
  LinearSpringDashpot::Constants k;
  k.kn      = 1e3;
  auto laws = one_law(std::make_shared<LinearSpringDashpot>(k), 0., 0.);
  Particles p;
  p.add_sphere(Vec3::Zero(), R, 1000., 0);
  Walls     w;
  PlaneWall pl;
  pl.point    = Vec3(-R - 20. * skin, 0., 0.);
  pl.normal   = Vec3::UnitX();
  pl.velocity = Vec3(v, 0., 0.);
  w.planes.push_back(pl);
  DemSettings s;
  s.dt   = laws.laws[0]->contact_time(0, p.mass[0], R) / 200.;
  s.skin = skin;
  Domain     d = open_domain();
  DemStepper st(p, d, w, laws, s);
  while (w.planes[0].point.x() < 3. * R)
    st.step();
  std::printf("moving wall: sphere at %.4g m/s (2 v = %.4g), %.3g R ahead of the wall\n", p.v[0].x(), 2. * v,
              (p.x[0].x() - w.planes[0].point.x()) / R);
  EXPECT_NEAR(p.v[0].x(), 2. * v, 2e-3 * v);
  EXPECT_GT(p.x[0].x() - w.planes[0].point.x(), R);
}

TEST(DemContact, CollisionAcrossThePeriodicBoundaryIsTheSame)
{
  const double R = 1e-3;
  LinearSpringDashpot::Constants k;
  k.kn      = 1e3;
  k.gamma_n = 2e-3;
  auto   laws = one_law(std::make_shared<LinearSpringDashpot>(k), 0.5, 0.);
  Domain d;
  d.L = Vec3(10. * R, 10. * R, 10. * R);
  const double dt = 1e-6;
  const Collision inside = head_on(laws, R, 0.1, dt, d, Vec3(4. * R, 5. * R, 5. * R), Vec3(6.1 * R, 5. * R, 5. * R));
  // Sphere 0 just below the upper face, sphere 1 just above the lower one: they meet through it.
  const Collision across = head_on(laws, R, 0.1, dt, d, Vec3(9. * R, 5. * R, 5. * R), Vec3(11.1 * R - 10. * R, 5. * R, 5. * R));
  // The same arithmetic up to the rounding of positions shifted by L.
  EXPECT_NEAR(across.duration, inside.duration, 1e-9 * inside.duration);
  EXPECT_NEAR(across.restitution, inside.restitution, 1e-9);
  EXPECT_GT(inside.duration, 0.);
}

TEST(DemContact, HertzForceOverlapLaw)
{
  const double E = 1e7, nu = 0.3, R = 1e-3;
  HertzMindlin::Constants k;
  k.young   = {E};
  k.poisson = {nu};
  auto laws = one_law(std::make_shared<HertzMindlin>(k), 0., 0.);
  // Two equal spheres: 1/E* = 2 (1 - nu^2)/E, R* = R/2 (Johnson 1985, §4).
  const double Es = E / (2. * (1. - nu * nu)), Rs = 0.5 * R;
  for (double delta : {1e-7, 1e-6, 1e-5, 1e-4})
    {
      Particles p;
      p.add_sphere(Vec3(0., 0., 0.), R, 1000., 0);
      p.add_sphere(Vec3(2. * R - delta, 0., 0.), R, 1000., 0);
      Domain      d = open_domain();
      Walls       w;
      DemSettings s;
      s.dt   = 1e-7;
      s.skin = 0.1 * R;
      DemStepper st(p, d, w, laws, s);
      // One step from rest: the force that acted is m dv / (dt) over the step's two half kicks
      // (the same force at both ends up to the motion in one step, O(dt^2)).
      st.step();
      const double F = p.mass[1] * p.v[1].x() / s.dt;
      const double ref = 4. / 3. * Es * std::sqrt(Rs) * std::pow(delta, 1.5);
      EXPECT_NEAR(F / ref, 1., 1e-3) << "delta " << delta;
    }
}

TEST(DemContact, HertzCollisionDurationAndRestitution)
{
  const double E = 1e7, nu = 0.3, R = 1e-3, v = 0.5;
  const double m = 4. / 3. * M_PI * 1000. * R * R * R, m_eff = 0.5 * m;
  const double Es = E / (2. * (1. - nu * nu)), Rs = 0.5 * R;
  for (double e : {1., 0.8, 0.5, 0.2})
    {
      HertzMindlin::Constants k;
      k.young       = {E};
      k.poisson     = {nu};
      k.restitution = e;
      auto laws = one_law(std::make_shared<HertzMindlin>(k), 0., 0.);
      const double tc = 2.868 * std::pow(m_eff * m_eff / (Rs * Es * Es * v), 0.2);
      const Collision c = head_on(laws, R, v, tc / 400., open_domain(), Vec3(0., 0., 0.), Vec3(2.02 * R, 0., 0.));
      std::printf("Hertz, e %g: duration %.6e s (Johnson %.6e), restitution %.5f\n", e, c.duration, tc, c.restitution);
      if (e == 1.)
        {
          // The constant 2.868 is given to 4 digits; Tsuji's alpha(1) = 3e-4 is not quite zero.
          EXPECT_NEAR(c.duration / tc, 1., 2e-3);
        }
      // alpha solved for e to 1e-6; the DEM collision at 400 steps has an O(dt^2) error.
      EXPECT_NEAR(c.restitution, e, 2e-3) << "e " << e;
    }
  // Tsuji's fit (LAMMPS' damping tsuji) is not that exact: measured 0.853 for 0.8, 0.616 for 0.5.
  EXPECT_NEAR(HertzMindlin::restitution_of(HertzMindlin::tsuji_alpha(0.8)), 0.853, 0.002);
  EXPECT_NEAR(HertzMindlin::restitution_of(HertzMindlin::tsuji_alpha(0.5)), 0.616, 0.002);
}

TEST(DemContact, FreeClusterConservesMomentumAndAngularMomentum)
{
  const double R = 1e-3;
  for (double mu : {0., 0.5})
    {
      LinearSpringDashpot::Constants k;
      k.kn = 1e3;
      auto laws = one_law(std::make_shared<LinearSpringDashpot>(k), mu, 0.);
      Particles    p;
      std::mt19937 rng(7);
      std::uniform_real_distribution<double> u(-1., 1.);
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b)
          for (int c = 0; c < 4; ++c)
            {
              const unsigned i = p.add_sphere(Vec3(a, b, c) * 2.5 * R, R * (0.8 + 0.2 * (u(rng) + 1.)), 1000., 0);
              p.v[i]     = Vec3(u(rng), u(rng), u(rng)) * 0.1;
              p.omega[i] = Vec3(u(rng), u(rng), u(rng)) * 50.;
            }
      Domain      d = open_domain();
      Walls       w;
      DemSettings s;
      s.dt   = DemStepper::time_step(p, laws, 100., false);
      s.skin = 0.2 * R;
      DemStepper st(p, d, w, laws, s);
      const Vec3   P0 = p.linear_momentum(), L0 = p.angular_momentum();
      const double E0 = p.kinetic_energy();
      unsigned long touching = 0; // pair-steps in contact: the collisions the test is about
      for (int step = 0; step < 20000; ++step)
        {
          st.step();
          for (const PairEntry &e : st.pairs().by_law[0])
            touching += (p.x[e.j] - p.x[e.i]).norm() < p.radius[e.i] + p.radius[e.j];
        }
      EXPECT_GT(touching, 2000u);
      const double scaleP = p.mass[0] * 0.1 * 64, scaleL = scaleP * 8. * R;
      EXPECT_LT((p.linear_momentum() - P0).norm(), 1e-12 * scaleP) << "mu " << mu;
      EXPECT_LT((p.angular_momentum() - L0).norm(), 1e-12 * scaleL) << "mu " << mu;
      double elastic = 0.;
      for (const PairEntry &e : st.pairs().by_law[0])
        {
          const double delta = p.radius[e.i] + p.radius[e.j] - (p.x[e.j] - p.x[e.i]).norm();
          if (delta > 0.)
            elastic += laws.laws[0]->elastic_energy(0, delta, 0., e.xi);
        }
      // Without friction the energy is conserved to the integrator's O((omega dt)^2) ~ 1e-3 of the
      // energy in the contacts; with friction the sliders dissipate (it may only decrease).
      if (mu == 0.)
        EXPECT_NEAR((p.kinetic_energy() + elastic) / E0, 1., 2e-3);
      else
        EXPECT_LT(p.kinetic_energy() + elastic, E0 * (1. + 1e-3));
      EXPECT_GT(st.pairs().builds(), 1u);
    }
}

namespace
{
/// Acceleration along the incline of a sphere on the plane z = 0 under gravity tilted by theta,
/// from the displacement between t1 and t2 after it has settled (x = x0 + v0 t + a t^2 / 2 fitted
/// through three times).
double incline_acceleration(double theta, double mu)
{
  const double R = 1e-3, g = 9.81;
  LinearSpringDashpot::Constants k;
  k.kn      = 1e4;
  k.gamma_n = 5e-3;
  k.gamma_t = 0.;
  auto        laws = one_law(std::make_shared<LinearSpringDashpot>(k), 0., mu);
  Particles   p;
  const double m = 4. / 3. * M_PI * 1000. * R * R * R;
  // At the static overlap m g cos(theta) / k_n, at rest.
  p.add_sphere(Vec3(0., 0., R - m * g * std::cos(theta) / k.kn), R, 1000., 0);
  Domain d = open_domain();
  Walls  w;
  w.planes.push_back(PlaneWall{Vec3::Zero(), Vec3::UnitZ(), Vec3::Zero()});
  DemSettings s;
  s.gravity = g * Vec3(std::sin(theta), 0., -std::cos(theta));
  s.dt      = DemStepper::time_step(p, laws, 100., true);
  s.skin    = 0.2 * R;
  DemStepper st(p, d, w, laws, s);
  const double T = 0.02;
  double       x[3], t[3];
  int          n = 0;
  while (n < 3)
    {
      st.step();
      if (st.time() >= T * (n + 1))
        {
          x[n] = p.x[0].x();
          t[n] = st.time();
          ++n;
        }
    }
  // Second divided difference: a / 2.
  const double d01 = (x[1] - x[0]) / (t[1] - t[0]), d12 = (x[2] - x[1]) / (t[2] - t[1]);
  return 2. * (d12 - d01) / (t[2] - t[0]);
}
} // namespace

TEST(DemContact, SphereRollsOrSlidesOnAnIncline)
{
  const double g = 9.81, theta = 20. * M_PI / 180.;
  // Rolling needs mu >= 2/7 tan(theta) = 0.104.
  const double roll = incline_acceleration(theta, 0.5);
  // The tangential spring oscillates about the rolling state; its mean over the fit is 5/7 g sin.
  std::printf("incline: rolling a = %.5f (5/7 g sin = %.5f)\n", roll, 5. / 7. * g * std::sin(theta));
  EXPECT_NEAR(roll / (5. / 7. * g * std::sin(theta)), 1., 5e-3);
  const double mu    = 0.05;
  const double slide = incline_acceleration(theta, mu);
  std::printf("incline: sliding a = %.5f (g (sin - mu cos) = %.5f)\n", slide, g * (std::sin(theta) - mu * std::cos(theta)));
  EXPECT_NEAR(slide / (g * (std::sin(theta) - mu * std::cos(theta))), 1., 5e-3);
}

TEST(DemContact, HardCasesStopWithTheParameterNamed)
{
  const double R = 1e-3;
  LinearSpringDashpot::Constants k;
  k.kn = 1e3;
  auto laws = one_law(std::make_shared<LinearSpringDashpot>(k), 0., 0.);
  {
    // Two touching spheres, a step of 10 collision times: omega dt = 10 pi > 0.5 at the first check.
    Particles p;
    p.add_sphere(Vec3::Zero(), R, 1000., 0);
    p.add_sphere(Vec3(1.9 * R, 0., 0.), R, 1000., 0);
    Domain      d = open_domain();
    Walls       w;
    DemSettings s;
    s.dt   = 10. * DemStepper::time_step(p, laws, 1., false);
    s.skin = 0.1 * R;
    try
      {
        DemStepper st(p, d, w, laws, s);
        FAIL() << "a step of 10 t_c was accepted";
      }
    catch (const NumericalError &e)
      {
        EXPECT_NE(std::string(e.what()).find("parameter 'Time step'"), std::string::npos) << e.what();
      }
  }
  {
    // A sphere on a floor under 10^5 g: the overlap m g / k_n would be 40 R. It must stop (at the
    // latest at the periodic check) with the overlap named, not sink through the floor.
    Particles p;
    p.add_sphere(Vec3(0., 0., R), R, 1000., 0);
    Domain d = open_domain();
    Walls  w;
    w.planes.push_back(PlaneWall{Vec3::Zero(), Vec3::UnitZ(), Vec3::Zero()});
    DemSettings s;
    s.gravity = Vec3(0., 0., -9.81e5);
    s.dt      = DemStepper::time_step(p, laws, 50., true);
    s.skin    = 0.1 * R;
    DemStepper st(p, d, w, laws, s);
    bool       stopped = false;
    try
      {
        for (int i = 0; i < 20000; ++i)
          st.step();
      }
    catch (const NumericalError &e)
      {
        stopped = true;
        EXPECT_NE(std::string(e.what()).find("overlaps by"), std::string::npos) << e.what();
      }
    EXPECT_TRUE(stopped);
    EXPECT_GT(p.x[0].z(), -2. * R); // stopped before it went through (at most a 1000-step check late)
  }
}
