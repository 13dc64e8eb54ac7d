// CGAL's headers are heavy: this translation unit is the only one that includes them.
#include <softgrains/observables/voronoi.h>

#include <algorithm>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_2.h>
#include <CGAL/Regular_triangulation_vertex_base_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

namespace softgrains
{
namespace
{
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb0    = CGAL::Regular_triangulation_vertex_base_2<Kernel>;
using Vb     = CGAL::Triangulation_vertex_base_with_info_2<unsigned, Kernel, Vb0>;
using Fb     = CGAL::Regular_triangulation_face_base_2<Kernel>;
using Tds    = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using RT     = CGAL::Regular_triangulation_2<Kernel, Tds>;

/// Keeps the part of polygon `poly` where a.x <= b (Sutherland–Hodgman, one half-plane).
void clip(std::vector<Vec2> &poly, const Vec2 &a, double b)
{
  std::vector<Vec2> out;
  out.reserve(poly.size() + 1);
  for (std::size_t i = 0; i < poly.size(); ++i)
    {
      const Vec2 &p = poly[i], &q = poly[(i + 1) % poly.size()];
      const double fp = a.dot(p) - b, fq = a.dot(q) - b;
      if (fp <= 0.)
        out.push_back(p);
      if ((fp < 0. && fq > 0.) || (fp > 0. && fq < 0.))
        out.push_back(p + (fp / (fp - fq)) * (q - p));
    }
  poly.swap(out);
}

double polygon_area(const std::vector<Vec2> &poly)
{
  double a = 0.;
  for (std::size_t i = 0; i < poly.size(); ++i)
    a += cross(poly[i], poly[(i + 1) % poly.size()]);
  return 0.5 * a;
}
} // namespace

VoronoiCells radical_voronoi(const std::vector<Vec2> &centres, const std::vector<double> &radii, const Vec2 &lo,
                             const Vec2 &hi)
{
  const unsigned N = centres.size();
  std::vector<std::pair<RT::Weighted_point, unsigned>> points;
  points.reserve(N);
  for (unsigned i = 0; i < N; ++i)
    points.emplace_back(RT::Weighted_point(Kernel::Point_2(centres[i].x(), centres[i].y()), radii[i] * radii[i]), i);
  RT rt(points.begin(), points.end());

  std::vector<std::vector<unsigned>> neighbours(N);
  for (auto e = rt.finite_edges_begin(); e != rt.finite_edges_end(); ++e)
    {
      const unsigned i = e->first->vertex(RT::cw(e->second))->info(), j = e->first->vertex(RT::ccw(e->second))->info();
      neighbours[i].push_back(j);
      neighbours[j].push_back(i);
    }
  // The range constructor inserts in a spatial order drawn from CGAL's global random source,
  // so the edge order changes from call to call: clip in index order, and the areas are the
  // same to the last bit for the same input (a resumed run repeats the uninterrupted one).
  for (auto &nb : neighbours)
    std::sort(nb.begin(), nb.end());
  std::vector<char> present(N, 0);
  for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v)
    present[v->info()] = 1;

  VoronoiCells out;
  out.area.assign(N, 0.);
  for (unsigned i = 0; i < N; ++i)
    {
      if (!present[i]) // hidden: its disk lies in the union of the others' power cells
        continue;
      std::vector<Vec2> cell = {lo, Vec2(hi.x(), lo.y()), hi, Vec2(lo.x(), hi.y())};
      // Power bisector of i and j: |x - c_i|^2 - R_i^2 <= |x - c_j|^2 - R_j^2
      //   <=> 2 (c_j - c_i).x <= |c_j|^2 - |c_i|^2 - R_j^2 + R_i^2.
      for (unsigned j : neighbours[i])
        {
          const Vec2 &ci = centres[i], &cj = centres[j];
          clip(cell, 2. * (cj - ci),
               cj.squaredNorm() - ci.squaredNorm() - radii[j] * radii[j] + radii[i] * radii[i]);
          if (cell.empty())
            break;
        }
      out.area[i] = cell.size() >= 3 ? polygon_area(cell) : 0.;
      out.total += out.area[i];
    }
  return out;
}
} // namespace softgrains
