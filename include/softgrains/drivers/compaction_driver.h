#pragma once
// Isotropic compaction in a pressure-controlled box of four force-driven walls.
#include <softgrains/nscd/moreau_jean.h>
#include <softgrains/observables/state_observables.h>
#include <softgrains/scene/sample_generation.h>

#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <ostream>
#include <vector>

namespace softgrains
{
struct CompactionSettings
{
  std::vector<double> levels = {1e-4};  ///< P/E, in the order they are applied
  /// Branch of each level (empty: all 0): 0 the first loading, 1 its unloading, 2 the reloading,
  /// 3 the second unloading, ... ('Unloading levels' and 'Cycles', compaction protocol).
  std::vector<unsigned> branch;
  unsigned branch_of(unsigned level) const { return level < branch.size() ? branch[level] : 0u; }
  double        young_modulus   = 1e7;  ///< Pa, the unit of the pressure levels
  unsigned      ramp_steps      = 1000; ///< steps to move from one level to the next
  /// The first level's ramp starts at this fraction of it (1: the level is applied at once, for a
  /// sample already at that pressure, e.g. after its friction changed).
  double        initial_pressure_fraction = 0.01;
  unsigned      hold_window     = 500;  ///< steps between two stability checks
  double        stability_tol   = 5e-4; ///< relative change of phi over a window
  /// With > 0, a level is stable only when also the translational KE (centre-of-mass motion of
  /// the grains) <= this x P V (V the box area): phi alone passes grains still sliding past
  /// each other slowly; spinning rattlers, which keep their energy, do not count (docs/design.md).
  double        kinetic_tol     = 0.;
  /// Measure tested against kinetic_tol: false, the translational KE at the check; true, its
  /// mean over the hold window just done (an instant can fall in a trough of an oscillation).
  bool          kinetic_window_mean = false;
  /// true: the kinetic energy tested is that of the grains' motion relative to their common
  /// centre of mass. Four force-driven walls hold the sample nowhere: a net momentum drifts
  /// grains and walls together for ever, and a drifting sample is static in its own frame.
  bool          kinetic_centre_of_mass_frame = false;
  /// With > 0, a level is stable only when also the granular stress balances the walls:
  /// |P_sigma / P - 1| <= this (on by default: a state whose contacts do not carry the applied
  /// load is not static, whatever phi does). A slow stress relaxation changes phi too little to see at low
  /// pressure (1500 grains: 1.2 % off at P/E = 2e-5 with phi and KE both passed).
  double        stress_tol      = 1e-2;
  unsigned long max_level_steps = 200000;
  double        wall_mass       = 0.;   ///< kg/m; 0 = total grain mass / sqrt(N)
  /// Quasi-static mass scaling, one factor per level (Scene::set_mass_scale at the level's
  /// start); empty: none. From 'Mass scaling' (io/parameters.cc).
  std::vector<double> mass_scale;
  unsigned      progress_every  = 2000; ///< steps between progress lines (0 = none)
  /// Wall seconds between two checkpoints inside a level (a checkpoint is also taken at every
  /// stable state and on SIGINT/SIGTERM); 0 = no checkpoints.
  double        checkpoint_seconds = 600.;
};

/// One row per stable state.
struct StableState
{
  unsigned         level = 0;
  double           P_over_E = 0., P = 0.;
  unsigned long    step = 0, level_steps = 0;
  double           time = 0.;
  bool             stable = true; ///< false if the level hit max_level_steps
  std::string      reason;        ///< why it is not stable: the criterion that failed last
  StateObservables obs;
  SolverReport       nlgs;           ///< of the last step
  double           mean_sweeps = 0.; ///< over the level
  double           wall_time = 0.;   ///< s since the start of the run
  double           analysis_time = 0.; ///< s spent measuring this state (observables, Voronoi)
  /// Strains relative to the first stable state of the run (the reference phi0, V_l,0):
  /// eps_v = -ln(phi0 / phi); with Voronoi cells, eps_c,l = -ln(V_l / V_l,0) per grain (Cantor
  /// 2020): voronoi_strain is their mean over the grains (the paper's <eps_c,l>),
  /// voronoi_strain_weighted the mean weighted by V_l,0 (equal to eps_v to first order),
  /// voronoi_strain_sd the spread. Bulk
  /// modulus K = dP/d eps_v by centred differences over neighbouring states (one-sided at the
  /// ends; fill_bulk_modulus), filled when the state is recorded and again after the run.
  double           eps_v = 0., voronoi_strain = 0., voronoi_strain_weighted = 0., voronoi_strain_sd = 0., K_over_E = 0.;
};

/// The grains' own volumetric strain from the reference state ref to s, -ln(S / S_ref) with S =
/// phi times the box area (the solid area). The Voronoi cells tile the box, whose strain is
/// eps_v + solid_strain, so <eps_c,l> follows eps_v + solid_strain; for the paper's
/// incompressible grains solid_strain is 0. At nu = 0.499 it is P / ((lambda + mu) phi),
/// 3e-3 at P/E = 0.5 (docs/validation.md, "Poisson ratio").
inline double solid_strain(const StableState &s, const StableState &ref)
{
  const double S = s.obs.phi * (s.obs.box_hi - s.obs.box_lo).prod(), S_ref = ref.obs.phi * (ref.obs.box_hi - ref.obs.box_lo).prod();
  return S > 0. && S_ref > 0. ? -std::log(S / S_ref) : 0.;
}

/// K = dP/d eps_v of each state: (P_k+1 - P_k-1) / (eps_k+1 - eps_k-1), one-sided at the ends
/// of each branch (neighbours on another branch, settings.branch_of, are not used).
void fill_bulk_modulus(std::vector<StableState> &states, const CompactionSettings &settings);

/// Where a compaction run stands: with the stepper's state (MoreauJean::save_state), enough to
/// resume it exactly.
struct CompactionProgress
{
  unsigned                 level       = 0; ///< index of the level being run
  unsigned long            level_steps = 0; ///< steps done in it
  unsigned long            sweeps      = 0; ///< NLGS sweeps in it
  double                   phi_ref = 0., P_prev = 0.;
  /// Sum of the translational KE over the steps of the current hold window (window mean only).
  double                   ke_window_sum = 0.;
  std::string              reason; ///< the stability criterion that failed last in this level
  SolverReport               rep;
  double                   wall_time = 0.; ///< s of the run so far, over all its sessions
  std::vector<StableState> states;         ///< recorded so far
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
  /// checkpoint(progress) is called at every stable state (after on_state), every
  /// settings.checkpoint_seconds of wall time, and when a SIGINT/SIGTERM arrived (then run()
  /// throws Interrupted); without settings.checkpoint_seconds > 0 it is never called.
  std::vector<StableState> run(const std::function<void(const StableState &)>        &on_state   = {},
                               const std::function<void(const CompactionProgress &)> &checkpoint = {});
  /// The next run() continues from `progress` (the stepper restored from the same checkpoint).
  void resume_from(const CompactionProgress &progress) { resume_ = progress, resuming_ = true; }
  /// Wall time this process spent on the run before run() (building the scene, the rigid
  /// preparation, reading a checkpoint): counted into the states' and checkpoints' wall time,
  /// so that it is the run's whole wall time, also across resumes.
  void count_setup_time(double seconds) { setup_seconds_ = seconds; }

  /// Inner faces of the walls: lo = (left, bottom), hi = (right, top).
  void box(Vec2 &lo, Vec2 &hi) const;

private:
  void apply_pressure(double P);

  Scene             &scene_;
  MoreauJean        &stepper_;
  CompactionSettings settings_;
  ObservableSettings obs_;
  std::ostream      &log_;
  CompactionProgress resume_;
  bool               resuming_ = false;
  double             setup_seconds_ = 0.;
};
} // namespace softgrains
