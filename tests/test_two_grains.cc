// Two deformable grains side by side, squeezed between two velocity-driven walls
// (frictionless, nu = 0.4999), node-to-segment contact in both directions; fixed top and
// bottom walls touch both grains so that the two-grain chain cannot buckle sideways. References:
//  * statics: at rest, the force the left wall takes, the force between the grains and the
//    force on the right wall are equal (a chain of two bodies), within 1 %;
//  * the contact law: no node of one grain inside the other beyond 1e-3 d, no inverted
//    element, the area of each grain kept within 0.1 % (incompressible);
//  * the force's magnitude against a stiffness reference that does not use node-to-segment
//    contact: the two mirror-image grains meet on their plane of symmetry, which a frictionless
//    rigid wall replaces exactly, so each is one grain squeezed by the same wall displacement
//    against a fixed wall (node-to-wall contact). The two forces agree within 2 % (measured
//    2026-12-18: 86.58 against 87.35 N/m, the pair 0.9 % softer: a discrete plane of facets).
#include <softgrains/contact/node_detection.h>
#include <softgrains/drivers/compaction_driver.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace softgrains;

namespace
{
const double R = 0.5e-3, E = 1e7, h = 1e-5;

/// The two grains between the four walls; their facets face the walls and each other, so the
/// boundary nodes of the two grains face each other in pairs (mirror images); grain 1 is
/// turned further by `offset` of a facet.
void build_pair(Scene &s, double offset = 0.)
{
  s.materials = MaterialTable({Material{1000., 0.}}, FrictionRule::geometric, 0.);
  const auto t = MeshTemplate::load(std::string(SOFTGRAINS_SOURCE_DIR) + "/meshes/disk_q192.msh");
  const double turn = M_PI / t->boundary.size(); // facets face the walls and each other
  s.deformable.emplace_back(t, 0, Vec2(R, R), R, 0, NeoHookean::from_young_poisson(E, 0.4999), 1000.,
                            choose_factorisation(t->n_dofs()), turn);
  s.deformable.emplace_back(t, 1, Vec2(3. * R + 1e-6, R), R, 0, NeoHookean::from_young_poisson(E, 0.4999), 1000.,
                            choose_factorisation(t->n_dofs()), turn + offset * 2. * turn);
  add_box_walls(s, 4. * R + 1e-6, 2. * R, WallMode::velocity, 0.); // top and bottom walls keep the chain straight
  s.finalize();
}
} // namespace

TEST(TwoGrains, NodeToSegmentForceChain)
{
  Scene s;
  build_pair(s);
  MoreauJean mj(s, TimeSettings{h, 1., 0.02 * R}, NlgsSettings{1e-7, 1e-6, 5000}, NewtonSettings{1e-8, 30, 8});
  // Left (wall 3) and right (wall 1) walls move in by 2 % of the diameter each, then hold.
  s.walls[1].speed = s.walls[3].speed = 0.02 * 2 * R / (100 * h);
  for (int k = 0; k < 100; ++k)
    mj.step();
  s.walls[1].speed = s.walls[3].speed = 0.;
  for (int k = 0; k < 300; ++k)
    mj.step();
  double f_left = 0., f_right = 0., f_between = 0.;
  const double hh = mj.last_step_size();
  for (const NodeContact &c : mj.node_contacts())
    {
      const Vec2 f = (c.rn * c.n + c.rt * c.t) / hh; // on grain c.ga
      if (c.target == NodeContact::Target::segment)
        f_between += (c.ga == 0 ? -f.x() : f.x()) * 0.5; // each direction counts half of the pair
      else if (c.b == s.wall_body(3))
        f_left += f.x();
      else if (c.b == s.wall_body(1))
        f_right -= f.x();
    }
  // Two-sided node-to-segment: each grain's nodes push on the other; the pair force is the sum
  // over both directions on one grain, which is what f_between (halves of the two
  // directions, signed on grain 1 pushing right) accumulates twice.
  f_between *= 2.;
  std::printf("forces per unit thickness: left wall %.6e, between grains %.6e, right wall %.6e N/m; cuts %lu\n", f_left,
              f_between, f_right, mj.step_cuts());
  EXPECT_GT(f_left, 0.);
  EXPECT_NEAR(f_right / f_left, 1., 0.01);
  EXPECT_NEAR(f_between / f_left, 1., 0.01);

  // The stiffness reference: one grain, the same left-wall displacement, a fixed wall on the
  // plane of symmetry (x = 2R + the half gap).
  Scene one;
  one.materials = s.materials;
  one.deformable.push_back(s.deformable.front());
  {
    DeformableGrain &g = one.deformable.front();
    g.u.setZero(), g.v.setZero();
  }
  add_box_walls(one, 2. * R + 0.5e-6, 2. * R, WallMode::velocity, 0.);
  one.finalize();
  MoreauJean single(one, TimeSettings{h, 1., 0.02 * R}, NlgsSettings{1e-7, 1e-6, 5000}, NewtonSettings{1e-8, 30, 8});
  one.walls[3].speed = 0.02 * 2 * R / (100 * h);
  for (int k = 0; k < 100; ++k)
    single.step();
  one.walls[3].speed = 0.;
  for (int k = 0; k < 300; ++k)
    single.step();
  double f_plane = 0.;
  for (const NodeContact &c : single.node_contacts())
    if (c.target == NodeContact::Target::rigid && c.b == one.wall_body(1))
      f_plane -= ((c.rn * c.n + c.rt * c.t) / single.last_step_size()).x();
  std::printf("stiffness reference: one grain against the symmetry plane %.6e N/m (ratio %.5f)\n", f_plane, f_between / f_plane);
  EXPECT_NEAR(f_between / f_plane, 1., 0.02);
  // Penetration of nodes into the other grain: signed distance of every boundary node of one
  // grain to the other's polygon (negative = inside), via the detection itself.
  double worst = 0.;
  for (const NodeContact &c : mj.node_contacts())
    if (c.target == NodeContact::Target::segment)
      {
        const DeformableGrain &A = s.deformable[c.ga], &B = s.deformable[c.b];
        const Vec2 q0 = B.position(c.node0), q1 = B.position(c.node1);
        const Vec2 e  = (q1 - q0).normalized();
        worst = std::min(worst, (A.position(c.node) - q0).dot(Vec2(e.y(), -e.x())));
      }
  EXPECT_GT(worst, -1e-3 * 2 * R);
  for (const DeformableGrain &g : s.deformable)
    {
      const auto ev = g.state();
      EXPECT_FALSE(ev.inverted);
      EXPECT_GT(ev.J_min, 0.);
      EXPECT_LT(std::abs(ev.area / (M_PI * R * R) - 1.), 1e-3);
    }
}

// Grain 1 turned by 6 % of a facet: each boundary node of one grain faces a node of the other
// at an offset of about 0.06 of a segment, so the two directions of node-to-segment give pairs
// of nearly identical rows (docs/design.md, "Mutual node-to-segment pairs"). Gauss-Seidel finds
// the split between them only slowly; link_mutual_pairs and the 2x2 solve of each pair in the
// NLGS take that work away. Measured when written: 9274 sweeps with the pairs separate, 3239
// with the pairs solved together, the right wall's force 86.27210 and 86.27242 N/m
// (86.27164 both with a maximum norm of 1e-8).
TEST(TwoGrains, MutualPairsSolvedTogether)
{
  struct Run
  {
    unsigned      most_pairs = 0;
    unsigned long sweeps = 0, capped = 0;
    double        f_right = 0.;
  };
  auto run = [](bool mutual_pairs) {
    Scene s;
    build_pair(s, 0.06);
    NlgsSettings nlgs{1e-7, 1e-6, 50000};
    nlgs.mutual_pairs = mutual_pairs;
    MoreauJean mj(s, TimeSettings{h, 1., 0.02 * R}, nlgs, NewtonSettings{1e-8, 30, 8});
    s.walls[1].speed = s.walls[3].speed = 0.02 * 2 * R / (100 * h);
    Run r;
    for (int k = 0; k < 200; ++k)
      {
        if (k == 100)
          s.walls[1].speed = s.walls[3].speed = 0.;
        mj.step();
        unsigned pairs = 0;
        for (const NodeContact &c : mj.node_contacts())
          pairs += (c.mate != 0);
        r.most_pairs = std::max(r.most_pairs, pairs / 2);
      }
    r.sweeps = mj.total_sweeps(), r.capped = mj.capped_steps();
    for (const NodeContact &c : mj.node_contacts())
      if (c.target == NodeContact::Target::rigid && c.b == s.wall_body(1))
        r.f_right -= (c.rn * c.n.x() + c.rt * c.t.x()) / mj.last_step_size();
    // Pairs are linked both ways, between a segment contact of A on B and one of B on A.
    const auto &nc = mj.node_contacts();
    for (std::size_t i = 0; i < nc.size(); ++i)
      if (nc[i].mate != 0)
        {
          const NodeContact &m = nc[nc[i].mate - 1];
          EXPECT_EQ(m.mate, i + 1);
          EXPECT_EQ(m.ga, nc[i].b);
          EXPECT_EQ(m.b, nc[i].ga);
        }
    std::printf("pairs %s: mutual pairs (most in a step) %u, NLGS sweeps %lu, capped steps %lu, right wall %.6e N/m\n",
                mutual_pairs ? "linked" : "separate", r.most_pairs, r.sweeps, r.capped, r.f_right);
    return r;
  };
  const Run separate = run(false), linked = run(true);
  EXPECT_GE(linked.most_pairs, 2u);
  EXPECT_EQ(linked.capped, 0u);
  EXPECT_LT(linked.sweeps, separate.sweeps / 2);
  // The same statics to well below the NLGS tolerances' effect (1e-6 max norm).
  EXPECT_NEAR(linked.f_right / separate.f_right, 1., 1e-5);
}

// Two grains squashed into squares of the same area, side by side in a box that they fill:
// their bottom (and top) sides lie on the wall's line and meet at a point, A's corner node on
// B's corner node. A's corner lies on the line of B's bottom side too (gap 0), but there the
// surfaces do not face each other: that contact's normal is the wall's, the same as its mirror
// contact's, so the two have opposite rows, and in the 1500-grain frictionless run at P/E 0.5
// the NLGS drove such pairs' impulses to 150 and 1e4 times the mean impulse at its sweep cap,
// every Newton iteration (docs/design.md, "Facing test"). The detection must take the side instead.
TEST(TwoGrains, FlattenedCornersOnAWall)
{
  const double a = R * std::sqrt(M_PI) / 2.; // half side of the square of area pi R^2
  Scene        s;
  s.materials = MaterialTable({Material{1000., 0.}}, FrictionRule::geometric, 0.);
  const auto t = MeshTemplate::load(std::string(SOFTGRAINS_SOURCE_DIR) + "/meshes/disk_q20.msh"); // 8 boundary nodes
  for (unsigned g = 0; g < 2; ++g)
    {
      const Vec2 c((2 * g + 1) * a, a);
      s.deformable.emplace_back(t, g, c, R, 0, NeoHookean::from_young_poisson(E, 0.49), 1000.,
                                choose_factorisation(t->n_dofs()));
      DeformableGrain &grain = s.deformable.back();
      double           r_max = 0.;
      for (unsigned n = 0; n < t->n_nodes(); ++n)
        r_max = std::max(r_max, (grain.reference(n) - c).norm());
      // Each circle of radius r about the centre onto the square of half side r (a / r_max).
      for (unsigned n = 0; n < t->n_nodes(); ++n)
        {
          const Vec2   X = (grain.reference(n) - c) / r_max;
          const double m = X.cwiseAbs().maxCoeff();
          const Vec2   target = m > 0. ? Vec2(c + a * X * (X.norm() / m)) : c;
          grain.u.segment<2>(2 * n) = target - grain.reference(n);
        }
    }
  add_box_walls(s, 4. * a, 2. * a, WallMode::velocity, 0.);
  s.finalize();

  std::vector<NodeContact> nc;
  detect_node_contacts(s, 0.02 * R, nc);
  unsigned corners = 0;
  for (const NodeContact &c : nc)
    {
      if (c.target != NodeContact::Target::segment)
        continue;
      const DeformableGrain &A = s.deformable[c.ga];
      const Vec2             p = A.position(c.node);
      // Every segment contact faces: the node's outward normal (chord of its neighbours) opposes n.
      const auto &bd = A.mesh().boundary;
      const auto  i  = std::size_t(A.mesh().boundary_slot[c.node]);
      const Vec2  chord = A.position(bd[(i + 1) % bd.size()]) - A.position(bd[(i + bd.size() - 1) % bd.size()]);
      EXPECT_LT(Vec2(chord.y(), -chord.x()).dot(c.n), 0.) << "grain " << c.ga << " node " << c.node;
      if (std::abs(p.x() - 2. * a) < 1e-9 * R && (std::abs(p.y()) < 1e-9 * R || std::abs(p.y() - 2. * a) < 1e-9 * R))
        {
          ++corners; // the corner nodes on the walls' lines: the contact across the grains' sides
          EXPECT_NEAR(std::abs(c.n.x()), 1., 1e-12) << "grain " << c.ga << " node " << c.node << " n " << c.n.transpose();
        }
      if (c.mate != 0)
        {
          EXPECT_LT(c.n.dot(nc[c.mate - 1].n), 0.);
        }
    }
  EXPECT_EQ(corners, 4u); // bottom and top corner of each grain, on the other's side

  // The contact problem of a step from this (prestressed) state converges, with no impulse far
  // beyond the others: the flattened squares push on the walls and each other, nothing more.
  MoreauJean mj(s, TimeSettings{h, 1., 0.02 * R}, NlgsSettings{1e-6, 1e-4, 3000}, NewtonSettings{1e-8, 30, 8});
  for (int k = 0; k < 3; ++k)
    mj.step();
  EXPECT_EQ(mj.capped_steps(), 0u);
  // Measured when written: 188 sweeps for the three steps; 27844 without the facing test, whose
  // corner contacts took the walls' normal (the assertions above fail then too).
  EXPECT_LT(mj.total_sweeps(), 3000u);
  double sum = 0., most = 0.;
  unsigned active = 0;
  for (const NodeContact &c : mj.node_contacts())
    if (c.rn > 0.)
      sum += c.rn, most = std::max(most, c.rn), ++active;
  ASSERT_GT(active, 0u);
  std::printf("flattened corners: %u active node contacts, largest impulse %.3g times the mean, %lu NLGS sweeps\n", active,
              most / (sum / active), mj.total_sweeps());
  EXPECT_LT(most / (sum / active), 20.);
}
