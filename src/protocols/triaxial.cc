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
#include <softgrains/protocols/sphere_run.h>
#include <softgrains/protocols/triaxial.h>

#include <deal.II/base/parameter_handler.h>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <sys/resource.h>

#include <cmath>
#include <cstdio>
#include <sstream>

namespace softgrains
{
using dealii::ParameterHandler;
namespace Patterns = dealii::Patterns;

void TriaxialProtocol::declare_parameters(ParameterHandler &prm)
{
  prm.enter_subsection("Triaxial");
  prm.declare_entry("Axial strain rate", "0.1", Patterns::Double(0.),
                    "True strain rate of the z side, -d ln L_z / dt [1/s], > 0 (compression).");
  prm.declare_entry("Final axial strain", "0.1", Patterns::Double(0., 2.), "ln(L_z0 / L_z) at which the test ends [-].");
  prm.declare_entry("Output interval", "0.002", Patterns::Double(0.), "Axial strain between two rows of triaxial.csv [-], > 0.");
  prm.declare_entry("Stress control gain", "100", Patterns::Double(0.),
                    "The x and y sides move at the strain rate gain * (axial rate) * (sigma_kk - p0) / p0 [-], > 0: "
                    "sigma_xx and sigma_yy follow p0, the mean stress of the relaxed sample (a lateral rate of half the "
                    "axial one needs an error of 0.5 / gain; 10 kept them within 11 %, 2026-12-24).");
  prm.declare_entry("Initial pressure", "0", Patterns::Double(0.),
                    "0: the test starts from the relaxed sample at v_0, p0 its pressure (Göncü & Luding, Table 4). > 0: "
                    "after the relaxation all three sides follow this p0 for 'Pressure control time' [Pa] (Table 5: "
                    "154.1e3 for every polydispersity), each at the strain rate gain * (axial rate) * (p - p0) / p0, at "
                    "most the axial rate; a sample more than 2 % off p0 at the end stops the run.");
  prm.declare_entry("Pressure control time", "0.05", Patterns::Double(0.),
                    "Duration of that pressure control [s], > 0 (at the axial rate, enough for a strain of this times it).");
  PreparationSettings::declare_parameters(prm, "0.7", "v_0 of the isotropic sample the test starts from (Göncü & Luding: 0.70).");
  prm.leave_subsection();
}

void TriaxialProtocol::parse_parameters(ParameterHandler &prm, RunParameters &p, bool selected)
{
  TriaxialSettings &c = p.triaxial;
  prm.enter_subsection("Triaxial");
  c.strain_rate      = prm.get_double("Axial strain rate");
  c.final_strain     = prm.get_double("Final axial strain");
  c.output_interval  = prm.get_double("Output interval");
  c.gain             = prm.get_double("Stress control gain");
  c.initial_pressure = prm.get_double("Initial pressure");
  c.pressure_time    = prm.get_double("Pressure control time");
  c.preparation      = PreparationSettings::parse_parameters(prm, p, "subsection Triaxial", selected);
  prm.leave_subsection();
  if (!selected)
    return;
  if (p.spheres.dimension != 3)
    invalid(p.file, "subsection Spheres, parameter 'Dimension'", "must be 3 for the triaxial test (disks: the isotropic cycle only)");
  const std::string where = "subsection Triaxial, parameter ";
  if (!(c.strain_rate > 0.))
    invalid(p.file, where + "'Axial strain rate'", "must be > 0 (1/s)");
  if (!(c.final_strain > 0.))
    invalid(p.file, where + "'Final axial strain'", "must be > 0");
  if (!(c.output_interval > 0.))
    invalid(p.file, where + "'Output interval'", "must be > 0");
  if (!(c.gain > 0.))
    invalid(p.file, where + "'Stress control gain'", "must be > 0");
  if (!(c.pressure_time > 0.))
    invalid(p.file, where + "'Pressure control time'", "must be > 0 (s)");
}

std::vector<double> polynomial_fit(const std::vector<double> &x, const std::vector<double> &y, unsigned degree)
{
  const Eigen::Index n = static_cast<Eigen::Index>(x.size()), m = degree + 1;
  if (n < m)
    return {};
  // Columns scaled by the largest |x| for conditioning.
  double s = 0.;
  for (double v : x)
    s = std::max(s, std::abs(v));
  s = s > 0. ? s : 1.;
  Eigen::MatrixXd A(n, m);
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i)
    {
      double t = 1.;
      for (Eigen::Index j = 0; j < m; ++j, t *= x[i] / s)
        A(i, j) = t;
      b(i) = y[i];
    }
  const Eigen::VectorXd c = A.colPivHouseholderQr().solve(b);
  std::vector<double>   out(m);
  double                sj = 1.;
  for (Eigen::Index j = 0; j < m; ++j, sj *= s)
    out[j] = c(j) / sj;
  return out;
}

namespace
{
double poly(const std::vector<double> &c, double x, bool derivative = false)
{
  double v = 0., t = 1.;
  for (std::size_t j = derivative ? 1 : 0; j < c.size(); ++j)
    {
      v += (derivative ? j : 1.) * c[j] * t;
      t *= x;
    }
  return v;
}
} // namespace

std::array<double, 4> hypoplastic_calibration(double sigma2, double E, double g_A, double g_B, double q_max)
{
  // Göncü & Luding, Eq. 10: rows 11 and 22 at A (isotropic, T' = diag(-E, 0, 0)) and at B (peak, T' = 0).
  Eigen::Matrix4d M;
  Eigen::Vector4d r(-E, 0., 0., 0.);
  int             row = 0;
  for (int point = 0; point < 2; ++point)
    {
      const double   g = point == 0 ? g_A : g_B;
      const Eigen::Vector3d T = -Eigen::Vector3d(sigma2 + (point == 0 ? 0. : q_max), sigma2, sigma2);
      const Eigen::Vector3d D(-1., 0.5 * (1. - g), 0.5 * (1. - g));
      const double   trT = T.sum(), trTD = T.dot(D), normD = D.norm();
      const Eigen::Vector3d Ts = T - Eigen::Vector3d::Constant(trT / 3.);
      for (int i = 0; i < 2; ++i, ++row)
        M.row(row) << trT * D[i], T[i] * trTD / trT, normD * T[i] * T[i] / trT, normD * Ts[i] * Ts[i] / trT;
    }
  const Eigen::FullPivLU<Eigen::Matrix4d> lu(M);
  if (!lu.isInvertible())
    return {0., 0., 0., 0.};
  const Eigen::Vector4d C = lu.solve(r);
  return {C[0], C[1], C[2], C[3]};
}

namespace
{
std::string num(double x) { return csv_number(x, 10); }

struct Row
{
  double      eps_a = 0., eps_v = 0.;
  SphereState s;
  double      sigma1() const { return s.stress(2, 2); }
  double      sigma2() const { return 0.5 * (s.stress(0, 0) + s.stress(1, 1)); }
  double      sin_phi() const { return (sigma1() - sigma2()) / (sigma1() + sigma2()); }
};

std::string rows_csv(const std::vector<Row> &rows)
{
  std::ostringstream o;
  o << "eps_a,eps_v,time,volume_fraction,sigma_xx,sigma_yy,sigma_zz,p,q,sin_phi,phi_deg,Z,Z_star,rattler_fraction,"
       "sliding_fraction,kinetic_energy\n";
  for (const Row &r : rows)
    o << num(r.eps_a) << "," << num(r.eps_v) << "," << num(r.s.time) << "," << num(r.s.volume_fraction) << ","
      << num(r.s.stress(0, 0)) << "," << num(r.s.stress(1, 1)) << "," << num(r.s.stress(2, 2)) << "," << num(r.s.pressure)
      << "," << num(r.sigma1() - r.sigma2()) << "," << num(r.sin_phi()) << ","
      << num(std::asin(std::clamp(r.sin_phi(), -1., 1.)) * 180. / M_PI) << "," << num(r.s.Z) << "," << num(r.s.Z_star)
      << "," << num(r.s.rattler_fraction) << "," << num(r.s.sliding_fraction) << "," << num(r.s.kinetic_energy) << "\n";
  return o.str();
}
} // namespace

int TriaxialProtocol::run(const RunParameters &p, bool resume) const
{
  const TriaxialSettings &c     = p.triaxial;
  SphereScene             scene = periodic_gas(p);
  Particles              &P     = scene.particles;
  Domain                 &D     = scene.domain;
  const DemSettings       ds    = dem_settings(p, scene);
  const ContactLaws      &laws  = *p.spheres.laws;
  const ContactLaws       prep  = c.preparation.laws(p);
  RunOutput out(p, has_checkpoint(p, resume));
  install_interrupt_handlers();
  std::ostringstream what;
  what << "triaxial: " << P.n_bodies() << " spheres, gas v = " << p.spheres.gas_fraction << " -> v_0 = "
       << c.preparation.initial_fraction << ", then eps_a to " << c.final_strain << " at " << c.strain_rate
       << " /s with sigma_xx = sigma_yy = p0";
  open_sphere_run(out, p, scene, ds, what.str());
  DemStepper st(P, D, scene.walls, prep, ds);
  // The protocol's variables (in the checkpoint).
  std::vector<Row> rows;
  SphereState      iso;                        // the isotropic state the shear starts from
  double           Lz0 = 0., V0 = 0.;          // its box
  Mat3             stress = Mat3::Zero();      // of the last step (the shear's control)
  double           p_now = 0., p_start = 0., v_before = 0.; // the pressure control's
  bool             shear_laws = false;         // the laws of the test in force (else the preparation's)
  double           shear_start = 0.;
  SphereSnapshots  snapshots(out.directory(), p.snapshots);
  auto             write_rows = [&] { out.write("triaxial.csv", rows_csv(rows)); };
  SphereRun        run(st, D, P, out.log(), p.progress_every, write_rows, p.spheres.rattler_contacts);
  run.enable_checkpoints(
    p, resume,
    [&](BinaryOut &o) {
      o.put(std::uint64_t(rows.size()));
      for (const Row &r : rows)
        o.put(r.eps_a), o.put(r.eps_v), put_state(o, r.s);
      put_state(o, iso);
      o.put(Lz0), o.put(V0), o.put(stress), o.put(p_now), o.put(p_start), o.put(v_before), o.put(shear_laws), o.put(shear_start);
      snapshots.save_state(o);
    },
    [&](BinaryIn &in) {
      rows.resize(in.count(8));
      for (Row &r : rows)
        in.get(r.eps_a), in.get(r.eps_v), get_state(in, r.s);
      get_state(in, iso);
      in.get(Lz0), in.get(V0), in.get(stress), in.get(p_now), in.get(p_start), in.get(v_before), in.get(shear_laws),
        in.get(shear_start);
      snapshots.load_state(in);
    });
  // The gas's box, before a resume loads the checkpoint's.
  const double solid = P.solid_volume();
  const double a_gas = std::cbrt(D.volume()), a0 = std::cbrt(solid / c.preparation.initial_fraction);
  if (run.resume() && shear_laws)
    st.set_laws(laws);
  auto         none  = [](unsigned long, unsigned long) { return false; };
  auto         nop   = [](unsigned long, unsigned long) {};
  auto         record = [&] {
    Row r;
    r.s     = measure_spheres(P, D, st, p.spheres.rattler_contacts);
    r.eps_a = std::log(Lz0 / D.L.z());
    r.eps_v = std::log(D.volume() / V0);
    rows.push_back(r);
  };
  if (run.stage())
    run.cosine_leg("preparation", a_gas, a0, c.preparation.time, none, nop);
  if (run.stage())
    run.cosine_leg("relaxation", a0, a0, std::max(c.preparation.relaxation_time, ds.dt),
                   [](unsigned long k, unsigned long n) { return k + 1 == n; }, nop);
  if (run.stage())
    {
      if (c.initial_pressure > 0.)
        {
          // Göncü & Luding, Table 5: samples of one initial pressure. All three sides follow
          // p = tr(sigma)/3 -> p0 (the preparation's laws still act), the box's only control.
          const double        target = c.initial_pressure;
          const unsigned long n      = std::max(1l, std::lround(c.pressure_time / ds.dt));
          run.steps(
            "pressure control", n,
            [&](unsigned long k) {
              if (k == 0)
                {
                  v_before = P.solid_volume() / D.volume();
                  p_now = p_start = st.virial().trace() / (3. * D.volume());
                }
              D.rate.setConstant(std::clamp(c.gain * c.strain_rate * (p_now - target) / target, -c.strain_rate, c.strain_rate));
              return true;
            },
            [&](unsigned long) {
              p_now = st.virial().trace() / (3. * D.volume());
              return false;
            });
          D.rate.setZero();
          char line[200];
          std::snprintf(line, sizeof line, "  pressure control: p %.5g -> %.5g Pa (target %.5g), v %.4f -> %.4f in %lu steps\n",
                        p_start, p_now, target, v_before, P.solid_volume() / D.volume(), n);
          out.log() << line;
        }
      st.set_laws(laws);
      shear_laws = true;
      iso        = measure_spheres(P, D, st, p.spheres.rattler_contacts);
      const double p0 = iso.pressure;
      if (c.initial_pressure > 0. && !(std::abs(p0 / c.initial_pressure - 1.) <= 0.02))
        throw NumericalError("triaxial: the pressure control ended at p = " + num(p0) + " Pa, more than 2 % off subsection Triaxial, "
                             "'Initial pressure' = " + num(c.initial_pressure) + " Pa: raise 'Pressure control time' (or the 'Stress control gain')");
      if (!(p0 > 0.))
        throw NumericalError("triaxial: the relaxed sample at v_0 = " + num(c.preparation.initial_fraction) +
                             " carries no pressure (p0 = " + num(p0) + " Pa): it is below jamming; raise 'Initial volume fraction'");
      char line[300];
      std::snprintf(line, sizeof line, "  isotropic state: v %.4f, p0 %.5g Pa (sigma %.5g %.5g %.5g), Z %.3f, Z* %.3f\n",
                    iso.volume_fraction, p0, iso.stress(0, 0), iso.stress(1, 1), iso.stress(2, 2), iso.Z, iso.Z_star);
      out.log() << line;
      Lz0    = D.L.z();
      V0     = D.volume();
      stress = iso.stress;
      record();
      snapshots.write(P, D, st);
      shear_start = run.seconds();
    }
  const double p0 = iso.pressure;
  // The shear: z shortened at the axial rate; x and y follow p0 through their strain rates.
  const unsigned long n   = std::max(1l, std::lround(c.final_strain / c.strain_rate / ds.dt));
  const unsigned long per = std::max(1l, std::lround(c.output_interval / c.strain_rate / ds.dt));
  if (run.stage())
    {
      run.steps(
        "shear", n,
        [&](unsigned long) {
          D.rate.z() = -c.strain_rate;
          for (int a = 0; a < 2; ++a)
            D.rate[a] = c.gain * c.strain_rate * (stress(a, a) - p0) / p0;
          return true; // the controller needs the stress of every step
        },
        [&](unsigned long k) {
          stress = st.virial() / D.volume();
          if ((k + 1) % per == 0 || k + 1 == n)
            {
              record();
              if (rows.size() % 10 == 0)
                write_rows();
              if (rows.size() % 25 == 0)
                snapshots.write(P, D, st);
            }
          return false;
        });
      D.rate.setZero();
      write_rows();
      snapshots.write(P, D, st);
    }
  const double shear_seconds = run.seconds() - shear_start;

  // Peak, largest compaction, and the hypoplastic calibration from 5th-order polynomials of
  // q = sigma1 - sigma2 and eps_v against eps_a (their footnote 3: the data are too noisy to
  // differentiate).
  std::size_t ip = 0, iv = 0;
  for (std::size_t k = 0; k < rows.size(); ++k)
    {
      if (rows[k].sin_phi() > rows[ip].sin_phi())
        ip = k;
      if (rows[k].eps_v < rows[iv].eps_v)
        iv = k;
    }
  std::vector<double> ea, q, ev;
  for (const Row &r : rows)
    {
      ea.push_back(r.eps_a);
      q.push_back(r.sigma1() - r.sigma2());
      ev.push_back(r.eps_v);
    }
  const std::vector<double> cq = polynomial_fit(ea, q, 5), cv = polynomial_fit(ea, ev, 5);
  nlohmann::ordered_json hypo;
  if (!cq.empty() && !cv.empty())
    {
      // The peak of the fitted q (on the rows' range), the slopes at A (eps_a = 0) and B.
      double eB = 0., qB = -1e300;
      for (int k = 0; k <= 2000; ++k)
        {
          const double e = ea.back() * k / 2000.;
          if (poly(cq, e) > qB)
            qB = poly(cq, e), eB = e;
        }
      const double E = poly(cq, 0., true), gA = poly(cv, 0., true), gB = poly(cv, eB, true);
      const auto   C = hypoplastic_calibration(p0, E, gA, gB, qB);
      hypo = {{"E", E}, {"q_max", qB}, {"eps_a_peak", eB}, {"compactancy_deg", std::atan(gA) * 180. / M_PI},
              {"dilatancy_deg", std::atan(gB) * 180. / M_PI}, {"C1", C[0]}, {"C2", C[1]}, {"C3", C[2]}, {"C4", C[3]}};
    }
  using Json = nlohmann::ordered_json;
  Json o;
  o["parameter_file"] = p.file;
  o["driver"]         = "triaxial";
  o["complete"]       = true;
  o["source"]         = source_version();
  o["machine"]        = machine_description();
  o["settings"]       = fingerprint_settings(p.fingerprint);
  o["n_spheres"]      = P.n_spheres();
  o["time_step"]      = ds.dt;
  o["steps"]          = st.steps();
  o["processes"]      = parallel::size();
  o["pair_share"]     = st.pair_share(); // the most of the pair list one process computes
  o["isotropic"]      = {{"volume_fraction", iso.volume_fraction}, {"p0", p0}, {"Z", iso.Z}, {"Z_star", iso.Z_star},
                         {"p0_target", c.initial_pressure > 0. ? Json(c.initial_pressure) : Json(nullptr)}};
  const Row &pk       = rows[ip];
  o["peak"]           = {{"sin_phi", pk.sin_phi()}, {"phi_deg", std::asin(std::clamp(pk.sin_phi(), -1., 1.)) * 180. / M_PI},
                         {"eps_a", pk.eps_a}, {"sliding_fraction", pk.s.sliding_fraction}, {"Z", pk.s.Z}};
  o["largest_compaction"] = {{"eps_v", rows[iv].eps_v}, {"eps_a", rows[iv].eps_a}};
  double worst = 0.;
  for (const Row &r : rows)
    worst = std::max({worst, std::abs(r.s.stress(0, 0) / p0 - 1.), std::abs(r.s.stress(1, 1) / p0 - 1.)});
  o["lateral_stress_error_max"] = worst;
  o["hypoplastic"]              = hypo;
  o["wall_time"]                = {{"total", run.seconds()}, {"shear", shear_seconds},
                                   {"per_particle_step", shear_seconds / (double(n) * P.n_bodies())}};
  struct rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  o["peak_memory_mb"] = usage.ru_maxrss / 1024.;
  out.write("summary.json", o.dump(2) + "\n");
  run.finish();
  char line[400];
  std::snprintf(line, sizeof line,
                "done: %lu steps in %.1f s; peak phi_f = %.2f deg at eps_a %.4f (sliding %.1f %%, Z %.2f); largest "
                "compaction eps_v %.4f; lateral stress within %.1f %% of p0\n",
                st.steps(), run.seconds(), std::asin(std::clamp(pk.sin_phi(), -1., 1.)) * 180. / M_PI, pk.eps_a,
                100. * pk.s.sliding_fraction, pk.s.Z, rows[iv].eps_v, 100. * worst);
  out.log() << line << "results: " << out.directory() << "/triaxial.csv, summary.json"
            << (p.snapshots ? ", snapshots.pvd (ParaView: Glyph, sphere, scale by radius)" : "") << "\n";
  return 0;
}
} // namespace softgrains
