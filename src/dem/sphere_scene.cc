#include <softgrains/dem/sphere_scene.h>
#include <softgrains/io/parameter_helpers.h>
#include <softgrains/io/parameters.h>
#include <softgrains/io/run_output.h>

#include <deal.II/base/parameter_handler.h>

#include <cmath>
#include <cstdio>

namespace softgrains
{
using dealii::ParameterHandler;
namespace Patterns = dealii::Patterns;

void SphereSceneSettings::declare_parameters(ParameterHandler &prm)
{
  prm.enter_subsection("Spheres");
  prm.declare_entry("Number of spheres", "1000", Patterns::Integer(2), "Number of spheres N (3D sphere protocols).");
  prm.declare_entry("Dimension", "3", Patterns::Integer(2, 3),
                    "3: spheres in a 3D box. 2: disks in the plane z = 0, per unit thickness (m = pi rho R^2, I = m R^2 / 2, "
                    "the box periodic in x and y and 1 m deep, so that volume fractions are area fractions and "
                    "the pressure is (sigma_xx + sigma_yy) / 2 [N/m^2 per metre]); the same contact laws (a disk contact "
                    "is a sphere contact in the plane; Hertz-Mindlin between disks is the sphere law, not a 2D line "
                    "contact). Isotropic cycle only, single spheres only.");
  prm.declare_entry("Mean radius", "1e-3", Patterns::Double(0.), "Mean radius <r> [m], > 0.");
  prm.declare_entry("Size distribution", "uniform", Patterns::Selection("uniform|by material"),
                    "uniform: radii uniform in [r_min, r_max] with r_max / r_min = 'Polydispersity' and mean <r> "
                    "(Göncü & Luding); by material: the spheres of material k have radius <r> times the k-th "
                    "'Material radius ratios' (seed 003: d_B = alpha d_A).");
  prm.declare_entry("Polydispersity", "1.5", Patterns::Double(1.), "w = r_max / r_min of the uniform distribution [-], >= 1.");
  prm.declare_entry("Material radius ratios", "1", Patterns::List(Patterns::Double(0.)),
                    "Radius of each material over <r> (Size distribution = by material), one per material.");
  prm.declare_entry("Gas volume fraction", "0.3", Patterns::Double(0., 0.45),
                    "Volume fraction of the random gas the spheres start from (Göncü & Luding: 0.3), < 0.45 (random "
                    "sequential addition jams near 0.38 for equal spheres).");
  prm.declare_entry("Box aspect", "1, 1, 1", Patterns::List(Patterns::Double(0.), 3, 3),
                    "The periodic box's sides relative to each other (x, y, z).");
  prm.declare_entry("Seed", "1", Patterns::Integer(0), "Random seed of the radii, materials, positions and orientations.");
  prm.declare_entry("Grain shape", "sphere", Patterns::Selection("sphere|rod|cross|star|bumpy sphere"),
                    "sphere; or rigid clumps of spheres of the body's radius r: rod (one arm along x), cross (arms "
                    "along x and y), star (x, y, z) of 'Spheres per arm' spheres spanning 'Arm length' (seed 000), "
                    "or bumpy sphere (a core and 'Bumps' spheres on its surface). 'Number of spheres' counts bodies.");
  prm.declare_entry("Spheres per arm", "3", Patterns::Integer(2, 64),
                    "Spheres along an arm of a rod, cross or star, >= 2; their spacing (L - 2r)/(n - 1) must not "
                    "exceed 2r (touching), and sets seed 000's bumpiness mu_meso = 1 - sqrt(1 - (s/2r)^2).");
  prm.declare_entry("Arm length", "6", Patterns::Double(2.), "An arm's length end to end over r [-] (seed 000: 6), > 2.");
  prm.declare_entry("Bumps", "12", Patterns::Integer(1, 1000), "Bumps of a bumpy sphere, spread evenly on its core.");
  prm.declare_entry("Bump radius ratio", "0.4", Patterns::Double(0.), "A bump's radius over the core's [-], > 0.");
  prm.declare_entry("Rattler contacts", "0", Patterns::Integer(0, 12),
                    "A body with fewer contacts is a rattler (removed until none is left) for Z* [-]; 0: the dimension "
                    "plus one (4 for spheres, Göncü & Luding; 3 for disks).");
  prm.declare_entry("Write LAMMPS data", "false", Patterns::Bool(),
                    "Write the starting spheres as a LAMMPS data file <output>/initial.data (atom_style sphere), for "
                    "a side-by-side run from the same configuration (scripts/lammps_isotropic.py).");
  prm.leave_subsection();

  prm.enter_subsection("DEM");
  prm.declare_entry("Time step", "0", Patterns::Double(0.),
                    "Explicit time step [s]; 0: the collision time t_c of the lightest pair of the laws over "
                    "'Steps per contact time'. The step is checked against the stiffest contact as the run goes "
                    "(omega dt <= 0.5) and the run stops if it does not resolve it.");
  prm.declare_entry("Steps per contact time", "50", Patterns::Double(5.), "t_c / dt of the automatic step, >= 5.");
  prm.declare_entry("Skin", "0.1", Patterns::Double(0.), "Verlet-list skin over the mean diameter [-], > 0.");
  prm.declare_entry("Translational damping", "0", Patterns::Double(0.),
                    "Background damping gamma_r: F = -gamma_r v [kg/s] (Göncü & Luding, Table 1: 1e-4 kg/s).");
  prm.declare_entry("Rotational damping", "0", Patterns::Double(0.),
                    "Background damping gamma_rot: T = -gamma_rot r^2 omega with r the body's (first) sphere radius "
                    "[kg/s] (Göncü & Luding, Table 1: 2e-5 kg/s).");
  prm.declare_entry("Gravity", "0, 0, 0", Patterns::List(Patterns::Double(), 3, 3), "Gravity g (x, y, z) [m/s^2].");
  prm.leave_subsection();

  declare_contact_law_parameters(prm);
}

void SphereSceneSettings::parse_parameters(ParameterHandler &prm, RunParameters &p, bool selected)
{
  SphereSceneSettings &s = p.spheres;
  prm.enter_subsection("Spheres");
  s.n                 = prm.get_integer("Number of spheres");
  s.dimension         = prm.get_integer("Dimension");
  s.sizes.mean_radius = prm.get_double("Mean radius");
  s.sizes.kind        = prm.get("Size distribution") == "uniform" ? SphereSizes::Kind::uniform : SphereSizes::Kind::by_material;
  s.sizes.w           = prm.get_double("Polydispersity");
  s.sizes.ratio       = doubles(prm.get("Material radius ratios"));
  s.gas_fraction      = prm.get_double("Gas volume fraction");
  const auto a        = doubles(prm.get("Box aspect"));
  s.aspect            = Vec3(a[0], a[1], a[2]);
  s.seed              = prm.get_integer("Seed");
  {
    const std::string k = prm.get("Grain shape");
    s.shape.kind = k == "rod"            ? GrainShape::Kind::rod
                   : k == "cross"        ? GrainShape::Kind::cross
                   : k == "star"         ? GrainShape::Kind::star
                   : k == "bumpy sphere" ? GrainShape::Kind::bumpy
                                         : GrainShape::Kind::sphere;
    s.shape.spheres_per_arm = prm.get_integer("Spheres per arm");
    s.shape.arm_length      = prm.get_double("Arm length");
    s.shape.bumps           = prm.get_integer("Bumps");
    s.shape.bump_ratio      = prm.get_double("Bump radius ratio");
  }
  s.rattler_contacts  = prm.get_integer("Rattler contacts");
  if (s.rattler_contacts == 0)
    s.rattler_contacts = s.dimension + 1;
  s.write_lammps_data = prm.get_bool("Write LAMMPS data");
  prm.leave_subsection();
  prm.enter_subsection("DEM");
  s.time_step             = prm.get_double("Time step");
  s.steps_per_contact     = prm.get_double("Steps per contact time");
  s.skin                  = prm.get_double("Skin");
  s.translational_damping = prm.get_double("Translational damping");
  s.rotational_damping    = prm.get_double("Rotational damping");
  const auto g            = doubles(prm.get("Gravity"));
  s.gravity               = Vec3(g[0], g[1], g[2]);
  prm.leave_subsection();
  if (!selected)
    return;
  const std::string &f = p.file;
  if (!(s.sizes.mean_radius > 0.))
    invalid(f, "subsection Spheres, parameter 'Mean radius'", "must be > 0 (m)");
  if (!(s.gas_fraction > 0.))
    invalid(f, "subsection Spheres, parameter 'Gas volume fraction'", "must be in (0, 0.45)");
  if (!(s.aspect.minCoeff() > 0.))
    invalid(f, "subsection Spheres, parameter 'Box aspect'", "every side must be > 0");
  if (!(s.skin > 0.))
    invalid(f, "subsection DEM, parameter 'Skin'", "must be > 0");
  if (s.sizes.kind == SphereSizes::Kind::by_material && s.sizes.ratio.size() != p.materials.size())
    invalid(f, "subsection Spheres, parameter 'Material radius ratios'",
            "needs one value per material (" + std::to_string(p.materials.size()) + ")");
  for (double r : s.sizes.ratio)
    if (!(r > 0.))
      invalid(f, "subsection Spheres, parameter 'Material radius ratios'", "every ratio must be > 0");
  const GrainShape &gs   = s.shape;
  const bool        arms = gs.kind == GrainShape::Kind::rod || gs.kind == GrainShape::Kind::cross || gs.kind == GrainShape::Kind::star;
  if (arms && !(gs.arm_length > 2. + 1e-9))
    invalid(f, "subsection Spheres, parameter 'Arm length'", "must exceed 2 (an arm 2 r long is one sphere: use 'Grain shape' = sphere)");
  if (arms && gs.spacing() > 2. + 1e-12)
    invalid(f, "subsection Spheres, parameter 'Spheres per arm'",
            std::to_string(gs.spheres_per_arm) + " spheres over 'Arm length' " + csv_number(gs.arm_length) +
              " leave gaps (spacing " + csv_number(gs.spacing(), 4) + " r > 2 r): use at least " +
              std::to_string(static_cast<unsigned>(std::ceil((gs.arm_length - 2.) / 2.)) + 1) + " spheres per arm");
  if (gs.kind == GrainShape::Kind::bumpy && !(gs.bump_ratio > 0.))
    invalid(f, "subsection Spheres, parameter 'Bump radius ratio'", "must be > 0");
  if (s.dimension == 2 && gs.kind != GrainShape::Kind::sphere)
    invalid(f, "subsection Spheres, parameter 'Grain shape'", "must be sphere (disks) with 'Dimension' = 2, not " + gs.name());
  if (s.dimension == 2 && s.gravity.z() != 0.)
    invalid(f, "subsection DEM, parameter 'Gravity'", "must lie in the plane (z = 0) with subsection Spheres, 'Dimension' = 2");
  if (s.dimension == 2 && s.write_lammps_data)
    invalid(f, "subsection Spheres, parameter 'Write LAMMPS data'", "writes 3D spheres only ('Dimension' is 2)");
  if (gs.kind != GrainShape::Kind::sphere && s.write_lammps_data)
    invalid(f, "subsection Spheres, parameter 'Write LAMMPS data'", "writes single spheres only ('Grain shape' is " + gs.name() + ")");
  s.materials = MaterialTable(p.materials, p.friction_rule, p.wall_friction, p.friction_table);
  s.laws = std::make_shared<const ContactLaws>(parse_contact_laws(prm, s.materials, f));
}

std::vector<SphereSpec> GrainShape::spheres() const
{
  using K = Kind;
  if (kind == K::sphere)
    return {{Vec3::Zero(), 1.}};
  if (kind == K::bumpy)
    return bumpy_sphere(1., bumps, bump_ratio);
  const int               arms = kind == K::rod ? 1 : kind == K::cross ? 2 : 3;
  const unsigned          n    = spheres_per_arm;
  const double            half = 0.5 * arm_length - 1., s = spacing();
  std::vector<SphereSpec> out;
  for (int a = 0; a < arms; ++a)
    for (unsigned k = 0; k < n; ++k)
      {
        const double t = -half + k * s;
        if (a > 0 && std::abs(t) < 1e-9 * half) // the centre sphere, shared
          continue;
        Vec3 x = Vec3::Zero();
        x[a]   = t;
        out.push_back({x, 1.});
      }
  return out;
}

double GrainShape::spacing() const { return spheres_per_arm > 1 ? (arm_length - 2.) / (spheres_per_arm - 1) : 0.; }

double GrainShape::bumpiness() const
{
  if (kind == Kind::sphere || kind == Kind::bumpy)
    return 0.;
  const double h = 0.5 * spacing();
  return 1. - std::sqrt(std::max(0., 1. - h * h));
}

std::string GrainShape::name() const
{
  switch (kind)
    {
    case Kind::sphere: return "sphere";
    case Kind::rod: return "rod";
    case Kind::cross: return "cross";
    case Kind::star: return "star";
    case Kind::bumpy: return "bumpy sphere";
    }
  return "?";
}

RandomGas::RandomGas(const RunParameters &p) : p_(p)
{
  const SphereSceneSettings &s = p.spheres;
  material_                    = assign_materials(s.n, p.material_fractions, s.seed);
  radius_                      = sphere_radii(s.sizes, material_, s.seed);
  clumps_                      = s.shape.kind != GrainShape::Kind::sphere;
  if (clumps_)
    unit_ = clump_shape(s.shape.spheres());
}

double RandomGas::solid_volume() const
{
  if (p_.spheres.dimension == 2) // disks of unit thickness
    return disk_area(radius_);
  const double v = sphere_volume(radius_);
  return clumps_ ? v * unit_.volume / (4. / 3. * M_PI) : v;
}

SphereScene RandomGas::place(const Vec3 &lo, const Vec3 &L, std::array<bool, 3> periodic, double R_c) const
{
  const RunParameters &p = p_;
  SphereScene          scene;
  scene.domain.lo       = lo;
  scene.domain.L        = L;
  scene.domain.periodic = periodic;
  scene.domain.planar   = p.spheres.dimension == 2;
  if (!clumps_)
    {
      const bool         planar = scene.domain.planar;
      const SphereSample sample = place_spheres(radius_, material_, lo, L, periodic, R_c, p.spheres.seed, planar);
      for (std::size_t i = 0; i < radius_.size(); ++i)
        if (planar)
          scene.particles.add_disk(sample.centres[i], radius_[i], p.materials[material_[i]].density, material_[i]);
        else
          scene.particles.add_sphere(sample.centres[i], radius_[i], p.materials[material_[i]].density, material_[i]);
      return scene;
    }
  std::vector<ClumpShape>              shapes(radius_.size(), unit_);
  std::vector<std::vector<SphereSpec>> bodies(radius_.size());
  for (std::size_t i = 0; i < radius_.size(); ++i)
    {
      ClumpShape  &c = shapes[i]; // scaled to r
      const double r = radius_[i];
      for (SphereSpec &sp : c.spheres)
        {
          sp.offset *= r;
          sp.radius *= r;
        }
      c.volume *= r * r * r;
      c.inertia *= std::pow(r, 5);
      c.bounding_radius *= r;
      bodies[i] = c.spheres;
    }
  const BodySample sample = place_bodies(bodies, lo, L, periodic, R_c, p.spheres.seed);
  for (std::size_t i = 0; i < radius_.size(); ++i)
    add_clump(scene.particles, shapes[i], p.materials[material_[i]].density, sample.centres[i], sample.orientations[i],
              material_[i]);
  scene.particles.update_sphere_positions();
  return scene;
}

SphereScene periodic_gas(const RunParameters &p)
{
  const SphereSceneSettings &s = p.spheres;
  // Sides in the ratio of the aspect, volume solid / v_gas.
  const RandomGas gas(p);
  if (s.dimension == 2) // x and y in the ratio of the aspect, area solid / v_gas; 1 m deep about z = 0
    {
      const double unit = std::sqrt(gas.solid_volume() / s.gas_fraction / (s.aspect.x() * s.aspect.y()));
      return gas.place(Vec3(0., 0., -0.5), Vec3(unit * s.aspect.x(), unit * s.aspect.y(), 1.), {{true, true, false}}, 0.);
    }
  const double unit = std::cbrt(gas.solid_volume() / s.gas_fraction / s.aspect.prod());
  return gas.place(Vec3::Zero(), unit * s.aspect, {{true, true, true}}, 0.);
}

DemSettings dem_settings(const RunParameters &p, const SphereScene &scene)
{
  const SphereSceneSettings &s = p.spheres;
  DemSettings                d;
  d.dt = s.time_step > 0. ? s.time_step
                          : DemStepper::time_step(scene.particles, *s.laws, s.steps_per_contact, !scene.walls.empty());
  d.skin                  = s.skin * 2. * s.sizes.mean_radius;
  d.gravity               = s.gravity;
  d.translational_damping = s.translational_damping;
  d.rotational_damping    = s.rotational_damping;
  return d;
}

std::string lammps_data(const RunParameters &p, const SphereScene &scene)
{
  const Particles &P = scene.particles;
  const Domain    &D = scene.domain;
  std::string      o = "LAMMPS data file written by softgrains (" + p.file + ")\n\n";
  char             line[256];
  std::snprintf(line, sizeof line, "%u atoms\n%u atom types\n\n%.17g %.17g xlo xhi\n%.17g %.17g ylo yhi\n%.17g %.17g zlo zhi\n\nAtoms # sphere\n\n",
                P.n_bodies(), static_cast<unsigned>(p.materials.size()), D.lo.x(), D.lo.x() + D.L.x(), D.lo.y(),
                D.lo.y() + D.L.y(), D.lo.z(), D.lo.z() + D.L.z());
  o += line;
  for (unsigned b = 0; b < P.n_bodies(); ++b)
    {
      const unsigned s = P.first_sphere[b];
      std::snprintf(line, sizeof line, "%u %u %.17g %.17g %.17g %.17g %.17g\n", b + 1, P.material[s] + 1u, 2. * P.radius[s],
                    P.mass[b] / P.body_volume[b], P.x[b].x(), P.x[b].y(), P.x[b].z());
      o += line;
    }
  return o;
}

void describe_sphere_scene(std::ostream &log, const RunParameters &p, const SphereScene &scene, const DemSettings &d)
{
  const SphereSceneSettings &s = p.spheres;
  const Particles           &P = scene.particles;
  double                     rmin = 1e300, rmax = 0., mmin = 1e300;
  for (unsigned i = 0; i < P.n_spheres(); ++i)
    {
      rmin = std::min(rmin, P.radius[i]);
      rmax = std::max(rmax, P.radius[i]);
    }
  for (double m : P.mass)
    mmin = std::min(mmin, m);
  char line[400];
  std::snprintf(line, sizeof line,
                "  scene: %u bodies (%u %s; %s), radii %.4g-%.4g m, box %.4g x %.4g x %.4g m, %u walls; time step "
                "%.4g s%s; skin %.3g m\n",
                P.n_bodies(), P.n_spheres(), scene.domain.planar ? "disks in the plane z = 0" : "spheres", s.shape.name().c_str(), rmin, rmax, scene.domain.L.x(), scene.domain.L.y(), scene.domain.L.z(),
                scene.walls.size(), d.dt, s.time_step > 0. ? " (given)" : " (t_c / steps per contact time)", d.skin);
  log << line;
  const ContactLaws &laws = *s.laws;
  for (unsigned a = 0; a < laws.n_materials; ++a)
    for (unsigned b = a; b <= laws.n_materials; ++b)
      {
        const bool   wall  = b == laws.n_materials;
        const double m_eff = wall ? mmin : 0.5 * mmin, R_eff = wall ? rmin : 0.5 * rmin;
        log << "  pair " << a << "-" << (wall ? std::string("wall") : std::to_string(b)) << ": "
            << laws.of(a, b).describe(laws.pair(a, b), m_eff, R_eff) << " (lightest pair)\n";
      }
}
} // namespace softgrains
