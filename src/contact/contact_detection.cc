#include <softgrains/contact/contact_detection.h>

#include <algorithm>
#include <cmath>

namespace softgrains
{
namespace
{
void set_frame(Contact &c, const Vec2 &n)
{
  c.n = n;
  c.t = Vec2(-n.y(), n.x());
}
} // namespace

void ContactDetector::detect(const Scene &scene, std::vector<Contact> &out)
{
  out.clear();
  const unsigned N = scene.n_grains();
  if (N == 0)
    return;

  // Broad phase: cells of side >= 2 r_max + alert, so a pair within the alert distance always
  // lies in neighbouring cells.
  double r_max = 0.;
  Vec2   lo    = scene.position(0), hi = lo;
  for (unsigned i = 0; i < N; ++i)
    {
      r_max = std::max(r_max, scene.grains[i].radius);
      lo    = lo.cwiseMin(scene.position(i));
      hi    = hi.cwiseMax(scene.position(i));
    }
  const double   cell = 2. * r_max + alert_;
  const unsigned nx   = std::max(1u, unsigned((hi.x() - lo.x()) / cell) + 1);
  const unsigned ny   = std::max(1u, unsigned((hi.y() - lo.y()) / cell) + 1);
  cell_of_.resize(N);
  cell_start_.assign(nx * ny + 1, 0);
  items_.resize(N);
  for (unsigned i = 0; i < N; ++i)
    {
      const Vec2     x  = scene.position(i);
      const unsigned cx = std::min(nx - 1, unsigned((x.x() - lo.x()) / cell));
      const unsigned cy = std::min(ny - 1, unsigned((x.y() - lo.y()) / cell));
      cell_of_[i]       = cy * nx + cx;
      ++cell_start_[cell_of_[i] + 1];
    }
  for (unsigned c = 0; c < nx * ny; ++c)
    cell_start_[c + 1] += cell_start_[c];
  {
    std::vector<unsigned> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (unsigned i = 0; i < N; ++i)
      items_[fill[cell_of_[i]]++] = i;
  }

  // Narrow phase, disk–disk: each pair once (j > i), n from j to i.
  for (unsigned i = 0; i < N; ++i)
    {
      const Vec2   xi = scene.position(i);
      const double ri = scene.grains[i].radius;
      const int    cx = cell_of_[i] % nx, cy = cell_of_[i] / nx;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          {
            const int x = cx + dx, y = cy + dy;
            if (x < 0 || y < 0 || x >= int(nx) || y >= int(ny))
              continue;
            const unsigned c = y * nx + x;
            for (unsigned k = cell_start_[c]; k < cell_start_[c + 1]; ++k)
              {
                const unsigned j = items_[k];
                if (j <= i)
                  continue;
                const Vec2   d    = xi - scene.position(j);
                const double rj   = scene.grains[j].radius;
                const double dist = d.norm();
                const double gap  = dist - ri - rj;
                if (gap >= alert_ || dist == 0.)
                  continue;
                Contact ct;
                ct.a = i;
                ct.b = j;
                set_frame(ct, d / dist);
                ct.point = scene.position(j) + ct.n * (rj + 0.5 * gap);
                ct.gap   = gap;
                ct.mu    = scene.materials.mu(scene.grains[i].material, scene.grains[j].material);
                out.push_back(ct);
              }
          }
    }
  // Disk–wall.
  for (unsigned w = 0; w < scene.walls.size(); ++w)
    for (unsigned i = 0; i < N; ++i)
      {
        const double gap = scene.wall_distance(w, scene.position(i)) - scene.grains[i].radius;
        if (gap >= alert_)
          continue;
        Contact ct;
        ct.a = i;
        ct.b = scene.wall_body(w);
        // A line's normal; a segment's from its closest point to the centre (a face or an end).
        set_frame(ct, scene.wall_contact_normal(w, scene.position(i)));
        ct.point = scene.position(i) - ct.n * scene.grains[i].radius;
        ct.gap   = gap;
        ct.mu    = scene.wall_mu(w);
        out.push_back(ct);
      }
  std::sort(out.begin(), out.end(), [](const Contact &x, const Contact &y) { return x.key() < y.key(); });
}
} // namespace softgrains
