#include <softgrains/drivers/calibration_driver.h>
#include <softgrains/io/checkpoint.h>

#include <chrono>
#include <cmath>
#include <cstdio>

namespace softgrains
{
CalibrationDriver::CalibrationDriver(Scene &scene, MoreauJean &stepper, const CalibrationSettings &s, std::ostream &log)
  : scene_(scene), stepper_(stepper), settings_(s), log_(log)
{
  if (scene.deformable.size() != 1 || scene.n_grains() != 0 || scene.walls.size() != 4)
    throw std::logic_error("CalibrationDriver: needs one deformable grain and the four box walls");
  const bool pressure = s.control == CalibrationControl::pressure;
  for (Wall &w : scene_.walls)
    {
      w.mode  = pressure ? WallMode::force : WallMode::velocity;
      w.speed = 0.;
      w.force = 0.;
      w.mass  = s.wall_mass > 0. ? s.wall_mass : scene.deformable[0].mass();
    }
  scene_.finalize(); // the walls' inverse masses follow their mode
}

Vec2 CalibrationDriver::box_lengths() const
{
  // Walls: bottom, right, top, left (add_box_walls).
  return Vec2(scene_.position(scene_.wall_body(1)).x() - scene_.position(scene_.wall_body(3)).x(),
              scene_.position(scene_.wall_body(2)).y() - scene_.position(scene_.wall_body(0)).y());
}

double CalibrationDriver::box_area() const { return box_lengths().prod(); }

void CalibrationDriver::apply_pressure(double P)
{
  // Force on a wall = P x the side it closes.
  const Vec2 L          = box_lengths();
  scene_.walls[0].force = scene_.walls[2].force = P * L.x();
  scene_.walls[1].force = scene_.walls[3].force = P * L.y();
}

double CalibrationDriver::box_side() const
{
  return box_lengths().x(); // the box stays square
}

double CalibrationDriver::wall_pressure() const
{
  // Total normal force on the walls / perimeter (= the mean wall pressure of a square box).
  double f = 0.;
  for (const NodeContact &c : stepper_.node_contacts())
    f += c.rn;
  const double perimeter = 4. * std::sqrt(box_area());
  return f / stepper_.last_step_size() / perimeter;
}

std::vector<CalibrationState> CalibrationDriver::run(const std::function<void(const CalibrationState &)> &on_state)
{
  using Clock   = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const double h = stepper_.settings().h;
  DeformableGrain &grain = scene_.deformable[0];
  const double     A0    = grain.state().area;
  const double     phi0  = A0 / box_area();
  const bool       pressure = settings_.control == CalibrationControl::pressure;
  const std::vector<double> &targets = pressure ? settings_.pressure_levels : settings_.phi_targets;
  const double     E     = settings_.young_modulus;
  double           P_prev = 0.;
  std::vector<CalibrationState> out;
  // One step, with the checks every loop of the increments shares: a SIGINT/SIGTERM stops the
  // run (calibrations take no checkpoints: they are minutes), and progress lines.
  auto step = [&](unsigned k, unsigned long n) {
    stepper_.step();
    if (interrupt_requested())
      throw Interrupted("calibration interrupted at step " + std::to_string(stepper_.steps()) + " (increment " +
                          std::to_string(k + 1) + "); calibrations take no checkpoints: run it again",
                        false);
    if (settings_.progress_every && stepper_.steps() % settings_.progress_every == 0)
      {
        char line[200];
        std::snprintf(line, sizeof line, "increment %u/%zu  step %lu (of the increment %lu)  phi_p %.5f  P_p/E %.4e  wall %.0f s\n",
                      k + 1, targets.size(), stepper_.steps(), n, grain.state().area / box_area(), wall_pressure() / E,
                      std::chrono::duration<double>(Clock::now() - t0).count());
        log_ << line << std::flush;
      }
  };
  for (unsigned k = 0; k < targets.size(); ++k)
    {
      unsigned long n = 0;
      stepper_.reset_mass_boosts(); // Maximum mass boost: per increment, as per compaction level
      if (pressure)
        {
          // Linear ramp of the applied pressure from the previous level (ramp_steps = 1 is a
          // sudden step); the wall forces follow the current side lengths at every step.
          const double P_target = targets[k] * E;
          for (; n < settings_.ramp_steps; ++n)
            {
              apply_pressure(P_prev + (P_target - P_prev) * double(n + 1) / settings_.ramp_steps);
              step(k, n);
            }
          P_prev = P_target;
        }
      else
        {
          // Incompressible grain: the target side assumes the area stays A0 (phi_p is then
          // measured with the actual area).
          const double L_target = std::sqrt(A0 / targets[k]);
          const double speed    = 0.5 * (box_side() - L_target) / (settings_.ramp_steps * h);
          for (Wall &w : scene_.walls)
            w.speed = speed;
          for (; n < settings_.ramp_steps; ++n)
            step(k, n);
          for (Wall &w : scene_.walls)
            w.speed = 0.;
        }
      // Stable when the watched quantity (P_p under strain control, phi_p under pressure
      // control) changed by less than stability_tol over a hold window.
      auto watched = [&] {
        if (!pressure)
          return wall_pressure();
        apply_pressure(P_prev);
        return grain.state().area / box_area();
      };
      double      ref    = watched();
      bool        stable = false;
      std::string reason = "no hold window done within 'Maximum steps per increment'";
      while (n < settings_.max_level_steps)
        {
          for (unsigned j = 0; j < settings_.hold_window && n < settings_.max_level_steps; ++j, ++n)
            {
              if (pressure)
                apply_pressure(P_prev);
              step(k, n);
            }
          const double now = watched();
          if (!std::isfinite(now))
            throw NumericalError(std::string("calibration: ") + (pressure ? "phi_p" : "wall pressure") +
                                 " is not finite at step " + std::to_string(stepper_.steps()));
          // Stable only when the box also carries the load: a grain the walls never reached (or a
          // step too short for anything to move) keeps phi_p and P_p constant at no load.
          const double P_p = wall_pressure();
          char         why[200];
          if (!(std::abs(now - ref) <= settings_.stability_tol * std::abs(now)))
            std::snprintf(why, sizeof why, "%s still changing by %.2e (relative) over a hold window",
                          pressure ? "phi_p" : "P_p", std::abs(now - ref) / std::abs(now));
          else if (!(P_p > 0.))
            std::snprintf(why, sizeof why, "no contact force on the walls (P_p = 0)");
          else if (pressure && !(std::abs(P_p / P_prev - 1.) <= settings_.balance_tol))
            std::snprintf(why, sizeof why, "measured P_p/E %.4e against the applied %.4e (|P_p/P - 1| = %.2e, above "
                          "'Stress balance tolerance')", P_p / E, P_prev / E, std::abs(P_p / P_prev - 1.));
          else
            {
              stable = true;
              break;
            }
          reason = why;
          ref    = now;
        }
      const auto       ev = grain.state();
      CalibrationState st;
      st.increment   = k;
      st.phi_p       = ev.area / box_area();
      st.P_p         = wall_pressure();
      st.P_over_E    = st.P_p / E;
      st.P_applied_over_E = pressure ? targets[k] : 0.;
      st.eps_v       = -std::log(phi0 / st.phi_p);
      st.J_min       = ev.J_min;
      st.J_max       = ev.J_max;
      st.area_change = ev.area / A0 - 1.;
      for (const NodeContact &c : stepper_.node_contacts())
        {
          const double gap = scene_.wall_distance(c.b - scene_.n_grains(), grain.position(c.node));
          st.max_penetration = std::max(st.max_penetration, -gap);
        }
      st.steps             = stepper_.steps();
      st.stable            = stable;
      st.reason            = stable ? std::string() : reason;
      st.newton_iterations = stepper_.newton_iterations();
      st.wall_time         = std::chrono::duration<double>(Clock::now() - t0).count();
      char line[340], applied[48] = "";
      if (pressure)
        std::snprintf(applied, sizeof applied, " (applied %.4e)", targets[k]);
      std::snprintf(line, sizeof line,
                    "%s increment %u/%zu  phi_p %.5f  P_p/E %.4e%s  J in [%.4f, %.4f]  dA/A0 %.1e  steps %lu  cuts %lu\n",
                    stable ? "stable" : "NOT STABLE", k + 1, targets.size(), st.phi_p, st.P_over_E, applied,
                    st.J_min, st.J_max, st.area_change, n, stepper_.step_cuts());
      log_ << line;
      if (!stable)
        log_ << "  not stable: " << st.reason << "\n";
      log_ << std::flush;
      out.push_back(st);
      if (on_state)
        on_state(st);
    }
  // K_p = dP_p/d eps_v, centred differences (one-sided at the ends).
  for (unsigned k = 0; k < out.size(); ++k)
    {
      const unsigned a = k == 0 ? 0 : k - 1, b = k + 1 == out.size() ? k : k + 1;
      if (b > a && out[b].eps_v != out[a].eps_v)
        out[k].K_p_over_E = (out[b].P_over_E - out[a].P_over_E) / (out[b].eps_v - out[a].eps_v);
    }
  return out;
}
} // namespace softgrains
