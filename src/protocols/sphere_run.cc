#include <softgrains/core/interrupt.h>
#include <softgrains/core/parallel.h>
#include <softgrains/io/binary_stream.h>
#include <softgrains/io/checkpoint.h>
#include <softgrains/dem/sphere_observables.h>
#include <softgrains/io/atomic_file.h>
#include <softgrains/io/parameter_helpers.h>
#include <softgrains/io/parameters.h>
#include <softgrains/io/run_output.h>
#include <softgrains/protocols/sphere_run.h>

#include <deal.II/base/parameter_handler.h>

#include <cmath>
#include <filesystem>
#include <cstdio>
#include <cstdlib>

namespace softgrains
{
void PreparationSettings::declare_parameters(dealii::ParameterHandler &prm, const char *default_v0, const std::string &v0_doc)
{
  namespace Patterns = dealii::Patterns;
  prm.declare_entry("Initial volume fraction", default_v0, Patterns::Double(0., 1.), v0_doc);
  prm.declare_entry("Preparation time", "0.1", Patterns::Double(0.), "Duration of the cosine compression of the gas to v_0 [s], > 0.");
  prm.declare_entry("Relaxation time", "0.05", Patterns::Double(0.), "Time at constant volume at v_0 after it [s].");
  prm.declare_entry("Preparation friction", "grains", Patterns::Anything(),
                    "Friction of every pair during the preparation (compression of the gas and relaxation): "
                    "'grains' (the materials' own) or a number >= 0.");
  prm.declare_entry("Preparation tangential stiffness factor", "1", Patterns::Double(0.),
                    "The laws' tangential stiffness times this during the preparation, > 0 (Göncü & Luding: "
                    "k_t / k_n = 0.01 instead of 0.2, a factor 0.05, 'to minimize the effect of friction').");
}

PreparationSettings PreparationSettings::parse_parameters(dealii::ParameterHandler &prm, const RunParameters &p,
                                                          const std::string &where, bool selected)
{
  PreparationSettings s;
  s.initial_fraction  = prm.get_double("Initial volume fraction");
  s.time              = prm.get_double("Preparation time");
  s.relaxation_time   = prm.get_double("Relaxation time");
  const std::string f = prm.get("Preparation friction");
  s.kt_factor         = prm.get_double("Preparation tangential stiffness factor");
  if (!selected)
    return s;
  if (f != "grains")
    {
      char *end  = nullptr;
      s.friction = std::strtod(f.c_str(), &end);
      if (end == f.c_str() || *end != '\0' || !(s.friction >= 0.))
        invalid(p.file, where + ", parameter 'Preparation friction'", "'" + f + "' is neither 'grains' nor a number >= 0");
    }
  if (!(s.kt_factor > 0.))
    invalid(p.file, where + ", parameter 'Preparation tangential stiffness factor'", "must be > 0");
  if (!(s.initial_fraction > p.spheres.gas_fraction))
    invalid(p.file, where + ", parameter 'Initial volume fraction'", "must exceed subsection Spheres, 'Gas volume fraction'");
  if (!(s.time > 0.))
    invalid(p.file, where + ", parameter 'Preparation time'", "must be > 0 (s)");
  return s;
}

ContactLaws PreparationSettings::laws(const RunParameters &p) const
{
  const MaterialTable m = friction >= 0. ? p.spheres.materials.with_grain_friction(friction) : p.spheres.materials;
  return p.spheres.laws->with_materials(m, p.file, kt_factor);
}

namespace
{
template <class State, class F>
void visit(State &s, F &&f)
{
  f(s.time), f(s.volume_fraction), f(s.stress), f(s.pressure), f(s.contacts), f(s.Z), f(s.Z_star), f(s.rattler_fraction),
    f(s.sliding_fraction), f(s.elastic_energy), f(s.kinetic_energy);
}
} // namespace

void put_state(BinaryOut &out, const SphereState &s)
{
  visit(s, [&](const auto &x) { out.put(x); });
}
void get_state(BinaryIn &in, SphereState &s)
{
  visit(s, [&](auto &x) { in.get(x); });
}

bool has_checkpoint(const RunParameters &p, bool resume)
{
  return resume && std::filesystem::exists(checkpoint_path(p.output_directory));
}

SphereRun::SphereRun(DemStepper &stepper, Domain &domain, const Particles &particles, std::ostream &log,
                     unsigned long progress_every, std::function<void()> save, unsigned rattler_contacts,
                     std::chrono::steady_clock::time_point started)
  : st_(stepper), d_(domain), p_(particles), log_(log), progress_(progress_every), save_(std::move(save)),
    rattler_contacts_(rattler_contacts), t0_(started)
{}

void SphereRun::enable_checkpoints(const RunParameters &p, bool resume, std::function<void(BinaryOut &)> save_state,
                                   std::function<void(BinaryIn &)> load_state)
{
  path_        = checkpoint_path(p.output_directory);
  fingerprint_ = p.fingerprint;
  interval_    = p.checkpoint_seconds;
  resume_      = resume;
  save_state_  = std::move(save_state);
  load_state_  = std::move(load_state);
  if (!resume)
    remove_file(path_); // a stale one from an earlier run must not be resumed later
}

bool SphereRun::resume()
{
  if (!resume_ || path_.empty())
    return false;
  const bool found = read_sphere_checkpoint(path_, fingerprint_, [&](BinaryIn &in) {
    st_.load_state(in);
    in.get(resume_stage_), in.get(resume_step_), in.get(earlier_seconds_);
    load_state_(in);
  });
  if (!found)
    {
      log_ << "  no checkpoint in " << path_ << ": starting from the beginning\n";
      return false;
    }
  char line[300];
  std::snprintf(line, sizeof line, "  resumed from %s: stage %u, step %lu of it, t = %.6g s (%lu steps, %.0f s of wall time before)\n",
                path_.c_str(), resume_stage_, resume_step_, st_.time(), st_.steps(), earlier_seconds_);
  log_ << line << std::flush;
  last_checkpoint_ = earlier_seconds_;
  return true;
}

bool SphereRun::stage()
{
  ++stage_;
  return stage_ >= resume_stage_;
}

void SphereRun::write_checkpoint(unsigned long next_step)
{
  const double now = seconds();
  write_sphere_checkpoint(path_, fingerprint_, [&](BinaryOut &out) {
    st_.save_state(out);
    out.put(stage_), out.put(next_step), out.put(now);
    save_state_(out);
  });
  last_checkpoint_ = now;
}

void SphereRun::progress_line(const char *phase)
{
  const SphereState now = measure_spheres(p_, d_, st_, rattler_contacts_);
  char              line[300];
  std::snprintf(line, sizeof line, "%s: step %lu  t %.5g s  v %.5f  P %.4g Pa  Z %.3f  KE/body %.3g J  wall %.0f s\n", phase,
                st_.steps(), st_.time(), now.volume_fraction, now.pressure, now.Z, now.kinetic_energy, seconds());
  log_ << line << std::flush;
}

unsigned long SphereRun::steps(const char *phase, unsigned long n, const std::function<bool(unsigned long)> &before,
                               const std::function<bool(unsigned long)> &after)
{
  unsigned long first = 0;
  if (stage_ == resume_stage_)
    {
      first         = resume_step_;
      resume_stage_ = 0; // later stages start at their first step
    }
  const bool checkpoints = !path_.empty();
  for (unsigned long k = first; k < n; ++k)
    {
      const bool tell = progress_ > 0 && (st_.steps() + 1) % progress_ == 0;
      st_.step(before(k) || tell);
      if (tell)
        progress_line(phase);
      if (after(k))
        return k + 1;
      const bool stop = interrupt_requested();
      // Under MPI the processes agree on the moment (a checkpoint gathers the pairs).
      const bool due = checkpoints && !stop && interval_ > 0. && (st_.steps() % 256 == 0) &&
                       parallel::max(seconds() - last_checkpoint_) >= interval_;
      if (checkpoints && (stop || due))
        write_checkpoint(k + 1);
      if (stop)
        {
          save_();
          throw Interrupted(std::string(phase) + " interrupted at t = " + csv_number(st_.time()) + " s; the rows so far are written" +
                              (checkpoints ? ", and a checkpoint" : " (this protocol takes no checkpoints)"),
                            checkpoints);
        }
    }
  return n;
}

void SphereRun::finish()
{
  if (!path_.empty())
    remove_file(path_);
}

unsigned long SphereRun::cosine_leg(const char *phase, double a, double b, double T,
                                    const std::function<bool(unsigned long, unsigned long)> &wants_virial,
                                    const std::function<void(unsigned long, unsigned long)> &after_step)
{
  const double        dt = st_.settings().dt;
  const unsigned long n  = std::max(1l, std::lround(T / dt));
  steps(
    phase, n,
    [&](unsigned long k) {
      const double t    = (k + 0.5) * dt;
      const double s    = a + (b - a) * 0.5 * (1. - std::cos(M_PI * t / T));
      const double sdot = (b - a) * 0.5 * M_PI / T * std::sin(M_PI * t / T);
      for (int q = 0; q < 3; ++q)
        d_.rate[q] = d_.periodic[q] ? sdot / s : 0.;
      return wants_virial(k, n);
    },
    [&](unsigned long k) {
      after_step(k, n);
      return false;
    });
  d_.rate.setZero();
  return n;
}

void open_sphere_run(RunOutput &out, const RunParameters &p, const SphereScene &scene, const DemSettings &ds,
                     const std::string &what)
{
  out.log() << "softgrains " << source_version() << ": " << p.file << mpi_log_line() << "\n  " << what << "\n";
  describe_sphere_scene(out.log(), p, scene, ds);
  if (p.spheres.write_lammps_data)
    out.write("initial.data", lammps_data(p, scene));
}
} // namespace softgrains
