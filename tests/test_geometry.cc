// Disk–rectangle intersection area, against independent references: the full disk area,
// half and quarter disks (exact), and a brute-force lattice count (error ~1e-4 relative at
// 2000^2 points, so 1e-3 tolerance) for random cuts.
#include <softgrains/observables/geometry.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace softgrains;

TEST(Geometry, DiskRectangleArea)
{
  const double r = 1.3;
  EXPECT_NEAR(disk_rectangle_area(Vec2(0, 0), r, Vec2(-5, -5), Vec2(5, 5)), M_PI * r * r, 1e-12);
  EXPECT_NEAR(disk_rectangle_area(Vec2(0, 0), r, Vec2(0, -5), Vec2(5, 5)), 0.5 * M_PI * r * r, 1e-12);
  EXPECT_NEAR(disk_rectangle_area(Vec2(0, 0), r, Vec2(-5, 0), Vec2(0, 5)), 0.25 * M_PI * r * r, 1e-12);
  EXPECT_NEAR(disk_rectangle_area(Vec2(3, 3), r, Vec2(-1, -1), Vec2(1, 1)), 0., 1e-15);
  std::mt19937                           rng(3);
  std::uniform_real_distribution<double> U(-1.5, 1.5);
  for (int k = 0; k < 6; ++k)
    {
      Vec2 lo(U(rng), U(rng)), hi(U(rng), U(rng));
      if (lo.x() > hi.x()) std::swap(lo.x(), hi.x());
      if (lo.y() > hi.y()) std::swap(lo.y(), hi.y());
      const int n = 2000;
      long      in = 0;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          {
            const double x = lo.x() + (i + 0.5) * (hi.x() - lo.x()) / n, y = lo.y() + (j + 0.5) * (hi.y() - lo.y()) / n;
            in += (x * x + y * y < r * r);
          }
      const double ref = double(in) / (double(n) * n) * (hi - lo).prod();
      EXPECT_NEAR(disk_rectangle_area(Vec2(0, 0), r, lo, hi), ref, 1e-3 * std::max(ref, 0.01));
    }
}
