// Packings under gravity (seed 003): the bulk packing-fraction measurement against exact volumes,
// and the pouring protocol end to end against the random packings of frictional spheres.
//
// Measurement (packing_region.h), exact references:
//   - an FCC lattice of touching spheres in a periodic box, a slab of three periods: pi / sqrt(18)
//     = 0.74048 (the line sampling at d/20 within 1e-3: measured 1e-4);
//   - one sphere in a cylinder region: 4/3 pi R^3 / (pi r^2 h); a slab through it: the spherical
//     cap pi h^2 (3R - h) / 3; a clump of two overlapping spheres: their union 2 V - lens, not 2 V;
//   - the free surface of a square layer of spheres at z: z + R.
// Pouring (cases/deposition/pouring.prm, 1500 equal spheres, Hertz-Mindlin, a cylinder of 12 d):
//   - nearly frictionless (mu = 0.01): the bulk packing fraction of random close packing,
//     0.64 (Silbert 2010, seed 003's Fig. 2 at mu = 0.01: 0.64) within [0.625, 0.655], and Z of an
//     isostatic frictionless packing, 2 x 3 = 6, within [5.6, 6.4] (gravity adds a few contacts);
//   - mu = 1: a loose packing, [0.55, 0.61] (Silbert's random loose packing 0.555 without gravity,
//     seed 003's higher under gravity), Z in [4.0, 5.2] (Silbert: 4.5 at mu = 1), and at least 0.03
//     below the mu = 0.01 one (seed 003: phi falls with mu, Fig. 2).
// Grain shapes (seed 000): see the last test.
// Measured (2026-12-25, settled on two rows in a row): 0.6380, Z 6.085 (mu = 0.01); 0.5872, Z 4.722 (mu = 1).
#include <softgrains/dem/packing_region.h>
#include <softgrains/dem/sphere_scene.h>
#include <softgrains/drivers/case_runner.h>
#include <softgrains/io/parameters.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

using namespace softgrains;
namespace fs = std::filesystem;

TEST(PackingRegion, FccLatticeSlab)
{
  const double R = 0.5, a = 2. * std::sqrt(2.) * R; // touching along the face diagonals
  Particles    p;
  const int    n = 4;
  const Vec3   basis[4] = {Vec3(0, 0, 0), Vec3(0.5, 0.5, 0), Vec3(0.5, 0, 0.5), Vec3(0, 0.5, 0.5)};
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        for (const Vec3 &b : basis)
          p.add_sphere(a * (Vec3(i, j, k) + b + Vec3::Constant(0.1)), R, 1., 0);
  p.update_sphere_positions();
  Domain d;
  d.L = Vec3::Constant(n * a);
  PackingRegion r;
  r.z_lo = 0.37 * a;
  r.z_hi = r.z_lo + 3. * a;
  const double phi = packing_fraction(p, d, r, 2. * R / 20.);
  std::printf("FCC: %.6f (exact %.6f)\n", phi, M_PI / std::sqrt(18.));
  EXPECT_NEAR(phi, M_PI / std::sqrt(18.), 1e-3);
  // The surface of a lattice's top layer: its highest sphere tops, a + 0.1 a ... within a column.
  EXPECT_NEAR(free_surface_height(p, d, r, a), a * (n - 1 + 0.5 + 0.1) + R, 1e-12);
}

TEST(PackingRegion, SphereCapAndClumpInCylinder)
{
  Particles p;
  p.add_sphere(Vec3(0.1, -0.2, 0.), 1., 1., 0);
  p.update_sphere_positions();
  Domain d;
  d.periodic = {{false, false, false}};
  d.lo       = Vec3::Constant(-3.);
  d.L        = Vec3::Constant(6.);
  PackingRegion r;
  r.radius = 2.;
  r.z_lo   = -1.5;
  r.z_hi   = 1.5;
  // The region's area is sampled by its lines too: compare with the sampled area's volume.
  const double whole = packing_fraction(p, d, r, 0.01);
  EXPECT_NEAR(whole, (4. / 3. * M_PI) / (M_PI * 4. * 3.), 2e-3);
  r.z_lo = 0.5; // a cap of height 0.5
  const double cap = packing_fraction(p, d, r, 0.01);
  EXPECT_NEAR(cap * M_PI * 4. * 1., M_PI * 0.25 * 2.5 / 3., 2e-3);
  // Two unit spheres 1 apart in one body: the union, 2 (4/3 pi) - pi (4 + 1)(2 - 1)^2 / 12.
  Particles c;
  c.add_clump(Vec3::Zero(), Quat::Identity(), {{Vec3(-0.5, 0, 0), 1.}, {Vec3(0.5, 0, 0), 1.}}, 1., Vec3::Ones(), 1., 0);
  c.update_sphere_positions();
  r.z_lo = -1.5;
  r.radius = 2.5;
  const double u = packing_fraction(c, d, r, 0.01) * M_PI * 2.5 * 2.5 * 3.;
  EXPECT_NEAR(u, 8. / 3. * M_PI - 5. * M_PI / 12., 5e-3);
  // Z of the bodies in the region needs a stepper: covered by the pouring test.
}

namespace
{
boost::property_tree::ptree pour(double mu)
{
  const fs::path dir = fs::temp_directory_path() / ("softgrains_test_pouring_" + std::to_string(mu));
  fs::remove_all(dir);
  RunParameters p = read_parameters(std::string(SOFTGRAINS_SOURCE_DIR) + "/cases/deposition/pouring.prm",
                                    {"Materials/Grain friction=" + std::to_string(mu), "Output/Progress interval=0",
                                     "Output/Snapshots=false", "Output/Plots=false", "Output/Directory=" + dir.string()});
  EXPECT_EQ(run_case(p), 0);
  boost::property_tree::ptree s;
  boost::property_tree::read_json((dir / "summary.json").string(), s);
  fs::remove_all(dir);
  return s;
}
} // namespace

TEST(Pouring, PackingFractionFallsWithFriction)
{
  const auto   s0 = pour(0.01), s1 = pour(1.);
  const double phi0 = s0.get<double>("packing_fraction"), phi1 = s1.get<double>("packing_fraction");
  const double Z0 = s0.get<double>("Z"), Z1 = s1.get<double>("Z");
  std::printf("mu = 0.01: phi %.4f, Z %.3f; mu = 1: phi %.4f, Z %.3f\n", phi0, Z0, phi1, Z1);
  EXPECT_TRUE(s0.get<bool>("settled"));
  EXPECT_GE(phi0, 0.625);
  EXPECT_LE(phi0, 0.655);
  EXPECT_GE(Z0, 5.6);
  EXPECT_LE(Z0, 6.4);
  EXPECT_GE(phi1, 0.55);
  EXPECT_LE(phi1, 0.61);
  EXPECT_GE(Z1, 4.0);
  EXPECT_LE(Z1, 5.2);
  EXPECT_GE(phi0 - phi1, 0.03);
}

// Seed 000's grains: an arm of n spheres spanning L = 6 r has its centres (L - 2r)/(n - 1) apart;
// crosses and stars share the centre sphere; mu_meso = 1 - sqrt(1 - (s/2r)^2) (touching spheres:
// 1). Placed at random, no two bodies' spheres overlap (checked pair by pair) and the bodies'
// volume is the union's (the lens of two touching spheres is 0: 3 spheres' volume for a rod of 3).
TEST(GrainShapes, ArmsBumpinessAndPlacement)
{
  GrainShape g;
  g.kind = GrainShape::Kind::rod;
  EXPECT_EQ(g.spheres().size(), 3u);
  EXPECT_DOUBLE_EQ(g.spacing(), 2.);
  EXPECT_DOUBLE_EQ(g.bumpiness(), 1.);
  g.kind = GrainShape::Kind::cross;
  EXPECT_EQ(g.spheres().size(), 5u);
  g.kind = GrainShape::Kind::star;
  EXPECT_EQ(g.spheres().size(), 7u);
  g.spheres_per_arm = 5;
  EXPECT_EQ(g.spheres().size(), 13u);
  EXPECT_NEAR(g.bumpiness(), 1. - std::sqrt(0.75), 1e-15);
  g.kind            = GrainShape::Kind::rod;
  g.spheres_per_arm = 4; // even: no centre sphere
  EXPECT_EQ(g.spheres().size(), 4u);

  RunParameters p = read_parameters(std::string(SOFTGRAINS_SOURCE_DIR) + "/cases/deposition/shapes.prm",
                                    {"Spheres/Number of spheres=300", "Spheres/Grain shape=star", "Output/Plots=false"});
  const double      r = p.spheres.sizes.mean_radius, half = 4. * r * 5.;
  const SphereScene s = RandomGas(p).place(Vec3(-half, -half, 0.), Vec3(2 * half, 2 * half, 20. * r * 5.), {{false, false, false}}, 0.);
  const Particles  &P = s.particles;
  ASSERT_EQ(P.n_bodies(), 300u);
  ASSERT_EQ(P.n_spheres(), 2100u);
  unsigned overlaps = 0;
  for (unsigned i = 0; i < P.n_spheres(); ++i)
    for (unsigned j = i + 1; j < P.n_spheres(); ++j)
      overlaps += P.body[i] != P.body[j] && (P.sphere_x[i] - P.sphere_x[j]).norm() < P.radius[i] + P.radius[j];
  EXPECT_EQ(overlaps, 0u);
  // A star of 3 per arm: 7 spheres touching the centre one, no two overlapping: 7 sphere volumes.
  EXPECT_NEAR(P.body_volume[0] / (7. * 4. / 3. * M_PI * r * r * r), 1., 2e-3);
  // Every body is inside the box, turned (its arms not all along the axes).
  unsigned turned = 0;
  for (unsigned b = 0; b < P.n_bodies(); ++b)
    turned += std::abs(P.q[b].w()) < 0.999;
  EXPECT_GT(turned, 290u);
}
