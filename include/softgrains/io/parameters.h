#pragma once
// Everything a run reads from its .prm file (deal.II ParameterHandler syntax). Declaration,
// parsing and validation live in src/io/parameters.cc, except for the components that declare
// and parse their own parameters: the contact solvers (nscd/contact_solver.h), the protocols
// (protocols/protocol.h: subsections Compaction, Calibration, Dynamics, Biaxial), the scene's
// walls (scene/scene_walls.h), the deformable grains (grains/deformable_settings.h) and their
// Newton loop (NewtonSettings, nscd/moreau_jean.h).
#include <softgrains/drivers/calibration_driver.h>
#include <softgrains/drivers/compaction_driver.h>
#include <softgrains/grains/deformable_settings.h>
#include <softgrains/grains/material.h>
#include <softgrains/nscd/moreau_jean.h>
#include <softgrains/observables/state_observables.h>
#include <softgrains/dem/sphere_scene.h>
#include <softgrains/protocols/biaxial.h>
#include <softgrains/protocols/deposition.h>
#include <softgrains/protocols/isotropic_cycle.h>
#include <softgrains/protocols/triaxial.h>
#include <softgrains/protocols/dynamics.h>
#include <softgrains/protocols/protocol.h>
#include <softgrains/scene/scene_walls.h>
#include <softgrains/scene/sample_generation.h>

#include <ostream>
#include <set>
#include <string>
#include <vector>

namespace softgrains
{
struct RunParameters
{
  std::string file;   ///< the .prm it came from
  std::string driver; ///< the protocol's name (`Driver`): "compaction" or "calibration"
  std::shared_ptr<const Protocol> protocol; ///< what the run does (protocols/protocol.h)
  bool        deformable = false; ///< Grain model = deformable
  unsigned    threads    = 0;     ///< Threads (0: OpenMP's default)
  DeformableGrainSettings grain;  ///< subsection Deformable grains: mesh, Poisson ratio
  NewtonSettings      newton;     ///< subsection Deformable grains: the Newton loop
  CalibrationSettings calibration;

  SceneWalls       walls;    ///< subsection Scene
  DynamicsSettings dynamics; ///< subsection Dynamics
  BiaxialSettings  biaxial;  ///< subsection Biaxial
  SphereSceneSettings    spheres;         ///< 3D sphere protocols: subsections Spheres, DEM, Contact laws
  IsotropicCycleSettings isotropic_cycle; ///< subsection Isotropic cycle
  TriaxialSettings       triaxial;        ///< subsection Triaxial
  BoxCompressionSettings box_compression; ///< subsection Box compression
  PouringSettings        pouring;         ///< subsection Pouring
  SampleSpec  sample;
  std::string positions_file;
  double      box_width = 0., box_height = 0.;
  bool        fixed_rotations = false; ///< Sample/Grain rotations = fixed: rigid disks translate only

  double                young_modulus = 1e7;
  std::vector<Material> materials;
  std::vector<double>   material_fractions;
  FrictionRule          friction_rule = FrictionRule::geometric;
  std::vector<std::tuple<unsigned, unsigned, double>> friction_table;
  double                wall_friction = 0.;
  Vec2                  gravity       = Vec2::Zero();

  TimeSettings       time;
  double             alert_diameters = 0.05;
  std::shared_ptr<const ContactSolver> contact_solver; ///< subsection Contact solver
  CompactionSettings compaction;
  bool               rigid_preparation = false; ///< Compaction/Preparation = rigid
  double             preparation_kinetic_factor = 1.; ///< Compaction/Preparation kinetic energy factor
  double             preparation_time_step      = 0.; ///< Compaction/Preparation time step (0: Time step)
  ObservableSettings observables;

  std::string output_directory;
  bool        snapshots = true;
  bool        plots     = true;
  unsigned    progress_every     = 2000; ///< Output/Progress interval [steps]
  double      checkpoint_seconds = 600.; ///< Output/Checkpoint interval, in s
  /// Every parameter outside subsection Output that differs from its default, one
  /// "set Subsection/Name = value" line each, in deal.II's order: what a checkpoint must match
  /// to be resumed (canonical_fingerprint()).
  std::string fingerprint;
};

/// The fingerprint of a parameter listing (deal.II ShortPRM, or a fingerprint itself, e.g.
/// one stored in an older checkpoint): the lines outside subsection Output whose values differ
/// from the defaults, with their subsection paths.
std::string canonical_fingerprint(const std::string &listing);

/// The canonical fingerprint without the settings `keys` ("Subsection/Name"): what a part of a
/// run depends on when it reads only some parameters (preparation_fingerprint, case_runner.h).
std::string fingerprint_without(const std::string &fingerprint, const std::set<std::string> &keys);

/// Prints every parameter with its default, allowed values and documentation (units included).
void print_parameters(std::ostream &out);

/// Reads and validates a .prm file. Throws InputError with a message naming the file, the line
/// or parameter, and what would be valid.
/// `overrides`: "Subsection/.../Name=value" strings applied after the file (the command line's
/// --set), each checked against the parameter's pattern.
RunParameters read_parameters(const std::string &file, const std::vector<std::string> &overrides = {});
} // namespace softgrains
