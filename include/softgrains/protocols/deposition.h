#pragma once
// Protocols "box compression" and "pouring" (3D spheres under gravity, seed 003, Fig. 1): packings
// whose density is set by friction and the way they were made, measured in their bulk.
//
// Box compression: the spheres start as a random gas in a box of 'Initial side' x 'Initial side' x
// 'Height' (in mean diameters d; periodic in x and y, a floor and a ceiling), settle under gravity
// for 'Settling time' into a loose layer, then x and y shrink at the true strain rate 'Strain rate'
// (z fixed) down to 'Final side', and the packing relaxes until it is settled (seed 003: 140 d x
// 140 d x 50 d, 0.0025 / tau down to 30 d, 100 tau before and after).
// Pouring: the spheres start as a random gas in a vertical cylinder (or square box) of 'Container
// diameter' above a floor (Spheres/Gas volume fraction sets its height) and fall into it until
// settled (seed 003: a cylinder of 40 d; seed 000: a box of 0.1 m, clumps of spheres). Clumps
// (Spheres/Grain shape) deposit the same way.
//
// Times are in tau = sqrt(d / |g|), lengths in d = 2 <r> (seed 003's units with d_A = d). Gravity
// must point along -z. The packing is settled when the translational kinetic energy per body is
// below 'Settled kinetic energy' times m g d on two rows in a row (m: the mean body mass; spins are left out: a sphere
// spinning in its cage among nearly frictionless contacts keeps its spin, 2e-6 m g d per body at
// mu = 0.01, without moving the packing); a run that does not settle in the
// time allowed writes its rows and stops with NumericalError (not a success). The packing fraction
// and the coordination number are those of the bulk: 'Wall exclusion' away from the floor and the
// cylinder, 'Surface exclusion' below the free surface (packing_region.h).
#include <softgrains/protocols/protocol.h>
#include <softgrains/protocols/sphere_run.h>

#include <string>

namespace softgrains
{
struct DepositionSettings
{
  double settling_time     = 100.; ///< tau: box compression: before it (fixed); pouring: at most
  double settled_energy    = 1e-6; ///< translational kinetic energy per body / (m g d)
  double wall_exclusion    = 2.;   ///< d
  double surface_exclusion = 2.;   ///< d
  double line_spacing      = 0.05; ///< d: the x, y grid of the packing-fraction lines
  double output_interval   = 2.;   ///< tau between rows
  /// Its parameters in the protocol's subsection (entered by the caller).
  static void declare_parameters(dealii::ParameterHandler &prm, const char *settling_doc);
  static DepositionSettings parse_parameters(dealii::ParameterHandler &prm, const RunParameters &p,
                                             const std::string &where, bool selected);
};

struct BoxCompressionSettings
{
  double initial_side    = 140.;   ///< d
  double final_side      = 30.;    ///< d
  double height          = 50.;    ///< d
  double strain_rate     = 0.0025; ///< 1/tau, true strain rate of x and y
  double relaxation_time = 100.;   ///< tau, at most, after the compression
  DepositionSettings deposition;
};

struct PouringSettings
{
  std::string container      = "cylinder"; ///< cylinder | box
  double      container_diameter = 40.; ///< d: the cylinder's diameter or the box's side
  DepositionSettings deposition;
};

class BoxCompressionProtocol : public Protocol
{
public:
  /// Subsection "Box compression".
  static void declare_parameters(dealii::ParameterHandler &prm);
  static void parse_parameters(dealii::ParameterHandler &prm, RunParameters &p, bool selected);
  std::string name() const override { return "box compression"; }
  bool        resumable() const override { return false; }
  int         run(const RunParameters &p, bool resume) const override;
};

class PouringProtocol : public Protocol
{
public:
  /// Subsection "Pouring".
  static void declare_parameters(dealii::ParameterHandler &prm);
  static void parse_parameters(dealii::ParameterHandler &prm, RunParameters &p, bool selected);
  std::string name() const override { return "pouring"; }
  bool        resumable() const override { return false; }
  int         run(const RunParameters &p, bool resume) const override;
};
} // namespace softgrains
