#include <softgrains/contact/node_detection.h>

#include <algorithm>

namespace softgrains
{
void detect_node_contacts(const Scene &scene, double alert, std::vector<NodeContact> &out)
{
  out.clear();
  for (unsigned g = 0; g < scene.deformable.size(); ++g)
    {
      const DeformableGrain &grain = scene.deformable[g];
      const auto            &bnd   = grain.mesh().boundary;
      Vec2                   lo = grain.position(bnd[0]), hi = lo;
      for (unsigned a : bnd)
        lo = lo.cwiseMin(grain.position(a)), hi = hi.cwiseMax(grain.position(a));
      for (unsigned a : bnd)
        {
          const Vec2 x = grain.position(a);
          for (unsigned w = 0; w < scene.walls.size(); ++w)
            {
              const double gap = scene.wall_distance(w, x);
              if (gap >= alert)
                continue;
              NodeContact c;
              c.ga     = g;
              c.node   = a;
              c.target = NodeContact::Target::rigid;
              c.b      = scene.wall_body(w);
              c.n      = scene.walls[w].normal;
              c.t      = Vec2(-c.n.y(), c.n.x());
              c.point  = x;
              c.gap    = gap;
              c.mu     = scene.materials.wall_mu();
              out.push_back(c);
            }
          for (unsigned i = 0; i < scene.n_grains(); ++i)
            {
              const Vec2   xc = scene.position(i);
              const double R  = scene.grains[i].radius;
              if (xc.x() + R + alert < lo.x() || xc.x() - R - alert > hi.x() || xc.y() + R + alert < lo.y() ||
                  xc.y() - R - alert > hi.y())
                continue;
              const Vec2   d    = x - xc;
              const double dist = d.norm();
              if (dist - R >= alert || dist == 0.)
                continue;
              NodeContact c;
              c.ga     = g;
              c.node   = a;
              c.target = NodeContact::Target::rigid;
              c.b      = i;
              c.n      = d / dist;
              c.t      = Vec2(-c.n.y(), c.n.x());
              c.point  = xc + R * c.n;
              c.gap    = dist - R;
              c.mu     = scene.materials.mu(grain.material(), scene.grains[i].material);
              out.push_back(c);
            }
        }
    }
  std::sort(out.begin(), out.end(), [](const NodeContact &x, const NodeContact &y) { return x.key() < y.key(); });
}
} // namespace softgrains
