#pragma once
// Radical (power) Voronoi cells of the grains, clipped to the box (Cantor et al. 2020: the
// Voronoi strain eps_c,l = -ln(V_l / V_l,0)). The power distance of a point x to grain l is
// |x - c_l|^2 - R_l^2; the cell of l is where it is the smallest. Neighbours come from CGAL's
// regular triangulation (its edges are exactly the pairs of adjacent power cells); each cell is
// the box clipped by the bisecting half-planes of its neighbours.
#include <softgrains/core/types.h>

#include <vector>

namespace softgrains
{
struct VoronoiCells
{
  std::vector<double> area; ///< per grain, m^2; 0 for a grain whose cell is empty (hidden)
  double              total = 0.;
};

/// centres and radii of N grains inside the box [lo, hi].
VoronoiCells radical_voronoi(const std::vector<Vec2> &centres, const std::vector<double> &radii, const Vec2 &lo,
                             const Vec2 &hi);
} // namespace softgrains
