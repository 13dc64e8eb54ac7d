// Friction in deformable contacts (node-to-wall and node-to-segment), against references that do
// not come from the contact solver itself:
//  * a stiff deformable disk (E = 1e8 Pa, R = 5 mm, rho = 2500: its contact strain under its own
//    weight is ~1e-6) thrown along a frictional floor (wall friction mu) slides. While every
//    contact slides forwards, the momentum balance of the grain alone gives its loss of
//    centre-of-mass speed for any shape: m dv_x = -mu int N dt and int N dt = m (g t + v_y(t)),
//    so dv_x = mu (g t + v_y(t)) (t below the rigid-disk rolling time v0 / (3 mu g)). Tolerance
//    1 %: the NLGS and Newton tolerances (1e-10) leave far less; the polygon's bouncing on its
//    vertices is in v_y. The friction torque spins it forwards (the sign is asserted; a 16-gon
//    sliding on a vertex does not spin up as a disk, the normal force's torque opposes).
//  * without friction the same throw keeps its speed (within 0.1 % of mu g t): a test of the
//    above that a solver ignoring friction would fail.
//  * rigid limit with friction (grain and wall friction 0.4, 40 grains, disk_q192): at P/E = 1e-4
//    the deformable sample packs as the rigid one, phi within 1.5 %, while the frictional rigid
//    packing itself is 2.7 % looser than the frictionless one (a deformable run that lost its
//    friction would fail). Why 1.5 % and not the frictionless test's 0.5 %: a loose frictional
//    packing depends on its path and the grains' shape; measured (2026-12-18) -1.2 %, -0.04 % and
//    +0.66 % with 16-, 32- and 64-facet grains (disk_q48, q192, q768), and -0.9 % with 100 q48
//    grains. Also: 'Wall friction' reaches the scene's grain-wall pairs.
#include <softgrains/drivers/case_runner.h>
#include <softgrains/drivers/compaction_driver.h>
#include <softgrains/io/parameters.h>
#include <softgrains/nscd/moreau_jean.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace softgrains;

namespace
{
struct Throw
{
  double dv, omega_R; ///< loss of centre-of-mass speed, and omega R (positive: rolling forwards)
  double vy;          ///< vertical centre-of-mass velocity at the end
  double max_cone;    ///< max (|r_t| - mu r_n) / max r_n over the node contacts of the last step
  bool   sliding;     ///< some node contact slides at the end
};

Throw throw_disk(double mu, double T)
{
  const double R = 5e-3, g = 9.81, v0 = 0.5, rho = 2500.;
  Scene        s;
  s.materials = MaterialTable({Material{rho, mu}}, FrictionRule::geometric, mu);
  s.gravity   = Vec2(0., -g);
  const auto mesh = MeshTemplate::load(std::string(SOFTGRAINS_SOURCE_DIR) + "/meshes/disk_q48.msh");
  s.deformable.emplace_back(mesh, 0, Vec2(0., 0.), R, 0, NeoHookean::from_young_poisson(1e8, 0.3), rho,
                            choose_factorisation(mesh->n_dofs(), 100), M_PI / mesh->boundary.size());
  DeformableGrain &grain = s.deformable[0];
  // Lowest node on the floor (y = 0), every node moving at v0 along x.
  double y_min = HUGE_VAL;
  for (unsigned a = 0; a < mesh->n_nodes(); ++a)
    y_min = std::min(y_min, grain.position(a).y());
  for (unsigned a = 0; a < mesh->n_nodes(); ++a)
    grain.u(2 * a + 1) -= y_min, grain.v(2 * a) = v0;
  Wall floor;
  floor.name   = "floor";
  floor.normal = Vec2(0., 1.);
  s.add_wall(floor, Vec2::Zero());
  s.finalize();
  const double h = 2e-5;
  NewtonSettings newton;
  newton.tolerance = 1e-10;
  MoreauJean mj(s, TimeSettings{h, 1., 1e-4}, NlgsSettings{1e-10, 1e-9, 2000}, newton);
  for (int k = 0; k < int(std::round(T / h)); ++k)
    mj.step();
  // Centre-of-mass velocity from the momentum M v (consistent mass: its x rows sum to the mass).
  const Eigen::VectorXd Mv = grain.mass_times(grain.v);
  double                px = 0.;
  for (unsigned a = 0; a < mesh->n_nodes(); ++a)
    px += Mv(2 * a);
  const double vx = px / grain.mass();
  // Rotation rate of the nodes about the centroid: mean of r x (v - v_c) / |r|^2.
  const Vec2 c = grain.centroid();
  Vec2       vc(vx, 0.);
  {
    double py = 0.;
    for (unsigned a = 0; a < mesh->n_nodes(); ++a)
      py += Mv(2 * a + 1);
    vc.y() = py / grain.mass();
  }
  double   omega = 0.;
  unsigned n     = 0;
  for (unsigned a = 0; a < mesh->n_nodes(); ++a)
    {
      const Vec2 r = grain.position(a) - c;
      if (r.norm() > 0.2 * R)
        omega += cross(r, grain.velocity(a) - vc) / r.squaredNorm(), ++n;
    }
  omega /= n;
  Throw  out{v0 - vx, -omega * R, vc.y(), 0., false};
  double rn_max = 0.;
  for (const NodeContact &nc : mj.node_contacts())
    rn_max = std::max(rn_max, nc.rn);
  for (const NodeContact &nc : mj.node_contacts())
    {
      out.max_cone = std::max(out.max_cone, (std::abs(nc.rt) - mu * nc.rn) / std::max(rn_max, 1e-300));
      out.sliding  = out.sliding || (nc.status == ContactStatus::slide_plus || nc.status == ContactStatus::slide_minus);
    }
  std::printf("mu %.2f, t %.3f s: dv %.6f m/s (mu (g t + v_y) %.6f, v_y %.2e), omega R %.6f m/s, %zu node contacts\n", mu,
              T, out.dv, mu * (g * T + out.vy), out.vy, out.omega_R, mj.node_contacts().size());
  return out;
}

double phi_at_small_pressure(const char *model, double mu, unsigned n = 12)
{
  const auto prm = std::filesystem::temp_directory_path() /
                   (std::string("softgrains_friction_limit_") + model + std::to_string(mu) + ".prm");
  {
    std::ofstream f(prm);
    f << "set Grain model = " << model << "\n"
      << "subsection Sample\n set Number of grains = " << n << "\n set Seed = 3\n end\n"
      << "subsection Materials\n set Grain friction = " << mu << "\n set Wall friction = " << mu << "\n end\n"
      << "subsection Deformable grains\n set Mesh = meshes/" << (std::getenv("MESH") ? std::getenv("MESH") : "disk_q192") << ".msh\n end\n"
      << "subsection Time stepping\n set Time step = 1e-5\n set Alert distance = 0.02\n end\n"
      << "subsection Contact solver\n set Tolerance = 1e-5\n set Maximum norm tolerance = 1e-4\n end\n"
      << "subsection Compaction\n set Pressure levels = 1e-4\n set Ramp steps = 300\n set Hold window = 200\n end\n";
  }
  const RunParameters p = read_parameters(prm.string());
  std::filesystem::remove(prm);
  EXPECT_EQ(p.wall_friction, mu);
  Scene s = build_scene(p);
  // The parameter reaches the grain-wall pairs of the material table.
  EXPECT_EQ(s.materials.wall_mu(), mu);
  MoreauJean         mj(s, p.time, p.contact_solver, p.newton);
  std::ostringstream quiet;
  const auto         st = CompactionDriver(s, mj, p.compaction, p.observables, quiet).run();
  std::printf("%s mu %.1f: phi %.5f Z* %.3f P_sigma/P %.5f sliding %.3f, %lu steps %s\n", model, mu, st.back().obs.phi,
              st.back().obs.Z_star, st.back().obs.P_sigma / st.back().P, st.back().obs.sliding_fraction,
              st.back().level_steps, st.back().reason.c_str());
  EXPECT_TRUE(st.back().stable);
  return st.back().obs.phi;
}
} // namespace

TEST(DeformableFriction, SlidesAndSpinsUpOnAFrictionalFloor)
{
  const double mu = 0.3, g = 9.81, T = 0.02; // rolling would start at v0 / (3 mu g) = 0.057 s
  const Throw  t = throw_disk(mu, T);
  EXPECT_NEAR(t.dv / (mu * (g * T + t.vy)), 1., 0.01);
  EXPECT_GT(t.omega_R, 0.) << "friction at the bottom turns it forwards";
  EXPECT_TRUE(t.sliding);
  EXPECT_LE(t.max_cone, 1e-9);
}

TEST(DeformableFriction, KeepsItsSpeedWithoutFriction)
{
  const double g = 9.81, T = 0.02;
  const Throw  t = throw_disk(0., T);
  EXPECT_LT(std::abs(t.dv), 1e-3 * 0.3 * g * T);
  EXPECT_LT(std::abs(t.omega_R), 1e-3 * 0.3 * g * T);
}

TEST(DeformableFriction, RigidLimitWithGrainAndWallFriction)
{
  const unsigned n = std::getenv("N") ? std::atoi(std::getenv("N")) : 40; // MESH, N: for exploring
  const double rigid = phi_at_small_pressure("rigid", 0.4, n), deformable = phi_at_small_pressure("deformable", 0.4, n);
  const double frictionless = phi_at_small_pressure("rigid", 0., n);
  EXPECT_GT(std::abs(rigid / frictionless - 1.), 0.02) << "friction must change the packing for this test to see it";
  EXPECT_NEAR(deformable / rigid, 1., 0.015);
}
