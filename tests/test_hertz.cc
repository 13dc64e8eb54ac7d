// Plane-strain Hertz contact (Johnson 1985, §4.3; ../shared/reference/README.md): a disk of
// radius R pressed between two rigid frictionless flats by a load P per unit length on each
// has a contact half-width a = sqrt(4 P R / (pi E*)), E* = E / (1 - nu^2), for a << R.
// Measured: one grain of disk_q3072 (128 boundary segments, node spacing 0.049 R) squeezed
// between two velocity-driven walls, then held at rest; P = sum of the nodal normal forces on
// the bottom wall. a from the second moment of those forces: for the Hertz pressure
// p = p0 sqrt(1 - x^2/a^2), int x^2 p / int p = a^2 / 4. Nodal forces of linear boundary
// elements are f_i = int N_i p, so sum f_i (x_i - xbar)^2 / P = a^2/4 + <(x - x_i)(x_{i+1} - x)>,
// and the interpolation term averages s^2/6 for node spacing s: a^2 = 4 (m2 - s^2/6).
// Tolerance 5 % (the issue's): the walls approach by 0.04 R each, a/R = 0.17, where the
// small-strain formula holds to a few percent, with 8 nodes in contact. The correction needs
// several nodes per half-width: on disk_q768 (64 segments, 4 nodes) it overcorrects by 20-37 %
// (docs/validation.md), which is why the test uses the finest boundary.
#include <softgrains/drivers/compaction_driver.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

using namespace softgrains;

namespace
{
struct HertzResult
{
  double P = 0., a = 0., a_hertz = 0., spacing = 0., J_min = 0.;
  unsigned nodes = 0;
};

HertzResult squeeze(const char *mesh, double nu, double approach)
{
  const double R = 0.5e-3, E = 1e7, h = std::getenv("H") ? std::atof(std::getenv("H")) : 2e-5;
  Scene        s;
  s.materials  = MaterialTable({Material{1000., 0.}}, FrictionRule::geometric, 0.);
  const auto t = MeshTemplate::load(std::string(SOFTGRAINS_SOURCE_DIR) + "/meshes/" + mesh + ".msh");
  // A facet faces each wall (the contact is centred between two nodes).
  s.deformable.emplace_back(t, 0, Vec2(2. * R, R), R, 0, NeoHookean::from_young_poisson(E, nu), 1000.,
                            choose_factorisation(t->n_dofs()), M_PI / t->boundary.size());
  add_box_walls(s, 4. * R, 2. * R, WallMode::velocity, 0.); // side walls out of reach
  s.finalize();
  MoreauJean mj(s, TimeSettings{h, 1., 0.02 * R}, NlgsSettings{1e-8, 1e-7, 20000}, NewtonSettings{1e-9, 30, 8, std::getenv("SHIFT") ? std::atof(std::getenv("SHIFT")) : 0.});
  const unsigned ramp = 10, hold = 20;
  s.walls[0].speed = s.walls[2].speed = approach * R / (ramp * h); // bottom and top move in
  for (unsigned k = 0; k < ramp; ++k)
    mj.step();
  s.walls[0].speed = s.walls[2].speed = 0.;
  for (unsigned k = 0; k < hold; ++k)
    mj.step();

  const DeformableGrain &g = s.deformable[0];
  std::vector<std::pair<double, double>> xf; // (x, f) on the bottom wall
  for (const NodeContact &c : mj.node_contacts())
    if (c.target == NodeContact::Target::rigid && c.b == s.wall_body(0) && c.rn > 0.)
      xf.emplace_back(g.position(c.node).x(), c.rn / mj.last_step_size());
  std::sort(xf.begin(), xf.end());
  HertzResult r;
  double      m1 = 0.;
  for (const auto &[x, f] : xf)
    r.P += f, m1 += f * x;
  const double xbar = m1 / r.P;
  double       m2   = 0.;
  for (const auto &[x, f] : xf)
    m2 += f * (x - xbar) * (x - xbar);
  m2 /= r.P;
  r.nodes   = xf.size();
  r.spacing = xf.size() > 1 ? (xf.back().first - xf.front().first) / (xf.size() - 1) : 0.;
  r.a       = std::sqrt(4. * (m2 - r.spacing * r.spacing / 6.));
  const double E_star = E / (1. - nu * nu);
  r.a_hertz = std::sqrt(4. * r.P * R / (M_PI * E_star));
  r.J_min   = g.state().J_min;
  std::printf("%s nu %.4f approach %.3f R: P = %.4e N/m, %u nodes, spacing %.4f R, a = %.5f R, Hertz %.5f R (%+.2f %%); "
              "uncorrected %.5f R; %lu steps, %lu cuts\n",
              mesh, nu, approach, r.P, r.nodes, r.spacing / R, r.a / R, r.a_hertz / R, 100. * (r.a / r.a_hertz - 1.),
              std::sqrt(4. * m2) / R, mj.steps(), mj.step_cuts());
  return r;
}
} // namespace

TEST(Hertz, PlaneStrainHalfWidth)
{
  // MESH and APPROACH override the defaults (for the table in docs/validation.md).
  const char  *mesh     = std::getenv("MESH") ? std::getenv("MESH") : "disk_q3072";
  const double approach = std::getenv("APPROACH") ? std::atof(std::getenv("APPROACH")) : 0.04;
  for (double nu : {0.3, 0.4999})
    {
      const HertzResult r = squeeze(mesh, nu, approach);
      EXPECT_GE(r.nodes, 5u);
      EXPECT_GT(r.J_min, 0.);
      EXPECT_NEAR(r.a / r.a_hertz, 1., 0.05) << "nu = " << nu;
    }
}
