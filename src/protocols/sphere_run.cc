#include <softgrains/core/interrupt.h>
#include <softgrains/dem/sphere_observables.h>
#include <softgrains/io/atomic_file.h>
#include <softgrains/io/parameter_helpers.h>
#include <softgrains/io/parameters.h>
#include <softgrains/io/run_output.h>
#include <softgrains/protocols/sphere_run.h>

#include <deal.II/base/parameter_handler.h>

#include <cmath>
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

SphereRun::SphereRun(DemStepper &stepper, Domain &domain, const Particles &particles, std::ostream &log,
                     unsigned long progress_every, std::function<void()> save, unsigned rattler_contacts)
  : st_(stepper), d_(domain), p_(particles), log_(log), progress_(progress_every), save_(std::move(save)),
    rattler_contacts_(rattler_contacts)
{}

void SphereRun::step(const char *phase, bool want_virial)
{
  const bool tell = progress_ > 0 && (st_.steps() + 1) % progress_ == 0;
  st_.step(want_virial || tell);
  if (tell)
    {
      const SphereState now = measure_spheres(p_, d_, st_, rattler_contacts_);
      char              line[300];
      std::snprintf(line, sizeof line, "%s: step %lu  t %.5g s  v %.5f  P %.4g Pa  Z %.3f  KE/body %.3g J  wall %.0f s\n", phase,
                    st_.steps(), st_.time(), now.volume_fraction, now.pressure, now.Z, now.kinetic_energy, seconds());
      log_ << line << std::flush;
    }
  if (interrupt_requested())
    {
      save_();
      throw Interrupted(std::string(phase) + " interrupted at t = " + csv_number(st_.time()) +
                          " s; the rows so far are written (sphere runs take no checkpoints)",
                        false);
    }
}

unsigned long SphereRun::cosine_leg(const char *phase, double a, double b, double T,
                           const std::function<bool(unsigned long, unsigned long)> &wants_virial,
                           const std::function<void(unsigned long, unsigned long)> &after_step)
{
  const double        dt = st_.settings().dt;
  const unsigned long n  = std::max(1l, std::lround(T / dt));
  for (unsigned long k = 0; k < n; ++k)
    {
      const double t    = (k + 0.5) * dt;
      const double s    = a + (b - a) * 0.5 * (1. - std::cos(M_PI * t / T));
      const double sdot = (b - a) * 0.5 * M_PI / T * std::sin(M_PI * t / T);
      for (int q = 0; q < 3; ++q)
        d_.rate[q] = d_.periodic[q] ? sdot / s : 0.;
      step(phase, wants_virial(k, n));
      after_step(k, n);
    }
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
