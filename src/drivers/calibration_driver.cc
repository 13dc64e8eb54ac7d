#include <softgrains/drivers/calibration_driver.h>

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
}

double CalibrationDriver::box_side() const
{
  // Walls: bottom, right, top, left (add_box_walls); the box stays square.
  return scene_.position(scene_.wall_body(1)).x() - scene_.position(scene_.wall_body(3)).x();
}

double CalibrationDriver::wall_pressure() const
{
  // Mean over the four walls of (normal force on the wall) / (side length).
  double f = 0.;
  for (const NodeContact &c : stepper_.node_contacts())
    f += c.rn;
  return f / stepper_.last_step_size() / (4. * box_side());
}

std::vector<CalibrationState> CalibrationDriver::run(const std::function<void(const CalibrationState &)> &on_state)
{
  using Clock   = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const double h = stepper_.settings().h;
  DeformableGrain &grain = scene_.deformable[0];
  const double     A0    = grain.state().area;
  const double     phi0  = A0 / (box_side() * box_side());
  std::vector<CalibrationState> out;
  for (unsigned k = 0; k < settings_.phi_targets.size(); ++k)
    {
      // Incompressible grain: the target side assumes the area stays A0 (phi_p is then
      // measured with the actual area).
      const double L_target = std::sqrt(A0 / settings_.phi_targets[k]);
      const double speed    = 0.5 * (box_side() - L_target) / (settings_.ramp_steps * h);
      for (Wall &w : scene_.walls)
        w.speed = speed;
      unsigned long n = 0;
      for (; n < settings_.ramp_steps; ++n)
        stepper_.step();
      for (Wall &w : scene_.walls)
        w.speed = 0.;
      double P_ref  = wall_pressure();
      bool   stable = false;
      while (n < settings_.max_level_steps)
        {
          for (unsigned j = 0; j < settings_.hold_window; ++j, ++n)
            stepper_.step();
          const double P = wall_pressure();
          if (!std::isfinite(P))
            throw NumericalError("calibration: wall pressure is not finite");
          if (std::abs(P - P_ref) <= settings_.stability_tol * std::abs(P))
            {
              stable = true;
              break;
            }
          P_ref = P;
        }
      const auto       ev = grain.state();
      CalibrationState st;
      st.increment   = k;
      st.phi_p       = ev.area / (box_side() * box_side());
      st.P_p         = wall_pressure();
      st.P_over_E    = st.P_p / settings_.young_modulus;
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
      st.newton_iterations = stepper_.newton_iterations();
      st.wall_time         = std::chrono::duration<double>(Clock::now() - t0).count();
      char line[300];
      std::snprintf(line, sizeof line,
                    "%s increment %u/%zu  phi_p %.5f  P_p/E %.4e  J in [%.4f, %.4f]  dA/A0 %.1e  steps %lu  cuts %lu\n",
                    stable ? "stable" : "NOT STABLE", k + 1, settings_.phi_targets.size(), st.phi_p, st.P_over_E,
                    st.J_min, st.J_max, st.area_change, n, stepper_.step_cuts());
      log_ << line << std::flush;
      out.push_back(st);
      if (on_state)
        on_state(st);
    }
  // K_p = dP_p/d eps_v, centred differences (one-sided at the ends).
  for (unsigned k = 0; k < out.size(); ++k)
    {
      const unsigned a = k == 0 ? 0 : k - 1, b = k + 1 == out.size() ? k : k + 1;
      if (b > a)
        out[k].K_p_over_E = (out[b].P_over_E - out[a].P_over_E) / (out[b].eps_v - out[a].eps_v);
    }
  return out;
}
} // namespace softgrains
