#pragma once
// Single-grain calibration (Cantor et al. 2020, Fig. 5): one deformable grain between four
// rigid frictionless walls, box side = grain diameter at the start (phi_p,0 = pi/4).
#include <softgrains/nscd/moreau_jean.h>

#include <functional>
#include <string>
#include <ostream>
#include <vector>

namespace softgrains
{
/// How the box is driven: strain increments (walls moved to a box side) or pressure steps
/// (force-driven walls).
enum class CalibrationControl
{
  strain,
  pressure
};

struct CalibrationSettings
{
  CalibrationControl control = CalibrationControl::strain;
  /// Strain control: target grain packing fractions phi_p = A_grain / L^2, increasing, > pi/4:
  /// the walls are driven (velocity mode) to the box side of each target in ramp_steps, then held.
  std::vector<double> phi_targets;
  /// Pressure control: applied P_p/E levels, increasing; the wall forces ramp linearly from the
  /// previous level in ramp_steps (1 = a sudden step), then are held.
  std::vector<double> pressure_levels;
  /// Mass of each force-driven wall [kg/m]; 0 = the grain's mass.
  double        wall_mass       = 0.;
  double        young_modulus   = 1e7;
  unsigned      ramp_steps      = 200;
  unsigned      hold_window     = 100;
  /// Relative change over a hold window of P_p (strain control) or of phi_p (pressure control).
  double        stability_tol   = 1e-4;
  /// Pressure control: an increment is stable only when also the measured wall pressure P_p
  /// matches the applied one, |P_p / P - 1| <= this: a box whose walls did not move (a time step
  /// far below the case's time scale) keeps phi_p constant without carrying the load.
  double        balance_tol     = 1e-3;
  unsigned long max_level_steps = 20000;
  unsigned      progress_every  = 0;
};

struct CalibrationState
{
  unsigned      increment = 0;
  double        phi_p = 0., P_p = 0., P_over_E = 0., eps_v = 0., K_p_over_E = 0.;
  double        P_applied_over_E = 0.;     ///< pressure control: the applied level (else 0)
  double        J_min = 0., J_max = 0.;    ///< pointwise over the grain's quadrature points
  double        area_change = 0.;          ///< A/A0 - 1
  double        max_penetration = 0.;      ///< m, node-to-wall
  unsigned long steps = 0;
  bool          stable = true;
  std::string   reason;                    ///< why not stable (empty when stable)
  unsigned      newton_iterations = 0;     ///< of the last step
  double        wall_time = 0.;
};

/// The scene: grain 0 of scene.deformable, and the four walls of add_box_walls at x, y in
/// [0, 2R]. The driver sets the walls' mode (velocity for strain control, force for pressure
/// control). P_p is always the measured one: the normal contact forces on the walls over 4 L.
class CalibrationDriver
{
public:
  CalibrationDriver(Scene &scene, MoreauJean &stepper, const CalibrationSettings &s, std::ostream &log);
  /// Runs the increments; K_p = dP_p/d eps_v (centred differences) is filled at the end.
  std::vector<CalibrationState> run(const std::function<void(const CalibrationState &)> &on_state = {});

private:
  Vec2   box_lengths() const; ///< (L_x, L_y) between the walls
  double box_side() const;
  double box_area() const;
  /// Walls' forces for the pressure P [Pa] on the current sides.
  void   apply_pressure(double P);
  double wall_pressure() const;

  Scene              &scene_;
  MoreauJean         &stepper_;
  CalibrationSettings settings_;
  std::ostream       &log_;
};
} // namespace softgrains
