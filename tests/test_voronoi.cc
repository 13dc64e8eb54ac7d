// Radical (power) Voronoi cells clipped to the box (Cantor et al. 2020, the Voronoi strain).
// References, each exact up to round-off:
//  * a square lattice of equal disks: every cell is the lattice square, a^2;
//  * two disks: the power bisector lies at x* = (d^2 + R1^2 - R2^2) / (2 d) from the first
//    centre (equal power distance), so the cells are the box split there;
//  * a deposited sample of 400 disks: the cells tile the box (areas sum to the box area to
//    1e-12 relative), and each cell holds its disk (a power cell contains its disk when
//    disks do not overlap), so every area exceeds pi R^2.
#include <softgrains/observables/voronoi.h>
#include <softgrains/scene/sample_generation.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace softgrains;

TEST(Voronoi, SquareLatticeCellsAreTheSquares)
{
  const double        a = 1e-3;
  std::vector<Vec2>   c;
  std::vector<double> r;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 5; ++j)
      c.emplace_back((i + 0.5) * a, (j + 0.5) * a), r.push_back(0.4 * a);
  const VoronoiCells v = radical_voronoi(c, r, Vec2::Zero(), Vec2(6 * a, 5 * a));
  for (double A : v.area)
    EXPECT_NEAR(A / (a * a), 1., 1e-12);
  EXPECT_NEAR(v.total / (30 * a * a), 1., 1e-12);
}

TEST(Voronoi, TwoDisksSplitTheBoxAtThePowerBisector)
{
  const double d = 1.0, R1 = 0.4, R2 = 0.2, L = 2.0, H = 1.0;
  const VoronoiCells v = radical_voronoi({Vec2(0.5, 0.5), Vec2(0.5 + d, 0.5)}, {R1, R2}, Vec2::Zero(), Vec2(L, H));
  const double x = 0.5 + (d * d + R1 * R1 - R2 * R2) / (2. * d);
  EXPECT_NEAR(v.area[0], x * H, 1e-12);
  EXPECT_NEAR(v.area[1], (L - x) * H, 1e-12);
}

TEST(Voronoi, DepositedSampleTilesTheBox)
{
  SampleSpec spec;
  spec.n_grains = 400;
  spec.seed     = 7;
  const DiskSample s  = deposit(spec);
  const Vec2       lo = Vec2::Zero(), hi(s.width, s.height);
  const VoronoiCells v = radical_voronoi(s.centres, s.radii, lo, hi);
  EXPECT_NEAR(v.total / (s.width * s.height), 1., 1e-12);
  for (unsigned i = 0; i < s.radii.size(); ++i)
    EXPECT_GT(v.area[i], M_PI * s.radii[i] * s.radii[i]) << "grain " << i;
}
