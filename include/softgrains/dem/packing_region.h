#pragma once
// Packing fraction of a settled sphere packing away from its walls and its free surface (seed 003:
// compression in a box with a floor, pouring into a cylinder; seed 000: deposition). The region is
// a horizontal slab z_lo <= z <= z_hi over the domain's x, y extent (periodic or not), or, with
// radius > 0, a vertical cylinder about (centre_x, centre_y), or, with half_x, half_y > 0, the
// rectangle of those half sides about it.
//
// The solid volume inside is measured exactly along z and sampled in x, y: vertical lines on a
// square grid of spacing <= `spacing` (an exact divisor of a periodic side), on each line the
// chords of the spheres clipped to the slab, a clump's spheres united (a clump's bumps overlap its
// core), two bodies' overlaps counted twice as in sum V_i / V. The region's area is the same lines'
// count times the cell area, so the sampling of the area and of the spheres' cross-sections share
// their discretisation. The error falls with the spacing (test_dem_deposition: a lattice at d/20
// within 1e-3).
#include <softgrains/dem/domain.h>
#include <softgrains/dem/particles.h>

#include <cmath>
#include <utility>
#include <vector>

namespace softgrains
{
class DemStepper;

struct PackingRegion
{
  double z_lo = 0., z_hi = 0.;
  double radius = 0.;                ///< > 0: inside the cylinder of this radius about the centre
  double half_x = 0., half_y = 0.;   ///< > 0 (and radius 0): inside this rectangle about the centre
  double centre_x = 0., centre_y = 0.;
  /// Whether (x, y) is inside the region's x, y extent (the domain's: always).
  bool inside_xy(double x, double y) const
  {
    const double dx = x - centre_x, dy = y - centre_y;
    if (radius > 0.)
      return dx * dx + dy * dy < radius * radius;
    if (half_x > 0.)
      return std::abs(dx) < half_x && std::abs(dy) < half_y;
    return true;
  }
};

/// Solid volume fraction in the slabs [z_edges[k], z_edges[k+1]] of the region's x, y extent
/// (z_lo, z_hi of the region unused); one value per slab.
std::vector<double> packing_profile(const Particles &p, const Domain &d, const PackingRegion &r,
                                    const std::vector<double> &z_edges, double spacing);

/// Solid volume fraction of the region.
double packing_fraction(const Particles &p, const Domain &d, const PackingRegion &r, double spacing);

/// Height of the free surface: over square columns of side `column` whose centres are inside the
/// region's x, y extent, the median of the highest sphere top (z + R) in each column that holds a
/// sphere centre. A loose sphere on top moves one column's value only.
double free_surface_height(const Particles &p, const Domain &d, const PackingRegion &r, double column);

/// Contacts per body among the bodies whose centres are in the region (contacts with bodies
/// outside it counted, with walls not), and their number: {Z, bodies}.
std::pair<double, unsigned> region_coordination(const Particles &p, const Domain &d, const DemStepper &st,
                                                const PackingRegion &r);
} // namespace softgrains
