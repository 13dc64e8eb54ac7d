#pragma once
// The parameters every sphere (3D DEM) protocol shares, declared and parsed here: subsection
// "Spheres" (the sample), "DEM" (time step, skin, background damping, gravity) and "Contact laws"
// (contact_law.h). Materials (density, friction per pair, walls) come from subsection Materials
// as for disks. A protocol builds its scene from these and drives a DemStepper.
#include <softgrains/dem/clump.h>
#include <softgrains/dem/contact_law.h>
#include <softgrains/dem/dem_stepper.h>
#include <softgrains/dem/sphere_sample.h>
#include <softgrains/grains/material.h>

#include <array>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace softgrains
{
struct RunParameters;

/// The grains a scene is made of: spheres, or rigid clumps of spheres of one radius r (the
/// radius the size distribution gives the body): rods, crosses and stars of 'Spheres per arm'
/// spheres whose arms span 'Arm length' end to end (seed 000: L = 6 R), or bumpy spheres (a core
/// of radius r and 'Bumps' spheres of 'Bump radius ratio' r centred on its surface).
struct GrainShape
{
  enum class Kind
  {
    sphere,
    rod,   ///< one arm along x
    cross, ///< arms along x and y
    star,  ///< arms along x, y and z
    bumpy  ///< bumpy sphere
  };
  Kind     kind            = Kind::sphere;
  unsigned spheres_per_arm = 3;
  double   arm_length      = 6.;  ///< in sphere radii, end to end
  unsigned bumps           = 12;
  double   bump_ratio      = 0.4;
  /// The spheres at r = 1 (an arm's centres from -(L/2 - 1) to L/2 - 1, the shared centre once).
  std::vector<SphereSpec> spheres() const;
  /// Centre spacing of an arm over the sphere radius, (L - 2) / (n - 1).
  double spacing() const;
  /// Seed 000's bumpiness mu_meso = 1 - f_n / R, f_n = sqrt(R^2 - (s/2)^2) the radius of the neck
  /// between two neighbours of an arm (0: smooth, 1: touching spheres); 0 for spheres and bumpy
  /// spheres.
  double bumpiness() const;
  std::string name() const;
};

struct SphereSceneSettings
{
  unsigned    n            = 1000; ///< bodies
  unsigned    dimension    = 3;    ///< 2: disks in a plane (Domain::planar)
  SphereSizes sizes;
  GrainShape  shape;
  double      gas_fraction = 0.3;           ///< volume (2D: area) fraction of the random gas
  Vec3        aspect       = Vec3::Ones();  ///< box sides relative to each other
  unsigned    seed         = 1;
  double      time_step    = 0.;            ///< s; 0: automatic
  double      steps_per_contact = 50.;      ///< the automatic step: t_c / this
  double      skin         = 0.1;           ///< Verlet skin / mean diameter
  double      translational_damping = 0., rotational_damping = 0.;
  Vec3        gravity      = Vec3::Zero();
  unsigned    rattler_contacts = 4; ///< the parameter's 0 (its default): dimension + 1
  bool        write_lammps_data = false; ///< the starting gas as a LAMMPS data file (initial.data)
  std::shared_ptr<const ContactLaws> laws;  ///< set when a sphere protocol is selected
  MaterialTable                      materials;

  /// Subsections Spheres, DEM and Contact laws.
  static void declare_parameters(dealii::ParameterHandler &prm);
  /// Parses them into p.spheres; the laws (which need the material table) only when selected.
  static void parse_parameters(dealii::ParameterHandler &prm, RunParameters &p, bool selected);
};

/// A sphere scene: its bodies, its box and its walls.
struct SphereScene
{
  Particles particles;
  Domain    domain;
  Walls     walls;
};

/// The random gas of the settings in a periodic box of the given aspect (Göncü & Luding, Sec. 2).
SphereScene periodic_gas(const RunParameters &p);
/// The random gas of the settings: its bodies drawn once (materials, radii, a clump's shape at
/// r = 1), then placed in a region.
class RandomGas
{
public:
  explicit RandomGas(const RunParameters &p);
  /// The bodies' solid volume (before they are placed).
  double solid_volume() const;
  /// The bodies in the cuboid [lo, lo + L] (periodic per axis; inside a cylinder of radius R_c > 0
  /// about the z axis through its centre): their bounding spheres kept inside the faces, placed
  /// by random sequential addition, clumps turned at random (uniform rotations).
  SphereScene place(const Vec3 &lo, const Vec3 &L, std::array<bool, 3> periodic, double R_c) const;

private:
  const RunParameters  &p_;
  std::vector<unsigned> material_;
  std::vector<double>   radius_;
  ClumpShape            unit_; ///< at r = 1 (clumps only)
  bool                  clumps_ = false;
};
/// The stepper's settings for a scene: the time step given, or min t_c / steps per contact.
DemSettings dem_settings(const RunParameters &p, const SphereScene &scene);
/// The bodies (single spheres) as a LAMMPS data file, atom_style sphere (id type diameter density
/// x y z; types = materials + 1), box as the domain's: the same start for a side-by-side run.
std::string lammps_data(const RunParameters &p, const SphereScene &scene);
/// Two lines for the log: the scene, the laws of its material pairs, the time step.
void describe_sphere_scene(std::ostream &log, const RunParameters &p, const SphereScene &scene, const DemSettings &s);
} // namespace softgrains
