// Geometric deposition: checks the geometric promises of the algorithm, against exact
// pairwise distances (the independent reference): no two disks touch (every gap at least the
// inflation gap * (r_i + r_j) minus round-off), none touches a wall, every disk inside the
// box, the same seed gives the same sample, and the packing is dense: a random (loose)
// deposition of 2D disks is near phi = 0.80 (Visscher & Bolsterli 1972 report 0.82 for equal
// disks); inflated radii lower it slightly, so we require 0.72 < phi < 0.86 in the bulk.
#include <softgrains/observables/geometry.h>
#include <softgrains/scene/sample_generation.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace softgrains;

TEST(SampleGeneration, DenseNotTouchingDeterministic)
{
  for (SizeDistribution dist : {SizeDistribution::uniform, SizeDistribution::bidisperse})
    {
      SampleSpec spec;
      spec.n_grains       = 600;
      spec.distribution   = dist;
      spec.dispersion     = 0.2;
      spec.deposition_gap = 0.01;
      spec.seed           = 7;
      const DiskSample s  = deposit(spec);
      ASSERT_EQ(s.centres.size(), spec.n_grains);
      double area = 0., min_rel_gap = 1e9;
      for (unsigned i = 0; i < s.radii.size(); ++i)
        {
          const Vec2 &x = s.centres[i];
          const double r = s.radii[i];
          area += M_PI * r * r;
          EXPECT_GE(x.x() - r, spec.deposition_gap * r * 0.999) << "left wall";
          EXPECT_LE(x.x() + r, s.width - spec.deposition_gap * r * 0.999) << "right wall";
          EXPECT_GE(x.y() - r, spec.deposition_gap * r * 0.999) << "floor";
          EXPECT_LE(x.y() + r, s.height + 1e-15);
          for (unsigned j = i + 1; j < s.radii.size(); ++j)
            {
              const double gap = (x - s.centres[j]).norm() - r - s.radii[j];
              min_rel_gap = std::min(min_rel_gap, gap / (r + s.radii[j]));
            }
        }
      EXPECT_GE(min_rel_gap, spec.deposition_gap * 0.999);
      // Bulk: a window two mean diameters away from the walls and below the rough top.
      const double m = 2. * spec.mean_diameter;
      const Vec2   lo(m, m), hi(s.width - m, s.height - 3. * m);
      double       inside = 0.;
      for (unsigned i = 0; i < s.radii.size(); ++i)
        inside += disk_rectangle_area(s.centres[i], s.radii[i], lo, hi);
      const double phi = inside / (hi - lo).prod();
      EXPECT_GT(phi, 0.72);
      EXPECT_LT(phi, 0.86);
      std::printf("distribution %d: phi after deposition = %.4f, box %.4g x %.4g\n", int(dist), phi, s.width,
                  s.height);
      const DiskSample again = deposit(spec);
      for (unsigned i = 0; i < s.radii.size(); ++i)
        ASSERT_EQ(again.centres[i], s.centres[i]) << "deterministic for a seed";
    }
}
