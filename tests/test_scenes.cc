// Scenes a user writes in the .prm (issue #24), run end to end through read_parameters and
// run_case with Driver = dynamics, against analytic rigid-body mechanics:
//   - a disk on an inclined fixed wall (any orientation, its own friction) rolls without
//     slipping at a = 2/3 g sin(theta) when mu >= tan(theta)/3, and slides at
//     a = g (sin(theta) - mu cos(theta)) when mu < tan(theta)/3;
//   - with Grain rotations = fixed it cannot roll: it slides at g (sin(theta) - mu cos(theta))
//     with omega = 0 when mu < tan(theta) (a block on a slope), and stays at rest when
//     mu > tan(theta); a spin in the positions file is then an input error;
//   - a spinning disk in free flight keeps its linear and angular momentum (about the origin)
//     and its kinetic energy to round-off (no force acts);
//   - the velocities and materials of a positions file are applied (the first row's momentum
//     is sum m v with each grain's own density);
//   - a velocity-driven wall moves at its speed, a force-driven wall with mass m accelerates at
//     F/m (theta = 1/2 integrates a constant force exactly);
//   - a disk at rest in the corner of a frictionless incline and a stop wall loads them with
//     m g cos(theta) and m g sin(theta);
//   - a segment (issue #24: walls as lines or segments) is two-sided and has ends: a disk slides
//     off its end and falls as a projectile (on a line it does not), rests on an end with the
//     end's normal (statics by hand), passes an outlet between two segments when small and
//     settles on both ends when big;
//   - the wall list's syntax errors and a grain behind a wall are input errors naming the
//     parameter.
// Tolerances: 1 % for the incline (the first step's impact, as tests/test_rigid_incline.cc);
// 1e-12 relative where the scheme is exact for constant forces; 1e-9 for the static wall forces
// (NLGS tolerance 1e-12).
#include <softgrains/drivers/case_runner.h>
#include <softgrains/io/parameters.h>
#include <softgrains/scene/scene_walls.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

using namespace softgrains;
namespace fs = std::filesystem;

namespace
{
using Row = std::map<std::string, double>;

/// Runs a dynamics case (.prm body, positions file text) in a fresh folder; the time series.
std::vector<Row> run_dynamics(const std::string &name, const std::string &prm_body, const std::string &positions)
{
  const fs::path dir = fs::temp_directory_path() / ("softgrains_test_scenes_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "grains.txt") << positions;
  const std::string prm = (dir / "case.prm").string();
  std::ofstream(prm) << "set Driver = dynamics\n"
                     << "subsection Sample\n set Positions file = grains.txt\n end\n"
                     << prm_body << "subsection Output\n set Directory = " << (dir / "run").string()
                     << "\n set Progress interval = 0\n set Snapshots = false\n set Plots = false\n end\n";
  const RunParameters p = read_parameters(prm);
  EXPECT_EQ(run_case(p), 0);
  std::ifstream    csv(dir / "run" / "timeseries.csv");
  std::string      line, cell;
  std::getline(csv, line);
  std::vector<std::string> head;
  for (std::istringstream h(line); std::getline(h, cell, ',');)
    head.push_back(cell);
  std::vector<Row> rows;
  while (std::getline(csv, line))
    {
      Row               r;
      std::istringstream l(line);
      for (unsigned k = 0; k < head.size() && std::getline(l, cell, ','); ++k)
        r[head[k]] = cell.empty() ? NAN : std::stod(cell);
      rows.push_back(r);
    }
  EXPECT_FALSE(rows.empty());
  return rows;
}

std::string num(double x)
{
  std::ostringstream o;
  o.precision(17);
  o << x;
  return o.str();
}

/// Acceleration along the slope (downhill positive) and omega R / v of a disk on an incline.
std::pair<double, double> incline(double theta, double mu, const std::string &name, bool fixed_rotations = false)
{
  const double R = 5e-3, rho = 2500., T = 0.05;
  const Vec2   m(-std::sin(theta), std::cos(theta)); // the plane's normal, into the domain
  const Vec2   x = R * m;
  const std::string body =
    "subsection Scene\n set Walls = incline: point 0 0, normal " + num(m.x()) + " " + num(m.y()) + ", fixed, friction " +
    num(mu) + "\n end\n" + "subsection Materials\n set Density = 2500\n set Grain friction = " + num(mu) +
    "\n end\nsubsection Gravity\n set Gravity = 0, -9.81\n end\n" +
    "subsection Time stepping\n set Time step = 1e-4\n set Theta = 0.5\n set Alert distance = 0.01\n end\n" +
    "subsection Sample\n set Mean diameter = 0.01\n set Grain rotations = " + (fixed_rotations ? "fixed" : "free") +
    "\n end\n" +
    "subsection Contact solver\n set Tolerance = 1e-12\n set Maximum norm tolerance = 1e-12\n end\n" +
    "subsection Dynamics\n set Duration = " + num(T) + "\n set Time series interval = 0.01\n end\n";
  const auto   rows = run_dynamics(name, body, num(x.x()) + " " + num(x.y()) + " " + num(R) + "\n");
  const Row   &end  = rows.back();
  EXPECT_NEAR(end.at("time"), T, 1e-12);
  const double mass = rho * M_PI * R * R;
  const Vec2   down(-std::cos(theta), -std::sin(theta));
  const double v = Vec2(end.at("momentum_x"), end.at("momentum_y")).dot(down) / mass;
  // omega from L about the origin = m x_c x v + I omega, with the centre x_c moved by
  // s = v T / 2 along the slope (constant acceleration from rest).
  const double s = v * T / 2.;
  const Vec2   xc = x + s * down;
  const double omega = (end.at("angular_momentum") - mass * cross(xc, v * down)) / (0.5 * mass * R * R);
  std::printf("scene incline theta = %.1f deg, mu = %.3f%s: a = %.6g m/s^2, omega R = %.6g m/s, v = %.6g m/s\n",
              theta * 180. / M_PI, mu, fixed_rotations ? ", rotations fixed" : "", v / T, std::abs(omega) * R, v);
  return {v / T, v != 0. ? std::abs(omega) * R / v : std::abs(omega) * R};
}
} // namespace

TEST(Scenes, DiskRollsWithoutSlippingOnAnInclinedWall)
{
  const double th = M_PI / 6, g = 9.81;
  const auto [a, roll] = incline(th, 0.3, "roll"); // tan(30 deg)/3 = 0.192 < 0.3
  EXPECT_NEAR(a / (2. / 3. * g * std::sin(th)), 1., 0.01);
  EXPECT_NEAR(roll, 1., 0.01);
}

TEST(Scenes, DiskSlidesWhenFrictionIsBelowTanThetaOverThree)
{
  const double th = M_PI / 6, g = 9.81, mu = 0.1;
  const auto [a, roll] = incline(th, mu, "slide");
  EXPECT_NEAR(a / (g * (std::sin(th) - mu * std::cos(th))), 1., 0.01);
  EXPECT_LT(roll, 0.9) << "it slips: omega R < v";
}

TEST(Scenes, DiskWithFixedRotationSlidesAsABlock)
{
  // mu = 0.3 would roll (above tan(30 deg)/3 = 0.19); without rotation it slides as a block.
  const double th = M_PI / 6, g = 9.81, mu = 0.3;
  const auto [a, roll] = incline(th, mu, "fixed_slide", true);
  EXPECT_NEAR(a / (g * (std::sin(th) - mu * std::cos(th))), 1., 0.01);
  EXPECT_LT(roll, 1e-9) << "omega stays 0";
}

TEST(Scenes, DiskWithFixedRotationStaysAtRestAboveTanTheta)
{
  // mu = 0.7 > tan(30 deg) = 0.577: static friction holds it (it would roll if it could turn).
  const auto [a, roll] = incline(M_PI / 6, 0.7, "fixed_rest", true);
  EXPECT_LT(std::abs(a), 1e-6 * 9.81);
  EXPECT_LT(roll, 1e-12);
}

TEST(Scenes, SpinWithFixedRotationsIsAnInputError)
{
  const fs::path dir = fs::temp_directory_path() / "softgrains_test_scenes_fixed_spin";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "grains.txt") << "# x y radius vx vy omega\n0 0 0.005 0 0 3\n";
  const std::string prm = (dir / "case.prm").string();
  std::ofstream(prm) << "set Driver = dynamics\nsubsection Scene\n set Walls = none\n end\n"
                     << "subsection Sample\n set Positions file = grains.txt\n set Mean diameter = 0.01\n"
                     << " set Grain rotations = fixed\n end\nsubsection Output\n set Directory = " << (dir / "run").string()
                     << "\n set Snapshots = false\n set Plots = false\n end\n";
  const RunParameters p = read_parameters(prm);
  try
    {
      run_case(p);
      ADD_FAILURE() << "a spin with fixed rotations ran";
    }
  catch (const InputError &e)
    {
      EXPECT_NE(std::string(e.what()).find("parameter 'Positions file': grain 1 has a spin"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("'Grain rotations' is 'fixed'"), std::string::npos) << e.what();
    }
}

TEST(Scenes, SpinningFreeDiskKeepsItsMomenta)
{
  // No walls, no gravity: x(t) = x0 + v t, omega constant; L = m x x v + I omega is constant.
  const auto rows = run_dynamics("spin",
                                 "subsection Scene\n set Walls = none\n end\n"
                                 "subsection Dynamics\n set Duration = 0.02\n set Time series interval = 0.002\n end\n",
                                 "0.01 0.02 0.001 0.3 -0.2 40\n");
  ASSERT_GE(rows.size(), 10u);
  const Row &a = rows.front();
  const double m = 1000. * M_PI * 1e-6, L0 = m * cross(Vec2(0.01, 0.02), Vec2(0.3, -0.2)) + 0.5 * m * 1e-6 * 40.;
  EXPECT_NEAR(a.at("angular_momentum") / L0, 1., 1e-12);
  double drift = 0.;
  for (const Row &r : rows)
    drift = std::max({drift, std::abs(r.at("angular_momentum") / L0 - 1.), std::abs(r.at("kinetic_energy") / a.at("kinetic_energy") - 1.)});
  std::printf("spinning free disk: largest relative change of L and KE over %zu rows: %.2e\n", rows.size(), drift);
  for (const Row &r : rows)
    {
      EXPECT_NEAR(r.at("angular_momentum") / L0, 1., 1e-12) << "t = " << r.at("time");
      EXPECT_NEAR(r.at("momentum_x") / (m * 0.3), 1., 1e-12);
      EXPECT_NEAR(r.at("momentum_y") / (m * -0.2), 1., 1e-12);
      EXPECT_NEAR(r.at("kinetic_energy") / a.at("kinetic_energy"), 1., 1e-12);
    }
}

TEST(Scenes, PositionsFileVelocitiesAndMaterialsAreApplied)
{
  // Two disks apart, no walls; the file gives their velocities and materials 0 and 1.
  const std::string body = "subsection Scene\n set Walls = none\n end\n"
                           "subsection Materials\n set Number of materials = 2\n set Material friction = 0.1, 0.5\n end\n"
                           "subsection Dynamics\n set Duration = 1e-3\n end\n";
  const auto   rows = run_dynamics("velocities", body, "0 0 0.001 1 2 0 1\n0.01 0 0.002 -0.5 0 3 0\n");
  const double m1 = 1000. * M_PI * 1e-6, m2 = 1000. * M_PI * 4e-6;
  const Row   &a  = rows.front();
  EXPECT_NEAR(a.at("momentum_x"), m1 * 1. + m2 * -0.5, 1e-15);
  EXPECT_NEAR(a.at("momentum_y"), m1 * 2., 1e-15);
  const double ke = 0.5 * m1 * 5. + 0.5 * m2 * (0.25 + 0.5 * 4e-6 * 9.);
  EXPECT_NEAR(a.at("kinetic_energy") / ke, 1., 1e-12);
  // The materials of the file, not of the fractions.
  const fs::path      dir = fs::temp_directory_path() / "softgrains_test_scenes_velocities";
  const RunParameters p   = read_parameters((dir / "case.prm").string());
  Scene               s;
  EXPECT_EQ(add_grains(p, initial_sample(p), s), (std::vector<unsigned>{1, 0}));
  EXPECT_EQ(s.grains[0].material, 1u);
  EXPECT_DOUBLE_EQ(s.materials.mu(s.grains[0].material, s.grains[1].material), std::sqrt(0.1 * 0.5));
  // A material the case does not have is an input error naming the parameter.
  std::ofstream(dir / "grains.txt") << "0 0 0.001 1 2 0 2\n0.01 0 0.002 -0.5 0 3 0\n";
  try
    {
      add_grains(p, initial_sample(p), s);
      ADD_FAILURE() << "material 2 of 2 accepted";
    }
  catch (const InputError &e)
    {
      EXPECT_NE(std::string(e.what()).find("parameter 'Positions file': grain 1 (data line) has material 2, but 'Number of "
                                           "materials' is 2"),
                std::string::npos)
        << e.what();
    }
}

TEST(Scenes, VelocityAndForceDrivenWalls)
{
  // No grains touch them: the piston moves at 0.1 m/s along its normal, the plate of mass
  // 0.5 kg/m under 2 N/m accelerates at 4 m/s^2 from rest (x = x0 + 2 t^2 along its normal).
  const auto rows = run_dynamics("walls",
                                 "subsection Scene\n set Walls = piston: point 0 1, normal 0 -1, velocity 0.1; "
                                 "plate: point -1 0, normal 1 0, force 2, mass 0.5\n end\n"
                                 "subsection Time stepping\n set Theta = 0.5\n end\n"
                                 "subsection Dynamics\n set Duration = 0.01\n set Time series interval = 0.001\n end\n",
                                 "0 0 0.001\n");
  for (const Row &r : rows)
    {
      const double t = r.at("time");
      EXPECT_NEAR(r.at("wall_piston_y"), 1. - 0.1 * t, 1e-12) << t;
      EXPECT_NEAR(r.at("wall_plate_x"), -1. + 2. * t * t, 1e-12) << t;
      EXPECT_EQ(r.at("wall_piston_force"), 0.);
    }
  EXPECT_NEAR(rows.back().at("time"), 0.01, 1e-12);
}

TEST(Scenes, WallListSyntax)
{
  const auto w = SceneWalls::parse_list("floor: point 0 0, normal 0 2, friction 0.5; "
                                        "lid: point 0 1, normal 0 -1, pressure 100 length 0.2, mass 3");
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0].wall.name, "floor");
  EXPECT_NEAR(w[0].wall.normal.y(), 1., 1e-15) << "normalised";
  EXPECT_EQ(w[0].wall.mode, WallMode::fixed);
  EXPECT_EQ(w[0].wall.friction, 0.5);
  EXPECT_EQ(w[1].wall.mode, WallMode::force);
  EXPECT_NEAR(w[1].wall.force, 20., 1e-12) << "P L";
  EXPECT_EQ(w[1].wall.mass, 3.);
  auto message = [](const std::string &text) {
    try
      {
        SceneWalls::parse_list(text);
      }
    catch (const InputError &e)
      {
        return std::string(e.what());
      }
    return std::string("no error");
  };
  EXPECT_NE(message("a: point 0 0").find("needs 'point x y' and 'normal nx ny'"), std::string::npos);
  EXPECT_NE(message("a: point 0 0, normal 0 0").find("must not be zero"), std::string::npos);
  EXPECT_NE(message("a: point 0 0, normal 0 1, force 3").find("needs 'mass m'"), std::string::npos);
  EXPECT_NE(message("a: point 0 0, normal 0 1, velocity 1, mass 2").find("force or pressure driven walls only"),
            std::string::npos);
  EXPECT_NE(message("a: point 0 0, normal 0 1; a: point 1 0, normal 0 1").find("two walls are named 'a'"), std::string::npos);
  EXPECT_NE(message("a: point 0 0, nromal 0 1").find("is not understood"), std::string::npos);
  EXPECT_NE(message("a: point 0, normal 0 1").find("needs 2 numbers"), std::string::npos);
  EXPECT_NE(message("point 0 0, normal 0 1").find("has no name"), std::string::npos);
  EXPECT_NE(message("a: point 0 0, normal 0 1, fixed, velocity 2").find("given twice"), std::string::npos);
}

TEST(Scenes, GrainBehindAWallIsAnInputError)
{
  EXPECT_THROW(
    {
      try
        {
          run_dynamics("behind", "subsection Scene\n set Walls = floor: point 0 0, normal 0 1\n end\n", "0 0.0005 0.001\n");
        }
      catch (const InputError &e)
        {
          EXPECT_NE(std::string(e.what()).find("overlaps wall 'floor' or lies behind it"), std::string::npos) << e.what();
          throw;
        }
    },
    InputError);
}

TEST(Scenes, WallForcesOfADiskAtRestInACorner)
{
  // A disk on a frictionless 30-degree incline against a stop wall normal to it: at rest, the
  // incline carries m g cos(theta) and the stop m g sin(theta) (static balance).
  const double th = M_PI / 6, R = 1e-3, g = 9.81, m = 1000. * M_PI * R * R;
  const Vec2   n(-std::sin(th), std::cos(th)), up(std::cos(th), std::sin(th));
  const Vec2   x = R * n + R * up; // touching both
  const std::string walls = "incline: point 0 0, normal " + num(n.x()) + " " + num(n.y()) + "; stop: point 0 0, normal " +
                            num(up.x()) + " " + num(up.y());
  const auto rows = run_dynamics("corner",
                                 "subsection Scene\n set Walls = " + walls + "\n end\n" +
                                   "subsection Gravity\n set Gravity = 0, -9.81\n end\n"
                                   "subsection Contact solver\n set Tolerance = 1e-12\n set Maximum norm tolerance = 1e-12\n end\n"
                                   "subsection Dynamics\n set Duration = 0.01\n end\n",
                                 num(x.x()) + " " + num(x.y()) + " " + num(R) + "\n");
  const Row &end = rows.back();
  std::printf("disk in a corner: incline force / (m g cos) - 1 = %.2e, stop force / (m g sin) - 1 = %.2e\n",
              end.at("wall_incline_force") / (m * g * std::cos(th)) - 1., end.at("wall_stop_force") / (m * g * std::sin(th)) - 1.);
  EXPECT_NEAR(end.at("wall_incline_force") / (m * g * std::cos(th)), 1., 1e-9);
  EXPECT_NEAR(end.at("wall_stop_force") / (m * g * std::sin(th)), 1., 1e-9);
  EXPECT_LT(end.at("kinetic_energy"), 1e-20);
  EXPECT_EQ(end.at("contacts"), 2.);
}

// ---- Segments (two-sided walls with ends) --------------------------------------------------

namespace
{
/// The mass of a disk of the default density 1000 kg/m^3 (per metre of thickness).
double disk_mass(double R) { return 1000. * M_PI * R * R; }

const std::string segment_common = "subsection Gravity\n set Gravity = 0, -9.81\n end\n"
                                   "subsection Time stepping\n set Time step = 1e-4\n set Alert distance = 0.01\n end\n"
                                   "subsection Contact solver\n set Tolerance = 1e-12\n set Maximum norm tolerance = 1e-12\n end\n";
} // namespace

TEST(Scenes, SegmentSyntax)
{
  const auto w = SceneWalls::parse_list("ledge: from 0 0 to 2 0, pressure 10, mass 1; wall: from 1 1 to 1 3, velocity 0.5");
  ASSERT_EQ(w.size(), 2u);
  EXPECT_TRUE(w[0].wall.is_segment());
  EXPECT_NEAR((w[0].point - Vec2(1., 0.)).norm(), 0., 1e-15) << "the midpoint";
  EXPECT_NEAR((w[0].wall.normal - Vec2(0., 1.)).norm(), 0., 1e-15) << "from -> to turned anticlockwise";
  EXPECT_EQ(w[0].wall.half_length, 1.);
  EXPECT_NEAR(w[0].wall.force, 20., 1e-12) << "P times the segment's own length";
  EXPECT_NEAR((w[1].wall.normal - Vec2(-1., 0.)).norm(), 0., 1e-15);
  EXPECT_NEAR((w[1].wall.tangent() - Vec2(0., -1.)).norm(), 0., 1e-15);
  EXPECT_FALSE(SceneWalls::parse_list("a: point 0 0, normal 0 1")[0].wall.is_segment());
  auto message = [](const std::string &text) {
    try
      {
        SceneWalls::parse_list(text);
      }
    catch (const InputError &e)
      {
        return std::string(e.what());
      }
    return std::string("no error");
  };
  EXPECT_NE(message("a: from 1 1 to 1 1").find("two ends must differ"), std::string::npos);
  EXPECT_NE(message("a: from 0 0 to 1").find("is not 'from x0 y0 to x1 y1'"), std::string::npos);
  EXPECT_NE(message("a: from 0 0 to 1 0, normal 0 1").find("not both"), std::string::npos);
  EXPECT_NE(message("a: point 0 0, normal 0 1, pressure 3, mass 1").find("needs 'length L' on a line"), std::string::npos);
}

TEST(Scenes, DiskSlidesOffASegmentEndAndFalls)
{
  // A frictionless floor from x = -0.05 to 0; the disk (R = 5 mm) slides at v0 = 0.5 m/s from
  // x = -0.02. Past the end at t_e = 0.04 s it is a projectile (v0^2 > g R: the end's gap opens
  // as (v0^2 - g R) t^2 / 2R), so at T = 0.1 s p_y = -m g (T - t_e). On the infinite line with the
  // same first point and normal it never falls: p_y = 0. Tolerance 0.4 %: two steps of the
  // 0.06 s of flight (1e-4 s each, 0.17 % per step; the step that carries the centre past the end).
  const double R = 5e-3, v0 = 0.5, g = 9.81, T = 0.1, m = disk_mass(R);
  const std::string disk = "-0.02 " + num(R) + " " + num(R) + " " + num(v0) + " 0 0\n";
  const std::string dyn  = "subsection Dynamics\n set Duration = " + num(T) + "\n set Time series interval = 0.01\n end\n";
  const auto seg  = run_dynamics("segment_end", "subsection Scene\n set Walls = floor: from -0.05 0 to 0 0\n end\n" +
                                                 segment_common + dyn, disk);
  const auto line = run_dynamics("segment_line", "subsection Scene\n set Walls = floor: point -0.05 0, normal 0 1\n end\n" +
                                                  segment_common + dyn, disk);
  const double py = seg.back().at("momentum_y"), expected = -m * g * (T - 0.02 / v0);
  std::printf("disk off a segment's end: p_y / (-m g (T - t_e)) = %.6f; on the line p_y / (m g T) = %.2e\n", py / expected,
              line.back().at("momentum_y") / (m * g * T));
  EXPECT_NEAR(py / expected, 1., 0.004);
  EXPECT_NEAR(seg.back().at("momentum_x") / (m * v0), 1., 0.004);
  EXPECT_EQ(seg.back().at("contacts"), 0.);
  EXPECT_NEAR(line.back().at("momentum_y") / (m * g * T), 0., 1e-9);
  EXPECT_NEAR(line.back().at("momentum_x") / (m * v0), 1., 1e-12);
  // On the segment, before the end: the floor carries m g along its normal.
  EXPECT_NEAR(seg[2].at("wall_floor_force") / (m * g), 1., 1e-9) << "t = " << seg[2].at("time");
}

TEST(Scenes, DiskRestingOnASegmentEndTakesTheEndsNormal)
{
  // A frictionless floor ending at the origin and a vertical stop line at x = 1.6 R: the disk
  // touching both has its centre at (0.6 R, 0.8 R), so the end pushes along n = (0.6, 0.8) (from
  // the end to the centre, not the floor's normal). Statics by hand: F n_y = m g, F n_x = the
  // stop's force: the floor reports m g along its normal (0, 1), the stop 0.75 m g.
  const double R = 2e-3, g = 9.81, m = disk_mass(R);
  const std::string walls = "floor: from -0.05 0 to 0 0; stop: point " + num(1.6 * R) + " 0, normal -1 0";
  const auto rows = run_dynamics("segment_rest", "subsection Scene\n set Walls = " + walls + "\n end\n" + segment_common +
                                                   "subsection Dynamics\n set Duration = 0.01\n end\n",
                                 num(0.6 * R) + " " + num(0.8 * R) + " " + num(R) + "\n");
  const Row &end = rows.back();
  std::printf("disk on a segment's end: floor force / (m g) - 1 = %.2e, stop force / (0.75 m g) - 1 = %.2e\n",
              end.at("wall_floor_force") / (m * g) - 1., end.at("wall_stop_force") / (0.75 * m * g) - 1.);
  EXPECT_NEAR(end.at("wall_floor_force") / (m * g), 1., 1e-9);
  EXPECT_NEAR(end.at("wall_stop_force") / (0.75 * m * g), 1., 1e-9);
  EXPECT_LT(end.at("kinetic_energy"), 1e-20);
  EXPECT_EQ(end.at("contacts"), 2.);
}

TEST(Scenes, HopperOutletPassesASmallDiskAndStopsABigOne)
{
  // Two floor segments leave an outlet 10 mm wide around x = 0. A disk of radius 4 mm dropped
  // over it never touches an end (|centre - end| >= 5 mm > r): free fall, p_y = -m g T. One of
  // radius 6 mm settles on the two ends with its centre at height sqrt(6^2 - 5^2) mm: at rest,
  // two contacts, each floor carrying m g / 2 along its normal (symmetric statics).
  const double g = 9.81, T = 0.05;
  const std::string walls = "subsection Scene\n set Walls = left: from -0.05 0 to -0.005 0; right: from 0.005 0 to 0.05 0\n end\n";
  const std::string dyn   = "subsection Dynamics\n set Duration = " + num(T) + "\n set Time series interval = 0.01\n end\n";
  const double      rs = 4e-3, rb = 6e-3, yb = std::sqrt(rb * rb - 25e-6) + 1e-3;
  const auto small = run_dynamics("hopper_small", walls + segment_common + dyn, "0 0.01 " + num(rs) + "\n");
  const auto big   = run_dynamics("hopper_big", walls + segment_common + dyn, "0 " + num(yb) + " " + num(rb) + "\n");
  const double ms = disk_mass(rs), mb = disk_mass(rb);
  std::printf("hopper outlet: small disk p_y / (-m g T) = %.12f; big disk KE = %.2e J/m, floors %.6f and %.6f m g / 2\n",
              small.back().at("momentum_y") / (-ms * g * T), big.back().at("kinetic_energy"),
              big.back().at("wall_left_force") / (0.5 * mb * g), big.back().at("wall_right_force") / (0.5 * mb * g));
  EXPECT_NEAR(small.back().at("momentum_y") / (-ms * g * T), 1., 1e-12);
  EXPECT_EQ(small.back().at("contacts"), 0.);
  EXPECT_EQ(big.back().at("contacts"), 2.);
  EXPECT_LT(big.back().at("kinetic_energy"), 1e-20);
  EXPECT_NEAR(big.back().at("wall_left_force") / (0.5 * mb * g), 1., 1e-9);
  EXPECT_NEAR(big.back().at("wall_right_force") / (0.5 * mb * g), 1., 1e-9);
}

TEST(Scenes, SegmentIsTwoSided)
{
  // No gravity: a disk below a segment whose normal points up moves up at 0.1 m/s and hits its
  // underside at t = 0.01 s (restitution 0: it stops, p_y = 0; touching without a load). The line with the same point and
  // normal would be an input error (the disk behind it, Scenes.GrainBehindAWallIsAnInputError).
  const double R = 2e-3;
  const auto   rows = run_dynamics("segment_below",
                                   "subsection Scene\n set Walls = roof: from -0.01 0 to 0.01 0\n end\n"
                                   "subsection Time stepping\n set Time step = 1e-4\n end\n"
                                   "subsection Dynamics\n set Duration = 0.02\n set Time series interval = 0.01\n end\n",
                                   "0.003 " + num(-R - 1e-3) + " " + num(R) + " 0 0.1 0\n");
  const double m = disk_mass(R);
  EXPECT_NEAR(rows.front().at("momentum_y") / (m * 0.1), 1., 1e-12);
  EXPECT_NEAR(rows.back().at("momentum_y") / (m * 0.1), 0., 1e-9);
  EXPECT_LT(rows.back().at("kinetic_energy"), 1e-20);
}

TEST(Scenes, SegmentWithDeformableGrainsIsAnInputError)
{
  // Node contacts need a side; segments touch rigid grains only, and say so.
  try
    {
      run_dynamics("segment_deformable",
                   "set Grain model = deformable\nsubsection Scene\n set Walls = ledge: from -0.01 0 to 0.01 0\n end\n",
                   "0 0.002 0.001\n");
      ADD_FAILURE() << "a segment with a deformable grain ran";
    }
  catch (const InputError &e)
    {
      EXPECT_NE(std::string(e.what()).find("parameter 'Walls': wall 'ledge' is a segment, and segments touch rigid grains only"),
                std::string::npos)
        << e.what();
    }
}
