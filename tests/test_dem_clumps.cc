// Rigid clumps of spheres (bumpy spheres, seed 000) against independent references:
// - the mass properties of a union of spheres (grid midpoint rule, clump.h): one sphere against
//   4/3 pi R^3 and 2/5 m R^2; two overlapping equal spheres against the analytic lens,
//   V = 2 V_s - pi (4R + d)(2R - d)^2 / 12; a bumpy sphere against a Monte Carlo integral of the
//   same union (4 10^6 random points: its standard error is sqrt(p (1 - p) / n) of the box);
// - a torque-free clump in the DEM stepper keeps its angular momentum to round-off and its kinetic
//   energy to the integrator's error (Euler's equations of an asymmetric top);
// - a bumpy sphere dropped on a plane under gravity comes to rest on it (bounded, physical).
#include "dem_scene.h"

#include <softgrains/dem/clump.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace softgrains;
using namespace softgrains::test;

TEST(DemClumps, OneSphereAndALens)
{
  const double     R = 1e-3;
  const ClumpShape one = clump_shape({SphereSpec{Vec3(0.3e-3, 0., 0.), R}});
  const double     V   = 4. / 3. * M_PI * R * R * R;
  // Midpoint rule on 128 cells across: the boundary cells' errors mostly cancel, ~1e-4 relative.
  EXPECT_NEAR(one.volume / V, 1., 1e-3);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(one.inertia[k] / (0.4 * V * R * R), 1., 2e-3);
  EXPECT_NEAR(one.centre.x(), 0.3e-3, 1e-6 * R * 1e3);
  for (double d : {0.5 * R, R, 1.5 * R})
    {
      const ClumpShape two  = clump_shape({SphereSpec{Vec3::Zero(), R}, SphereSpec{Vec3(d, 0., 0.), R}});
      const double     lens = M_PI * (4. * R + d) * (2. * R - d) * (2. * R - d) / 12.;
      EXPECT_NEAR(two.volume / (2. * V - lens), 1., 1e-3) << "d = " << d / R << " R";
      EXPECT_NEAR(two.centre.x(), 0.5 * d, 1e-3 * R);
      // The long axis has the smallest moment: the first principal axis is x.
      EXPECT_NEAR(std::abs(two.axes.col(0).x()), 1., 1e-9);
    }
}

TEST(DemClumps, BumpySphereAgainstMonteCarlo)
{
  const double                  R = 1e-3;
  const std::vector<SphereSpec> s = bumpy_sphere(R, 12, 0.4);
  const ClumpShape              c = clump_shape(s);
  // Monte Carlo in the box [-1.4R, 1.4R]^3 of the input frame.
  std::mt19937_64                        rng(42);
  std::uniform_real_distribution<double> u(-1.4 * R, 1.4 * R);
  const long                             n = 4000000;
  long                                   hit = 0;
  Vec3                                   m1  = Vec3::Zero();
  Mat3                                   m2  = Mat3::Zero();
  for (long k = 0; k < n; ++k)
    {
      const Vec3 x(u(rng), u(rng), u(rng));
      for (const SphereSpec &t : s)
        if ((x - t.offset).squaredNorm() <= t.radius * t.radius)
          {
            ++hit;
            m1 += x;
            m2 += x * x.transpose();
            break;
          }
    }
  const double box = std::pow(2.8 * R, 3), p = double(hit) / n, V = p * box;
  const double se  = std::sqrt(p * (1. - p) / n) * box;
  EXPECT_NEAR(c.volume, V, 4. * se + 2e-4 * V);
  const Vec3 com = m1 / hit;
  EXPECT_LT((c.centre - com).norm(), 0.01 * R);
  const Mat3 S   = (m2 / hit - com * com.transpose()) * V;
  const Mat3 I   = S.trace() * Mat3::Identity() - S;
  // The clump's principal moments against the Monte Carlo tensor in the clump's axes: 4 standard
  // errors of a second moment are about 4 sqrt(2/n) ~ 3e-3 relative.
  const Mat3 Ip = c.axes.transpose() * I * c.axes;
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(Ip(k, k) / c.inertia[k], 1., 5e-3) << "axis " << k;
  EXPECT_LT(std::abs(Ip(0, 1)) + std::abs(Ip(0, 2)) + std::abs(Ip(1, 2)), 5e-3 * c.inertia.sum());
  // The union is more than the core, less than core plus bumps.
  EXPECT_GT(c.volume, 4. / 3. * M_PI * R * R * R);
  EXPECT_LT(c.volume, 4. / 3. * M_PI * R * R * R * (1. + 12. * 0.064));
}

TEST(DemClumps, TorqueFreeClumpAndDropOnAPlane)
{
  const double R = 1e-3;
  // An asymmetric clump: three spheres of different radii in a bent line.
  const ClumpShape shape = clump_shape({SphereSpec{Vec3::Zero(), R}, SphereSpec{Vec3(1.2 * R, 0., 0.), 0.7 * R},
                                        SphereSpec{Vec3(0., 0.9 * R, 0.3 * R), 0.5 * R}});
  LinearSpringDashpot::Constants k;
  k.kn      = 1e3;
  k.gamma_n = 2e-3;
  auto laws = one_law(std::make_shared<LinearSpringDashpot>(k), 0.5, 0.5);
  {
    Particles p;
    add_clump(p, shape, 1000., Vec3::Zero(), Quat(Eigen::AngleAxisd(0.3, Vec3(1., 2., 3.).normalized())), 0);
    p.omega[0] = Vec3(30., -50., 80.);
    Domain      d = open_domain();
    Walls       w;
    DemSettings s;
    s.dt   = 1e-5;
    s.skin = 0.1 * R;
    DemStepper   st(p, d, w, laws, s);
    const Vec3   L0 = p.angular_momentum();
    const double E0 = p.kinetic_energy();
    for (int i = 0; i < 20000; ++i)
      st.step();
    EXPECT_LT((p.angular_momentum() - L0).norm(), 1e-12 * L0.norm());
    // omega dt ~ 1e-3 per step, 20000 steps: the energy drifts by O((omega dt)^2) at most.
    EXPECT_NEAR(p.kinetic_energy() / E0, 1., 2e-3);
  }
  {
    Particles p;
    add_clump(p, shape, 1000., Vec3(0., 0., 3. * R), Quat(Eigen::AngleAxisd(1., Vec3(0., 1., 1.).normalized())), 0);
    Domain d = open_domain();
    Walls  w;
    w.planes.push_back(PlaneWall{Vec3::Zero(), Vec3::UnitZ(), Vec3::Zero()});
    DemSettings s;
    s.gravity               = Vec3(0., 0., -9.81);
    s.dt                    = DemStepper::time_step(p, laws, 50., true);
    s.skin                  = 0.1 * R;
    s.translational_damping = 1e-4;
    s.rotational_damping    = 1e-4;
    DemStepper st(p, d, w, laws, s);
    for (int i = 0; i < 400000 && !(st.time() > 0.5); ++i)
      st.step();
    // At rest on the plane: the lowest sphere's surface at z ~ 0 (overlap m g / k_n at most
    // about 1e-5 m), the weight carried by the wall.
    double zmin = 1e300;
    for (unsigned i = 0; i < p.n_spheres(); ++i)
      zmin = std::min(zmin, p.sphere_x[i].z() - p.radius[i]);
    EXPECT_LT(std::abs(zmin), 2e-5);
    EXPECT_LT(p.v[0].norm(), 1e-3);
    EXPECT_NEAR(w.force[0].z() / (-p.mass[0] * 9.81), 1., 0.05);
  }
}
