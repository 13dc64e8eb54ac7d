#include <softgrains/contact/node_detection.h>

#include <algorithm>
#include <cmath>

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
              c.mu     = scene.wall_mu(w);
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
  // Node-to-segment between deformable grains, both directions: every boundary node of A
  // against the closest boundary segment of B (projection inside the segment), signed gap
  // along B's outward normal. Pairs are screened by bounding boxes (O(G^2) for now).
  const unsigned G = scene.deformable.size();
  std::vector<Vec2> lo(G), hi(G);
  for (unsigned g = 0; g < G; ++g)
    {
      const DeformableGrain &grain = scene.deformable[g];
      lo[g] = hi[g] = grain.position(grain.mesh().boundary[0]);
      for (unsigned a : grain.mesh().boundary)
        lo[g] = lo[g].cwiseMin(grain.position(a)), hi[g] = hi[g].cwiseMax(grain.position(a));
    }
  // Candidate pairs by sort and sweep along x (the list is sorted by key at the end, so the
  // order in which pairs are visited does not matter): O(G log G + pairs) instead of G^2 box
  // tests, which were most of the detection time at 1500 grains.
  std::vector<unsigned> order(G);
  for (unsigned g = 0; g < G; ++g)
    order[g] = g;
  std::sort(order.begin(), order.end(), [&](unsigned x, unsigned y) { return lo[x].x() < lo[y].x(); });
  std::vector<std::pair<unsigned, unsigned>> pairs;
  for (unsigned i = 0; i < G; ++i)
    for (unsigned j = i + 1; j < G && lo[order[j]].x() <= hi[order[i]].x() + alert; ++j)
      {
        const unsigned P = order[i], Q = order[j];
        if (lo[P].y() > hi[Q].y() + alert || lo[Q].y() > hi[P].y() + alert)
          continue;
        pairs.emplace_back(P, Q);
        pairs.emplace_back(Q, P);
      }
  for (const auto &[A, B] : pairs)
    {
      const DeformableGrain &ga = scene.deformable[A], &gb = scene.deformable[B];
      const auto            &bb = gb.mesh().boundary;
      const double           mu = scene.materials.mu(ga.material(), gb.material());
      const auto &ab = ga.mesh().boundary;
      for (std::size_t i = 0; i < ab.size(); ++i)
        {
          const unsigned a = ab[i];
          const Vec2     p = ga.position(a);
          if ((p.array() < lo[B].array() - alert).any() || (p.array() > hi[B].array() + alert).any())
            continue;
          // A's outward normal at the node, from the chord of its two boundary neighbours
          // (counter-clockwise boundary), for the facing test below.
          const Vec2 chord = ga.position(ab[(i + 1) % ab.size()]) - ga.position(ab[(i + ab.size() - 1) % ab.size()]);
          const Vec2 n_a(chord.y(), -chord.x());
          double   best = HUGE_VAL, best_gap = 0., best_xi = 0.;
          unsigned best_k = 0;
          for (unsigned k = 0; k < bb.size(); ++k)
            {
              const Vec2   q0 = gb.position(bb[k]), q1 = gb.position(bb[(k + 1) % bb.size()]);
              const Vec2   e  = q1 - q0;
              const double L2 = e.squaredNorm();
              // A node on B's vertex (to round-off) belongs to both of its segments, not to neither.
              const double xi_raw = (p - q0).dot(e) / L2;
              if (xi_raw < -1e-12 || xi_raw > 1. + 1e-12)
                continue;
              const double xi = std::clamp(xi_raw, 0., 1.);
              const Vec2   n_out = Vec2(e.y(), -e.x()) / std::sqrt(L2); // boundary is counter-clockwise
              // Facing test: only a segment whose outward normal opposes the node's can touch it.
              // Two grains both flattened on a wall meet at a point of the wall's line, where A's
              // corner node lies on the line of B's segment along the wall (gap 0, normal into the
              // wall); that contact and its mirror have opposite rows, and the NLGS drove their
              // impulses up without bound along the null direction (docs/design.md, "Facing test").
              if (n_a.dot(n_out) >= 0.)
                continue;
              const double gap   = (p - q0).dot(n_out);
              if (std::abs(gap) < best)
                best = std::abs(gap), best_gap = gap, best_xi = xi, best_k = k;
            }
          // Penetrations deeper than a quarter of the grain are not this segment's business
          // (the node is on the far side of B).
          if (best == HUGE_VAL || best_gap >= alert || best_gap < -0.5 * gb.radius())
            continue;
          const Vec2 q0 = gb.position(bb[best_k]), q1 = gb.position(bb[(best_k + 1) % bb.size()]);
          const Vec2 e  = (q1 - q0).normalized();
          NodeContact c;
          c.ga     = A;
          c.node   = a;
          c.target = NodeContact::Target::segment;
          c.b      = B;
          c.node0  = bb[best_k];
          c.node1  = bb[(best_k + 1) % bb.size()];
          c.xi     = best_xi;
          c.n      = Vec2(e.y(), -e.x());
          c.t      = Vec2(-c.n.y(), c.n.x());
          c.point  = q0 + best_xi * (q1 - q0);
          c.gap    = best_gap;
          c.mu     = mu;
          out.push_back(c);
        }
    }
  std::sort(out.begin(), out.end(), [](const NodeContact &x, const NodeContact &y) { return x.key() < y.key(); });
  link_mutual_pairs(out);
}

void link_mutual_pairs(std::vector<NodeContact> &contacts)
{
  auto nearest = [](const NodeContact &c) { return c.xi < 0.5 ? c.node0 : c.node1; }; // nearer end of the segment
  for (NodeContact &c : contacts)
    c.mate = 0;
  for (std::size_t i = 0; i < contacts.size(); ++i)
    {
      NodeContact &c = contacts[i];
      if (c.target != NodeContact::Target::segment || c.ga > c.b)
        continue;
      // The partner: B's nearer node on a segment of A (keys are unique, the list is sorted).
      NodeContact probe;
      probe.ga     = c.b;
      probe.node   = nearest(c);
      probe.target = NodeContact::Target::segment;
      probe.b      = c.ga;
      const auto it = std::lower_bound(contacts.begin(), contacts.end(), probe.key(),
                                       [](const NodeContact &x, std::uint64_t k) { return x.key() < k; });
      // A mutual pair has opposed normals (nearly the same row); with equal normals the two rows
      // are opposite and the 2x2 problem is singular along r1 = r2 (the facing test in the
      // detection keeps such contacts out; this keeps them out of the pair solver regardless).
      if (it == contacts.end() || it->key() != probe.key() || nearest(*it) != c.node || c.n.dot(it->n) >= 0.)
        continue;
      c.mate   = std::uint32_t(it - contacts.begin()) + 1;
      it->mate = std::uint32_t(i + 1);
    }
}
} // namespace softgrains
