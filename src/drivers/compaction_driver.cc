#include <softgrains/drivers/compaction_driver.h>
#include <softgrains/core/parallel.h>
#include <softgrains/io/checkpoint.h>

#include <chrono>
#include <cmath>
#include <cstdio>

namespace softgrains
{
namespace
{
enum WallIndex
{
  bottom = 0,
  right  = 1,
  top    = 2,
  left   = 3
};
} // namespace

void add_box_walls(Scene &scene, double width, double height, WallMode mode, double wall_mass)
{
  const char *names[4]   = {"bottom", "right", "top", "left"};
  const Vec2  normals[4] = {Vec2(0., 1.), Vec2(-1., 0.), Vec2(0., -1.), Vec2(1., 0.)};
  const Vec2  points[4]  = {Vec2(0.5 * width, 0.), Vec2(width, 0.5 * height), Vec2(0.5 * width, height),
                            Vec2(0., 0.5 * height)};
  for (int w = 0; w < 4; ++w)
    {
      Wall wall;
      wall.name   = names[w];
      wall.normal = normals[w];
      wall.mode   = mode;
      wall.mass   = wall_mass;
      scene.add_wall(wall, points[w]);
    }
}

CompactionDriver::CompactionDriver(Scene &scene, MoreauJean &stepper, const CompactionSettings &settings,
                                   const ObservableSettings &obs, std::ostream &log)
  : scene_(scene), stepper_(stepper), settings_(settings), obs_(obs), log_(log)
{
  if (scene.walls.size() != 4)
    throw std::logic_error("CompactionDriver: the scene needs the four walls of add_box_walls()");
}

void CompactionDriver::box(Vec2 &lo, Vec2 &hi) const
{
  lo = Vec2(scene_.position(scene_.wall_body(left)).x(), scene_.position(scene_.wall_body(bottom)).y());
  hi = Vec2(scene_.position(scene_.wall_body(right)).x(), scene_.position(scene_.wall_body(top)).y());
}

void CompactionDriver::apply_pressure(double P)
{
  Vec2 lo, hi;
  box(lo, hi);
  const Vec2 L = hi - lo;
  scene_.walls[bottom].force = scene_.walls[top].force = P * L.x();
  scene_.walls[left].force = scene_.walls[right].force = P * L.y();
}

std::vector<StableState> CompactionDriver::run(const std::function<void(const StableState &)>        &on_state,
                                              const std::function<void(const CompactionProgress &)> &checkpoint)
{
  using Clock   = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  // Rigid grains keep their area; deformable ones are measured in their current shape.
  const double rigid_area = [&] {
    double a = 0.;
    for (unsigned i = 0; i < scene_.n_grains(); ++i)
      a += scene_.grain_area(i);
    return a;
  }();
  auto phi_now = [&]() {
    Vec2 lo, hi;
    box(lo, hi);
    double a = rigid_area;
    for (const DeformableGrain &g : scene_.deformable)
      a += g.state().area;
    return a / (hi - lo).prod();
  };
  // Translation only: a rattler spinning in its cage keeps its rotational energy for ever
  // (nothing dissipates it without friction) and changes neither phi nor the stress
  // (docs/design.md); in the centre-of-mass frame without the sample's drift.
  // The observables without Voronoi cells, for the stability checks.
  auto measure_now = [&](const Vec2 &lo, const Vec2 &hi, double P) {
    ObservableSettings o = obs_;
    o.voronoi            = false;
    return measure_state(scene_, stepper_.contacts(), stepper_.node_contacts(), stepper_.last_step_size(), lo, hi, P, o);
  };
  auto tested_kinetic_energy = [&]() {
    return settings_.kinetic_centre_of_mass_frame ? scene_.relative_translational_kinetic_energy()
                                                  : scene_.translational_kinetic_energy();
  };

  CompactionProgress pr;
  if (resuming_)
    {
      pr = resume_;
      char line[200];
      if (pr.level >= settings_.levels.size())
        std::snprintf(line, sizeof line, "resumed a complete run (%lu steps): the analysis and the output are redone\n",
                      stepper_.steps());
      else
        std::snprintf(line, sizeof line, "resumed at level %u/%zu, step %lu of the level (step %lu of the run)\n",
                      pr.level + 1, settings_.levels.size(), pr.level_steps, stepper_.steps());
      log_ << line << std::flush;
    }
  else
    {
      pr.P_prev  = settings_.initial_pressure_fraction * settings_.levels.front() * settings_.young_modulus;
      pr.phi_ref = phi_now();
    }
  resuming_          = false;
  const double wall0 = pr.wall_time + setup_seconds_;
  setup_seconds_     = 0.;
  auto         wall  = [&] { return wall0 + std::chrono::duration<double>(Clock::now() - t0).count(); };
  double       last_checkpoint = wall();
  const bool   checkpoints     = checkpoint && settings_.checkpoint_seconds > 0.;
  auto         take_checkpoint = [&] {
    if (!checkpoints)
      return;
    pr.wall_time = wall();
    checkpoint(pr);
    last_checkpoint = pr.wall_time;
  };

  while (pr.level < settings_.levels.size())
    {
      const unsigned k        = pr.level;
      const double   P_target = settings_.levels[k] * settings_.young_modulus;
      // A resumed level has its scale from the checkpoint already: nothing changes then.
      if (k < settings_.mass_scale.size() && settings_.mass_scale[k] != scene_.mass_scale())
        {
          scene_.set_mass_scale(settings_.mass_scale[k]);
          char line[120];
          std::snprintf(line, sizeof line, "level %u/%zu: masses scaled by %.2f (Mass scaling)\n", k + 1,
                        settings_.levels.size(), settings_.mass_scale[k]);
          log_ << line << std::flush;
        }
      const double   P_prev   = pr.P_prev;
      unsigned long &n        = pr.level_steps;
      bool           stable   = false;
      if (n == 0)
        {
          pr.ke_window_sum = 0.;        // a resumed level keeps the sum of its window
          stepper_.reset_mass_boosts(); // and its grains' boosts (in the stepper's checkpoint)
        }
      const bool window_mean = settings_.kinetic_window_mean && settings_.kinetic_tol > 0.;
      while (n < settings_.max_level_steps)
        {
          // Geometric ramp from the previous level to this one.
          const double s = std::min(1., double(n + 1) / std::max(1u, settings_.ramp_steps));
          const double P = P_prev * std::pow(P_target / P_prev, s);
          apply_pressure(P);
          pr.rep = stepper_.step();
          pr.sweeps += pr.rep.sweeps;
          ++n;
          if (window_mean && n > settings_.ramp_steps)
            pr.ke_window_sum += tested_kinetic_energy();
          if (settings_.progress_every && stepper_.steps() % settings_.progress_every == 0)
            {
              Vec2 lo, hi;
              box(lo, hi);
              char line[300];
              std::snprintf(line, sizeof line,
                            "level %u/%zu  P/E %.3e  step %lu  t %.4e s  phi %.5f  KE/PV %.2e (translation %.2e)  "
                            "contacts %zu  sweeps %u%s  h %.2e s  step cuts %lu  wall %.0f s\n",
                            k + 1, settings_.levels.size(), P / settings_.young_modulus, stepper_.steps(),
                            stepper_.time(), phi_now(), scene_.kinetic_energy() / (P * (hi - lo).prod()),
                            scene_.translational_kinetic_energy() / (P * (hi - lo).prod()),
                            stepper_.contacts().size() + stepper_.node_contacts().size(), pr.rep.sweeps,
                            pr.rep.converged ? "" : " (sweep cap)", stepper_.last_step_size(), stepper_.step_cuts(),
                            wall());
              log_ << line;
              if (!pr.reason.empty() && n > settings_.ramp_steps)
                log_ << "  last stability check: " << pr.reason << "\n";
              log_ << std::flush;
            }
          if (n >= settings_.ramp_steps && (n - settings_.ramp_steps) % settings_.hold_window == 0 &&
              n > settings_.ramp_steps)
            {
              const double phi = phi_now();
              if (!std::isfinite(phi))
                throw NumericalError("compaction: phi is not finite at step " + std::to_string(stepper_.steps()));
              Vec2 lo, hi;
              box(lo, hi);
              const double ke = window_mean ? pr.ke_window_sum / settings_.hold_window : tested_kinetic_energy();
              pr.ke_window_sum = 0.;
              const bool quiet = !(settings_.kinetic_tol > 0.) || ke <= settings_.kinetic_tol * P_target * (hi - lo).prod();
              // The criteria in order of cost; the first that fails is the reason a level that
              // runs out of steps is NOT STABLE. A state without force-carrying contacts is
              // never stable (a step so short that nothing moved keeps phi constant), nor one
              // whose contact stress does not carry the applied pressure.
              char why[320] = "";
              if (!(std::abs(phi - pr.phi_ref) / phi < settings_.stability_tol))
                std::snprintf(why, sizeof why, "phi still changing by %.2e (relative) over a hold window",
                              std::abs(phi - pr.phi_ref) / phi);
              else if (!quiet)
                {
                  // Where the energy is: in the rattlers (cage motion) or in the force network.
                  const StateObservables m = measure_now(lo, hi, P_target);
                  const double all = scene_.translational_kinetic_energy();
                  const double drift = 0.5 * scene_.total_grain_mass() * scene_.centre_of_mass_velocity().squaredNorm();
                  std::snprintf(why, sizeof why,
                                "translational kinetic energy%s%s %.2e x P V, above 'Kinetic energy tolerance' (at the "
                                "check: rattlers %.0f %%, the sample's centre-of-mass motion %.0f %%)",
                                settings_.kinetic_centre_of_mass_frame ? " relative to the centre of mass" : "",
                                window_mean ? " (window mean)" : "",
                                ke / (P_target * (hi - lo).prod()),
                                all > 0. ? 100. * m.rattler_translational_kinetic_energy / all : 0.,
                                all > 0. ? 100. * drift / all : 0.);
                }
              else
                {
                  const StateObservables m = measure_now(lo, hi, P_target);
                  if (!(m.Z > 0.))
                    std::snprintf(why, sizeof why, "no force-carrying contacts (Z = 0): the grains do not carry the load");
                  // Frictionless walls: the grains' stress must carry the applied P. With wall
                  // friction the side walls take part of the load, and the reference is the wall
                  // forces' own mean stress (StateObservables::P_walls).
                  const bool   wall_friction = scene_.materials.wall_mu() > 0.;
                  const double P_ref         = wall_friction ? m.P_walls : P_target;
                  if (!why[0] && settings_.stress_tol > 0. && !(std::abs(m.P_sigma / P_ref - 1.) <= settings_.stress_tol))
                    std::snprintf(why, sizeof why, "contact stress P_sigma/%s = %.4f outside 1 +- 'Stress balance tolerance' %.1e",
                                  wall_friction ? "P_walls" : "P", m.P_sigma / P_ref, settings_.stress_tol);
                }
              if (why[0] == '\0')
                {
                  stable = true;
                  break;
                }
              pr.reason = why;
              pr.phi_ref = phi;
            }
          else if (n == settings_.ramp_steps)
            pr.phi_ref = phi_now();
          if (interrupt_requested())
            {
              take_checkpoint();
              throw Interrupted("interrupted at step " + std::to_string(stepper_.steps()) + " (level " +
                                std::to_string(k + 1) + ")" +
                                (checkpoints ? "; the checkpoint resumes it" : "; no checkpoint (Checkpoint interval = 0)"),
                                checkpoints);
            }
          // Under MPI the processes agree on the moment (a checkpoint gathers the grains'
          // kept matrices from their owners): the slowest clock decides.
          if (checkpoints && parallel::max(wall() - last_checkpoint) >= settings_.checkpoint_seconds)
            take_checkpoint();
        }
      StableState st;
      st.level       = k;
      st.P_over_E    = settings_.levels[k];
      st.P           = P_target;
      st.step        = stepper_.steps();
      st.level_steps = n;
      st.time        = stepper_.time();
      st.stable      = stable;
      st.reason      = stable ? std::string() : pr.reason.empty() ? "no hold window done within 'Maximum steps per level'" : pr.reason;
      st.nlgs        = pr.rep;
      st.mean_sweeps = double(pr.sweeps) / std::max(1ul, n);
      const auto t_analysis = Clock::now();
      Vec2       lo, hi;
      box(lo, hi);
      st.obs = measure_state(scene_, stepper_.contacts(), stepper_.node_contacts(), stepper_.last_step_size(), lo, hi,
                             P_target, obs_);
      if (!pr.states.empty())
        {
          const StableState &ref = pr.states.front();
          st.eps_v               = -std::log(ref.obs.phi / st.obs.phi);
          // Per-grain Voronoi strains eps_c,l = -ln(V_l / V_l,0) (Cantor 2020) and their mean
          // <eps_c,l> over the grains, which the paper finds equal to eps_v. The cells tile the
          // box, so -ln(sum V_l / sum V_l,0) is eps_v exactly for grains that keep their area;
          // the plain mean differs from it through the correlation of cell size and cell strain
          // (measured within 0.6 % for eps_v > 0.01 once the reference state is static; 8-13 %
          // at eps_v < 3e-4). The mean weighted by V_l,0 equals eps_v to first order and exceeds
          // it by half the weighted variance of the cell strains (1.2 % at P/E = 0.24): reported
          // as voronoi_strain_weighted. docs/design.md.
          const auto &V = st.obs.voronoi_area, &V0 = ref.obs.voronoi_area;
          double      sum = 0., sum2 = 0., wsum = 0., w = 0.;
          unsigned    n = 0;
          for (std::size_t i = 0; i < V.size() && i < V0.size(); ++i)
            if (V[i] > 0. && V0[i] > 0.)
              {
                const double e = -std::log(V[i] / V0[i]);
                sum += e, sum2 += e * e, ++n;
                wsum += V0[i] * e, w += V0[i];
              }
          st.voronoi_strain          = n ? sum / n : 0.;
          st.voronoi_strain_weighted = w > 0. ? wsum / w : 0.;
          st.voronoi_strain_sd    = n > 1 ? std::sqrt(std::max(0., (sum2 - sum * sum / n) / (n - 1))) : 0.;
        }
      st.analysis_time = std::chrono::duration<double>(Clock::now() - t_analysis).count();
      st.wall_time     = wall();
      char bulk[64] = "no bulk window: the box is under 2 x 'Bulk margin' + 4 d";
      if (std::isfinite(st.obs.phi_bulk))
        std::snprintf(bulk, sizeof bulk, "bulk %.5f", st.obs.phi_bulk);
      char line[400];
      std::snprintf(line, sizeof line,
                    "%s level %u/%zu  P/E %.3e  phi %.5f (%s)  Z* %.3f  P_sigma/P %.5f  steps %lu  "
                    "sweeps/step %.1f\n",
                    stable ? "stable" : "NOT STABLE (step cap)", k + 1, settings_.levels.size(), st.P_over_E,
                    st.obs.phi, bulk, st.obs.Z_star, st.obs.P_sigma / P_target, n, st.mean_sweeps);
      log_ << line;
      if (!stable)
        log_ << "  not stable: " << st.reason << "\n";
      log_ << std::flush;
      pr.states.push_back(st);
      if (on_state)
        on_state(st);
      pr.P_prev = P_target;
      ++pr.level;
      pr.level_steps = pr.sweeps = 0;
      pr.rep                     = SolverReport();
      pr.reason.clear();
      pr.phi_ref                 = phi_now();
      take_checkpoint();
    }
  std::vector<StableState> states = std::move(pr.states);
  fill_bulk_modulus(states, settings_);
  return states;
}

void fill_bulk_modulus(std::vector<StableState> &states, const CompactionSettings &settings)
{
  auto branch = [&](std::size_t k) { return settings.branch_of(states[k].level); };
  for (std::size_t k = 0; k < states.size(); ++k)
    {
      const std::size_t a = k == 0 || branch(k - 1) != branch(k) ? k : k - 1;
      const std::size_t b = k + 1 == states.size() || branch(k + 1) != branch(k) ? k : k + 1;
      states[k].K_over_E = 0.;
      if (b > a && states[b].eps_v != states[a].eps_v)
        states[k].K_over_E = (states[b].P_over_E - states[a].P_over_E) / (states[b].eps_v - states[a].eps_v);
    }
}
} // namespace softgrains
