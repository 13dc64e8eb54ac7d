#include <softgrains/core/parallel.h>
#include <softgrains/dem/sphere_observables.h>
#include <softgrains/dem/sphere_scene.h>
#include <softgrains/dem/sphere_snapshots.h>
#include <softgrains/io/atomic_file.h>
#include <softgrains/io/binary_stream.h>
#include <softgrains/io/checkpoint.h>
#include <softgrains/io/parameter_helpers.h>
#include <softgrains/io/parameters.h>
#include <softgrains/io/run_output.h>
#include <softgrains/observables/compaction_fits.h>
#include <softgrains/protocols/isotropic_cycle.h>
#include <softgrains/protocols/sphere_run.h>

#include <deal.II/base/parameter_handler.h>

#include <nlohmann/json.hpp>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace softgrains
{
using dealii::ParameterHandler;
namespace Patterns = dealii::Patterns;

void IsotropicCycleProtocol::declare_parameters(ParameterHandler &prm)
{
  prm.enter_subsection("Isotropic cycle");
  prm.declare_entry("Maximum volume fraction", "0.75", Patterns::Double(0., 1.), "v_max of the cycle (Göncü & Luding: 0.75).");
  prm.declare_entry("Half period", "0.5", Patterns::Double(0.),
                    "Duration of the compression v_0 -> v_max, and of the decompression back [s], > 0. The log gives "
                    "the average rate (v_max / v_0 - 1) / T in units of the contact time (Göncü & Luding: at most "
                    "6.33e-6 / t_c).");
  prm.declare_entry("Output interval", "0.002", Patterns::Double(0.), "Change of volume fraction between two rows [-], > 0.");
  prm.declare_entry("Jamming energy threshold", "1e-11", Patterns::Double(0.),
                    "v_c is the volume fraction of the decompression where the elastic energy per body falls below "
                    "this [J] (Göncü & Luding: 1e-5 µJ).");
  PreparationSettings::declare_parameters(
    prm, "0.6",
    "v_0: the gas is compressed to it, relaxed, and the cycle starts and ends there (Göncü & Luding: about 0.05 "
    "below the jamming fraction).");
  prm.leave_subsection();
}

void IsotropicCycleProtocol::parse_parameters(ParameterHandler &prm, RunParameters &p, bool selected)
{
  IsotropicCycleSettings &c = p.isotropic_cycle;
  prm.enter_subsection("Isotropic cycle");
  c.maximum_fraction = prm.get_double("Maximum volume fraction");
  c.half_period      = prm.get_double("Half period");
  c.output_interval  = prm.get_double("Output interval");
  c.energy_threshold = prm.get_double("Jamming energy threshold");
  c.preparation      = PreparationSettings::parse_parameters(prm, p, "subsection Isotropic cycle", selected);
  prm.leave_subsection();
  if (!selected)
    return;
  const std::string where = "subsection Isotropic cycle, parameter ";
  if (!(c.maximum_fraction > c.preparation.initial_fraction))
    invalid(p.file, where + "'Maximum volume fraction'", "must exceed 'Initial volume fraction'");
  if (!(c.half_period > 0.))
    invalid(p.file, where + "'Half period'", "must be > 0 (s)");
  if (!(c.output_interval > 0.))
    invalid(p.file, where + "'Output interval'", "must be > 0");
}

namespace
{
std::string num(double x) { return csv_number(x, 10); }

struct Row
{
  std::string phase;
  SphereState s;
  double      p = 0.; ///< dimensionless pressure P / stress scale
};

std::string rows_csv(const std::vector<Row> &rows)
{
  std::ostringstream o;
  o << "phase,time,volume_fraction,pressure,p,sigma_xx,sigma_yy,sigma_zz,Z,Z_star,rattler_fraction,sliding_fraction,"
       "elastic_energy,kinetic_energy\n";
  for (const Row &r : rows)
    o << r.phase << "," << num(r.s.time) << "," << num(r.s.volume_fraction) << "," << num(r.s.pressure) << "," << num(r.p)
      << "," << num(r.s.stress(0, 0)) << "," << num(r.s.stress(1, 1)) << "," << num(r.s.stress(2, 2)) << "," << num(r.s.Z)
      << "," << num(r.s.Z_star) << "," << num(r.s.rattler_fraction) << "," << num(r.s.sliding_fraction) << ","
      << num(r.s.elastic_energy) << "," << num(r.s.kinetic_energy) << "\n";
  return o.str();
}
} // namespace

int IsotropicCycleProtocol::run(const RunParameters &p, bool resume) const
{
  const auto                    t0 = std::chrono::steady_clock::now();
  const IsotropicCycleSettings &c  = p.isotropic_cycle;
  SphereScene                   scene = periodic_gas(p);
  Particles                    &P     = scene.particles;
  Domain                       &D     = scene.domain;
  const DemSettings             ds    = dem_settings(p, scene);
  const ContactLaws            &laws  = *p.spheres.laws;
  const ContactLaws             prep  = c.preparation.laws(p);
  RunOutput out(p, has_checkpoint(p, resume));
  install_interrupt_handlers();
  std::ostringstream what;
  what << "isotropic cycle: " << P.n_bodies() << (D.planar ? " disks (2D)" : " spheres") << ", gas v = " << p.spheres.gas_fraction
       << " -> v_0 = " << c.preparation.initial_fraction << " -> v_max = " << c.maximum_fraction << " -> v_0";
  open_sphere_run(out, p, scene, ds, what.str());
  DemStepper   st(P, D, scene.walls, prep, ds);
  const double tc = DemStepper::time_step(P, laws, 1., !scene.walls.empty()); // of the lightest pair
  {
    char line[300];
    std::snprintf(line, sizeof line,
                  "  cycle: half period %.4g s = %.4g t_c (average rate (v_max/v_0 - 1)/T = %.3g / t_c), %.0f steps per "
                  "half period\n",
                  c.half_period, c.half_period / tc, (c.maximum_fraction / c.preparation.initial_fraction - 1.) / (c.half_period / tc),
                  c.half_period / ds.dt);
    out.log() << line;
  }
  const double solid   = P.solid_volume();
  // The periodic sides are shape_k a, a the box's scale: V = a^d prod(shape) (times the unit
  // depth of a 2D box, whose z side does not move).
  const bool   planar  = D.planar;
  auto         root    = [&](double x) { return planar ? std::sqrt(x) : std::cbrt(x); };
  const double depth   = planar ? D.L.z() : 1.;
  const Vec3   shape   = D.L / root(D.volume() / depth); // sides at unit volume (area)
  const double shape_p = planar ? shape.x() * shape.y() : shape.prod();
  const double r_mean  = p.spheres.sizes.mean_radius;
  const double p_scale = laws.laws[0]->stress_scale(laws.pair(0, 0), r_mean);
  auto         side    = [&](double v) { return root(solid / v / depth); };

  // The protocol's variables (in the checkpoint).
  std::vector<Row> rows;
  nlohmann::ordered_json legs = nlohmann::ordered_json::array(); // for side-by-side runs (LAMMPS)
  double           next = 0.;       // the v the next row of the running leg is due at
  bool             cycle_laws = false; // the laws of the cycle in force (else the preparation's)
  double           cycle_start = 0.; // wall time at the end of the preparation
  unsigned long    steps_before = 0;
  SphereSnapshots  snapshots(out.directory(), p.snapshots);
  auto             record = [&](const char *phase) {
    Row r;
    r.phase = phase;
    r.s     = measure_spheres(P, D, st, p.spheres.rattler_contacts);
    r.p     = r.s.pressure / p_scale;
    rows.push_back(r);
  };
  auto      write_rows = [&] { out.write("cycle.csv", rows_csv(rows)); };
  SphereRun run(st, D, P, out.log(), p.progress_every, write_rows, p.spheres.rattler_contacts, t0);
  run.enable_checkpoints(
    p, resume,
    [&](BinaryOut &o) {
      o.put(std::uint64_t(rows.size()));
      for (const Row &r : rows)
        o.put(r.phase), put_state(o, r.s), o.put(r.p);
      o.put(legs.dump()), o.put(next), o.put(cycle_laws), o.put(cycle_start), o.put(std::uint64_t(steps_before));
      snapshots.save_state(o);
    },
    [&](BinaryIn &in) {
      rows.resize(in.count(8));
      for (Row &r : rows)
        in.get(r.phase), get_state(in, r.s), in.get(r.p);
      legs = nlohmann::ordered_json::parse(in.get<std::string>());
      in.get(next), in.get(cycle_laws), in.get(cycle_start);
      steps_before = static_cast<unsigned long>(in.get<std::uint64_t>());
      snapshots.load_state(in);
    });
  // The legs' box scales (the gas's box, before a resume loads the checkpoint's).
  const double L_gas = root(D.volume() / depth), L0 = side(c.preparation.initial_fraction) / root(shape_p),
               Lmax = side(c.maximum_fraction) / root(shape_p);
  if (run.resume() && cycle_laws)
    st.set_laws(laws);
  // A stage: the box's scale from a to b along a cosine in T, a row at every output interval of
  // v crossed (and at the end) when rows_on.
  auto leg = [&](const char *phase, double a, double b, double T, bool rows_on) {
    const bool up = b < a;
    bool       due = false;
    const unsigned long n = run.cosine_leg(
      phase, a, b, T,
      [&](unsigned long k, unsigned long m) {
        if (k == 0)
          next = solid / ((planar ? a * a : a * a * a) * shape_p * depth) + (up ? c.output_interval : -c.output_interval);
        const double v = solid / D.volume();
        due            = rows_on && (up ? v >= next : v <= next);
        return due || k + 1 == m;
      },
      [&](unsigned long, unsigned long) {
        if (due)
          {
            record(phase);
            next += up ? c.output_interval : -c.output_interval;
          }
      });
    legs.push_back({{"phase", phase}, {"side_from", a}, {"side_to", b}, {"duration", T}, {"steps", n}});
    if (rows_on)
      record(phase);
  };
  if (run.stage())
    leg("preparation", L_gas, L0, c.preparation.time, false);
  if (run.stage())
    {
      leg("relaxation", L0, L0, std::max(c.preparation.relaxation_time, ds.dt), false);
      record("relaxed");
      snapshots.write(P, D, st);
      st.set_laws(laws);
      cycle_laws   = true;
      cycle_start  = run.seconds();
      steps_before = st.steps();
    }
  if (run.stage())
    {
      leg("compression", L0, Lmax, c.half_period, true);
      write_rows();
      snapshots.write(P, D, st);
    }
  if (run.stage())
    {
      leg("decompression", Lmax, L0, c.half_period, true);
      write_rows();
      snapshots.write(P, D, st);
    }
  const double cycle_seconds = run.seconds() - cycle_start;

  // The decompression branch, densest first: v_c where the elastic energy per body first falls
  // below the threshold (linear interpolation in log energy between the rows around it).
  std::vector<const Row *> dec;
  for (const Row &r : rows)
    if (r.phase == "decompression")
      dec.push_back(&r);
  double v_c = 0.;
  for (std::size_t k = 1; k < dec.size(); ++k)
    if (dec[k]->s.elastic_energy < c.energy_threshold && dec[k - 1]->s.elastic_energy >= c.energy_threshold)
      {
        const double e0 = std::log(std::max(dec[k - 1]->s.elastic_energy, 1e-300)),
                     e1 = std::log(std::max(dec[k]->s.elastic_energy, 1e-300)), et = std::log(c.energy_threshold);
        const double s  = e0 == e1 ? 1. : (e0 - et) / (e0 - e1);
        v_c             = dec[k - 1]->s.volume_fraction + s * (dec[k]->s.volume_fraction - dec[k - 1]->s.volume_fraction);
        break;
      }
  // Eq. 1-3 on the jammed part of the branch: above v_c, with a mechanically stable backbone
  // (not every body a rattler); the paper's "Extrapolation" gives its own phi_c.
  std::vector<double> v, pp, Z, Zs, fr;
  for (const Row *r : dec)
    if (r->s.volume_fraction > v_c && r->s.rattler_fraction < 1.)
      {
        v.push_back(r->s.volume_fraction);
        pp.push_back(r->p);
        Z.push_back(r->s.Z);
        Zs.push_back(r->s.Z_star);
        fr.push_back(r->s.rattler_fraction);
      }
  const GoncuFit g = fit_goncu(v, pp, Z, Zs, fr);
  const double wall = run.seconds();
  const unsigned long cycle_steps = st.steps() - steps_before;

  using Json = nlohmann::ordered_json;
  Json o;
  auto value = [](double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); };
  o["parameter_file"] = p.file;
  o["driver"]         = "isotropic cycle";
  o["complete"]       = true;
  o["source"]         = source_version();
  o["machine"]        = machine_description();
  o["settings"]       = fingerprint_settings(p.fingerprint);
  o["n_spheres"]      = P.n_spheres();
  o["dimension"]      = D.dimension();
  o["time_step"]      = ds.dt;
  o["contact_time"]   = tc;
  o["steps"]          = st.steps();
  o["neighbour_builds"] = st.pairs().builds();
  o["processes"]      = parallel::size();
  o["pair_share"]     = st.pair_share(); // the most of the pair list one process computes
  o["skin"]           = ds.skin;
  o["box_shape"]      = {shape.x(), shape.y(), shape.z()};
  o["solid_volume"]   = solid;
  o["legs"]           = legs;
  o["v_c_energy"]     = v_c > 0. ? Json(v_c) : Json(nullptr);
  o["fit"]            = {{"phi_c", value(g.phi_c)}, {"lambda", value(g.lambda)}, {"gamma_p", value(g.gamma_p)},
                         {"r2_p", value(g.r2_p)},   {"Z0", value(g.Z0)},         {"Z1", value(g.Z1)},
                         {"alpha", value(g.alpha)}, {"r2_z", value(g.r2_z)},     {"phi_r_c", value(g.phi_r_c)},
                         {"phi_v", value(g.phi_v)}, {"points_p", g.n_p},         {"points_z", g.n_z},
                         {"points_rattlers", g.n_r}};
  o["wall_time"] = {{"total", wall}, {"preparation", cycle_start}, {"cycle", cycle_seconds},
                    {"per_particle_step", cycle_seconds / std::max(1.0, double(cycle_steps) * P.n_bodies())}};
  struct rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  o["peak_memory_mb"] = usage.ru_maxrss / 1024.;
  out.write("summary.json", o.dump(2) + "\n");
  run.finish();
  char line[400], vc_text[40] = "not found";
  if (v_c > 0.)
    std::snprintf(vc_text, sizeof vc_text, "= %.4f", v_c);
  std::snprintf(line, sizeof line,
                "done: %lu steps in %.1f s (cycle %.3g us per particle-step); v_c (energy) %s; Eq. 1: phi_c = %.4f, "
                "lambda = %.4g, gamma_p = %.3g; Eq. 2: Z0 = %.3f, Z1 = %.3f, alpha = %.3f; Eq. 3: phi_r,c = %.3f, "
                "phi_v = %.3g\n",
                st.steps(), wall, 1e6 * cycle_seconds / std::max(1.0, double(cycle_steps) * P.n_bodies()), vc_text, g.phi_c,
                g.lambda, g.gamma_p, g.Z0, g.Z1, g.alpha, g.phi_r_c, g.phi_v);
  out.log() << line << "results: " << out.directory() << "/cycle.csv, summary.json"
            << (p.snapshots ? ", snapshots.pvd (ParaView: Glyph, sphere, scale by radius; contacts: Tube by normal_force)" : "") << "\n";
  if (v_c == 0.)
    out.log() << "warning: the elastic energy per body never fell below 'Jamming energy threshold' on the "
                 "decompression: no v_c (decompress further, or raise the threshold)\n";
  return 0;
}
} // namespace softgrains
