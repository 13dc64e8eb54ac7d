#pragma once
// Isotropic compaction in a pressure-controlled box of four force-driven walls.
#include <softgrains/nscd/moreau_jean.h>
#include <softgrains/observables/state_observables.h>
#include <softgrains/scene/sample_generation.h>

#include <functional>
#include <ostream>
#include <vector>

namespace softgrains
{
struct CompactionSettings
{
  std::vector<double> levels = {1e-4};  ///< P/E, increasing
  double        young_modulus   = 1e7;  ///< Pa, the unit of the pressure levels
  unsigned      ramp_steps      = 1000; ///< steps to move from one level to the next
  unsigned      hold_window     = 500;  ///< steps between two stability checks
  double        stability_tol   = 5e-4; ///< relative change of phi over a window
  /// With > 0, a level is stable only when also KE <= this x P V (V the box area): phi alone
  /// misses grains that keep turning without changing phi (docs/design.md).
  double        kinetic_tol     = 0.;
  unsigned long max_level_steps = 200000;
  double        wall_mass       = 0.;   ///< kg/m; 0 = total grain mass / sqrt(N)
  unsigned      progress_every  = 2000; ///< steps between progress lines (0 = none)
};

/// One row per stable state.
struct StableState
{
  unsigned         level = 0;
  double           P_over_E = 0., P = 0.;
  unsigned long    step = 0, level_steps = 0;
  double           time = 0.;
  bool             stable = true; ///< false if the level hit max_level_steps
  StateObservables obs;
  NlgsReport       nlgs;           ///< of the last step
  double           mean_sweeps = 0.; ///< over the level
  double           wall_time = 0.;   ///< s since the start of the run
  /// Strains relative to the first stable state of the run (the reference phi0, V_l,0):
  /// eps_v = -ln(phi0 / phi); with Voronoi cells, the mean over grains of
  /// eps_c,l = -ln(V_l / V_l,0) (Cantor 2020). Bulk modulus K = dP/d eps_v by centred
  /// differences over neighbouring states (one-sided at the ends), filled after the run.
  double           eps_v = 0., voronoi_strain = 0., voronoi_strain_sd = 0., K_over_E = 0.;
};

/// Builds the scene of a sample in its box: grains, then walls bottom, right, top, left
/// (force-driven). Materials and gravity come from the caller.
void add_box_walls(Scene &scene, double width, double height, WallMode mode, double wall_mass);

/// Applies the pressure levels in turn: each is reached by a geometric ramp over ramp_steps,
/// then held until phi changes by less than stability_tol (relative) over hold_window steps;
/// then one StableState is recorded and on_state is called. The four walls are force-driven,
/// force = P x the current length of the loaded side.
class CompactionDriver
{
public:
  CompactionDriver(Scene &scene, MoreauJean &stepper, const CompactionSettings &settings,
                   const ObservableSettings &obs, std::ostream &log);
  std::vector<StableState> run(const std::function<void(const StableState &)> &on_state = {});

  /// Inner faces of the walls: lo = (left, bottom), hi = (right, top).
  void box(Vec2 &lo, Vec2 &hi) const;

private:
  void apply_pressure(double P);

  Scene             &scene_;
  MoreauJean        &stepper_;
  CompactionSettings settings_;
  ObservableSettings obs_;
  std::ostream      &log_;
};
} // namespace softgrains
