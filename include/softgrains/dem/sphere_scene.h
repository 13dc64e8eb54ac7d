#pragma once
// The parameters every sphere (3D DEM) protocol shares, declared and parsed here: subsection
// "Spheres" (the sample), "DEM" (time step, skin, background damping, gravity) and "Contact laws"
// (contact_law.h). Materials (density, friction per pair, walls) come from subsection Materials
// as for disks. A protocol builds its scene from these and drives a DemStepper.
#include <softgrains/dem/contact_law.h>
#include <softgrains/dem/dem_stepper.h>
#include <softgrains/dem/sphere_sample.h>
#include <softgrains/grains/material.h>

#include <memory>
#include <ostream>

namespace softgrains
{
struct RunParameters;

struct SphereSceneSettings
{
  unsigned    n            = 1000;
  SphereSizes sizes;
  double      gas_fraction = 0.3;           ///< volume fraction of the random gas
  Vec3        aspect       = Vec3::Ones();  ///< box sides relative to each other
  unsigned    seed         = 1;
  double      time_step    = 0.;            ///< s; 0: automatic
  double      steps_per_contact = 50.;      ///< the automatic step: t_c / this
  double      skin         = 0.1;           ///< Verlet skin / mean diameter
  double      translational_damping = 0., rotational_damping = 0.;
  Vec3        gravity      = Vec3::Zero();
  unsigned    rattler_contacts = 4;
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
/// The particles of a sample (densities from the materials).
void add_spheres(const RunParameters &p, const SphereSample &sample, Particles &particles);
/// The stepper's settings for a scene: the time step given, or min t_c / steps per contact.
DemSettings dem_settings(const RunParameters &p, const SphereScene &scene);
/// The bodies (single spheres) as a LAMMPS data file, atom_style sphere (id type diameter density
/// x y z; types = materials + 1), box as the domain's: the same start for a side-by-side run.
std::string lammps_data(const RunParameters &p, const SphereScene &scene);
/// Two lines for the log: the scene, the laws of its material pairs, the time step.
void describe_sphere_scene(std::ostream &log, const RunParameters &p, const SphereScene &scene, const DemSettings &s);
} // namespace softgrains
