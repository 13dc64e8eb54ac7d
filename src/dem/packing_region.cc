#include <softgrains/dem/dem_stepper.h>
#include <softgrains/dem/packing_region.h>
#include <softgrains/dem/sphere_observables.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace softgrains
{
namespace
{
/// The x, y grid of the region: n[k] cells of side h[k] from o[k] (a periodic side divided exactly),
/// and which cells' centres are inside the region.
struct LineGrid
{
  int               n[2] = {1, 1};
  double            h[2] = {1., 1.}, o[2] = {0., 0.};
  bool              periodic[2] = {false, false};
  std::vector<char> inside;
  unsigned          n_inside = 0;

  LineGrid(const Domain &d, const PackingRegion &r, double spacing)
  {
    if (!(spacing > 0.))
      throw std::invalid_argument("packing region: the spacing must be > 0");
    for (int k = 0; k < 2; ++k)
      {
        double       lo = d.lo[k], L = d.L[k];
        const double half = r.radius > 0. ? r.radius : r.half_x > 0. ? (k == 0 ? r.half_x : r.half_y) : 0.;
        periodic[k]       = d.periodic[k] && !(half > 0.);
        if (half > 0.)
          {
            lo = (k == 0 ? r.centre_x : r.centre_y) - half;
            L  = 2. * half;
          }
        n[k] = std::max(1, static_cast<int>(std::ceil(L / spacing)));
        h[k] = L / n[k];
        o[k] = lo;
      }
    inside.assign(static_cast<std::size_t>(n[0]) * n[1], 1);
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i)
        inside[static_cast<std::size_t>(j) * n[0] + i] = r.inside_xy(o[0] + (i + 0.5) * h[0], o[1] + (j + 0.5) * h[1]);
    n_inside = static_cast<unsigned>(std::count(inside.begin(), inside.end(), 1));
  }
  /// The cell of column index i along axis k (wrapped when periodic), -1 outside.
  int index(int k, int i) const
  {
    if (periodic[k])
      return ((i % n[k]) + n[k]) % n[k];
    return i >= 0 && i < n[k] ? i : -1;
  }
  double area() const { return n_inside * h[0] * h[1]; }
};

struct Chord
{
  long   line;
  double a, b;
};
} // namespace

std::vector<double> packing_profile(const Particles &p, const Domain &d, const PackingRegion &r,
                                    const std::vector<double> &z_edges, double spacing)
{
  const LineGrid g(d, r, spacing);
  std::vector<double> solid(z_edges.size() > 1 ? z_edges.size() - 1 : 0, 0.);
  if (solid.empty() || g.n_inside == 0)
    return solid;
  const double       zmin = z_edges.front(), zmax = z_edges.back();
  std::vector<Chord> chords;
  auto add_interval = [&](double a, double b) { // [a, b] clipped into the slabs
    a = std::max(a, zmin);
    b = std::min(b, zmax);
    if (!(b > a))
      return;
    auto k = static_cast<std::size_t>(std::upper_bound(z_edges.begin(), z_edges.end(), a) - z_edges.begin());
    for (k = k == 0 ? 0 : k - 1; k < solid.size() && z_edges[k] < b; ++k)
      solid[k] += std::min(b, z_edges[k + 1]) - std::max(a, z_edges[k]);
  };
  for (unsigned body = 0; body < p.n_bodies(); ++body)
    {
      chords.clear();
      for (unsigned s = p.first_sphere[body]; s < p.first_sphere[body] + p.sphere_count[body]; ++s)
        {
          const Vec3   x = d.wrap(p.sphere_x[s]);
          const double R = p.radius[s];
          if (x.z() + R < zmin || x.z() - R > zmax)
            continue;
          const int i0 = static_cast<int>(std::floor((x.x() - R - g.o[0]) / g.h[0])),
                    i1 = static_cast<int>(std::floor((x.x() + R - g.o[0]) / g.h[0])),
                    j0 = static_cast<int>(std::floor((x.y() - R - g.o[1]) / g.h[1])),
                    j1 = static_cast<int>(std::floor((x.y() + R - g.o[1]) / g.h[1]));
          for (int j = j0; j <= j1; ++j)
            {
              const int jj = g.index(1, j);
              if (jj < 0)
                continue;
              const double dy = g.o[1] + (j + 0.5) * g.h[1] - x.y();
              for (int i = i0; i <= i1; ++i)
                {
                  const int ii = g.index(0, i);
                  if (ii < 0)
                    continue;
                  const long   line = static_cast<long>(jj) * g.n[0] + ii;
                  const double dx = g.o[0] + (i + 0.5) * g.h[0] - x.x(), c2 = R * R - dx * dx - dy * dy;
                  if (c2 <= 0. || !g.inside[line])
                    continue;
                  const double c = std::sqrt(c2);
                  chords.push_back({line, x.z() - c, x.z() + c});
                }
            }
        }
      if (p.sphere_count[body] > 1) // a clump: the union of its spheres' chords on each line
        {
          std::sort(chords.begin(), chords.end(),
                    [](const Chord &u, const Chord &v) { return u.line != v.line ? u.line < v.line : u.a < v.a; });
          for (std::size_t k = 0; k < chords.size();)
            {
              double a = chords[k].a, b = chords[k].b;
              std::size_t m = k + 1;
              for (; m < chords.size() && chords[m].line == chords[k].line && chords[m].a <= b; ++m)
                b = std::max(b, chords[m].b);
              add_interval(a, b);
              k = m;
            }
        }
      else
        for (const Chord &c : chords)
          add_interval(c.a, c.b);
    }
  const double cell = g.h[0] * g.h[1], area = g.area();
  for (std::size_t k = 0; k < solid.size(); ++k)
    solid[k] = solid[k] * cell / (area * (z_edges[k + 1] - z_edges[k]));
  return solid;
}

double packing_fraction(const Particles &p, const Domain &d, const PackingRegion &r, double spacing)
{
  if (!(r.z_hi > r.z_lo))
    return 0.;
  return packing_profile(p, d, r, {r.z_lo, r.z_hi}, spacing)[0];
}

double free_surface_height(const Particles &p, const Domain &d, const PackingRegion &r, double column)
{
  const LineGrid      g(d, r, column);
  std::vector<double> top(g.inside.size(), -1e300);
  for (unsigned s = 0; s < p.n_spheres(); ++s)
    {
      const Vec3 x = d.wrap(p.sphere_x[s]);
      const int  i = g.index(0, static_cast<int>(std::floor((x.x() - g.o[0]) / g.h[0]))),
                j = g.index(1, static_cast<int>(std::floor((x.y() - g.o[1]) / g.h[1])));
      if (i < 0 || j < 0)
        continue;
      double &t = top[static_cast<std::size_t>(j) * g.n[0] + i];
      t         = std::max(t, x.z() + p.radius[s]);
    }
  std::vector<double> h;
  for (std::size_t c = 0; c < top.size(); ++c)
    if (g.inside[c] && top[c] > -1e300)
      h.push_back(top[c]);
  if (h.empty())
    return 0.;
  std::nth_element(h.begin(), h.begin() + h.size() / 2, h.end());
  return h[h.size() / 2];
}

std::pair<double, unsigned> region_coordination(const Particles &p, const Domain &d, const DemStepper &st,
                                                const PackingRegion &r)
{
  std::vector<char> in(p.n_bodies(), 0);
  unsigned          n = 0;
  for (unsigned b = 0; b < p.n_bodies(); ++b)
    {
      const Vec3 x = d.wrap(p.x[b]);
      in[b]        = x.z() >= r.z_lo && x.z() <= r.z_hi && r.inside_xy(x.x(), x.y());
      n += in[b];
    }
  unsigned ends = 0;
  for (const auto &[a, b] : touching_bodies(p, d, st))
    ends += in[a] + in[b];
  return {n ? double(ends) / n : 0., n};
}
} // namespace softgrains
