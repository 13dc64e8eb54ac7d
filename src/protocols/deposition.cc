#include <softgrains/core/parallel.h>
#include <softgrains/io/checkpoint.h>
#include <softgrains/dem/packing_region.h>
#include <softgrains/dem/sphere_observables.h>
#include <softgrains/dem/sphere_scene.h>
#include <softgrains/dem/sphere_snapshots.h>
#include <softgrains/io/atomic_file.h>
#include <softgrains/io/binary_stream.h>
#include <softgrains/io/parameter_helpers.h>
#include <softgrains/io/parameters.h>
#include <softgrains/io/run_output.h>
#include <softgrains/protocols/deposition.h>

#include <deal.II/base/parameter_handler.h>

#include <nlohmann/json.hpp>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

namespace softgrains
{
using dealii::ParameterHandler;
namespace Patterns = dealii::Patterns;

void DepositionSettings::declare_parameters(ParameterHandler &prm, const char *settling_doc)
{
  prm.declare_entry("Settling time", "100", Patterns::Double(0.), settling_doc);
  prm.declare_entry("Settled kinetic energy", "1e-6", Patterns::Double(0.),
                    "The packing is settled when the translational kinetic energy per body is below this times m g d (m the mean "
                    "body mass, d = 2 <r>) on two rows in a row [-], > 0.");
  prm.declare_entry("Wall exclusion", "2", Patterns::Double(0.),
                    "The bulk where the packing fraction and Z are measured stays this far from the floor and the "
                    "container's wall [d].");
  prm.declare_entry("Surface exclusion", "2", Patterns::Double(0.),
                    "... and this far below the free surface (the median over columns of 2 d of the highest sphere top) [d].");
  prm.declare_entry("Line spacing", "0.05", Patterns::Double(0.),
                    "Spacing of the vertical lines the solid volume is measured on (exact along them) [d], > 0: the "
                    "packing fraction's discretisation error (docs/accuracy_vs_cost.md).");
  prm.declare_entry("Output interval", "2", Patterns::Double(0.), "Time between rows of deposition.csv [tau], > 0.");
}

DepositionSettings DepositionSettings::parse_parameters(ParameterHandler &prm, const RunParameters &p,
                                                        const std::string &where, bool selected)
{
  DepositionSettings s;
  s.settling_time     = prm.get_double("Settling time");
  s.settled_energy    = prm.get_double("Settled kinetic energy");
  s.wall_exclusion    = prm.get_double("Wall exclusion");
  s.surface_exclusion = prm.get_double("Surface exclusion");
  s.line_spacing      = prm.get_double("Line spacing");
  s.output_interval   = prm.get_double("Output interval");
  if (!selected)
    return s;
  if (p.spheres.dimension != 3)
    invalid(p.file, "subsection Spheres, parameter 'Dimension'", "must be 3 for " + where.substr(11) + " (disks: the isotropic cycle only)");
  const std::string w = where + ", parameter ";
  if (!(s.settled_energy > 0.))
    invalid(p.file, w + "'Settled kinetic energy'", "must be > 0");
  if (!(s.line_spacing > 0.) || s.line_spacing > 0.5)
    invalid(p.file, w + "'Line spacing'", "must be in (0, 0.5] (diameters)");
  if (!(s.output_interval > 0.))
    invalid(p.file, w + "'Output interval'", "must be > 0 (tau)");
  const Vec3 g = p.spheres.gravity;
  if (!(g.z() < 0.) || std::hypot(g.x(), g.y()) > 1e-12 * std::abs(g.z()))
    invalid(p.file, "subsection DEM, parameter 'Gravity'", where.substr(where.find(' ') + 1) +
                                                               " needs gravity along -z (e.g. 0, 0, -9.81)");
  return s;
}

void BoxCompressionProtocol::declare_parameters(ParameterHandler &prm)
{
  prm.enter_subsection("Box compression");
  prm.declare_entry("Initial side", "140", Patterns::Double(0.), "Side of the box in x and y at the start [d] (seed 003: 140).");
  prm.declare_entry("Final side", "30", Patterns::Double(0.), "... at the end of the compression [d] (seed 003: 30).");
  prm.declare_entry("Height", "50", Patterns::Double(0.),
                    "Height of the box, floor to ceiling (fixed) [d] (seed 003: 50); the starting gas fills it.");
  prm.declare_entry("Strain rate", "0.0025", Patterns::Double(0.),
                    "True strain rate of the x and y sides, -dL/dt / L [1/tau] (seed 003: 0.0025).");
  prm.declare_entry("Relaxation time", "100", Patterns::Double(0.),
                    "At most this long after the compression for the packing to settle [tau] (seed 003: 100).");
  DepositionSettings::declare_parameters(prm, "Time under gravity before the compression [tau] (seed 003: 100).");
  prm.leave_subsection();
}

void BoxCompressionProtocol::parse_parameters(ParameterHandler &prm, RunParameters &p, bool selected)
{
  BoxCompressionSettings &c = p.box_compression;
  prm.enter_subsection("Box compression");
  c.initial_side    = prm.get_double("Initial side");
  c.final_side      = prm.get_double("Final side");
  c.height          = prm.get_double("Height");
  c.strain_rate     = prm.get_double("Strain rate");
  c.relaxation_time = prm.get_double("Relaxation time");
  c.deposition      = DepositionSettings::parse_parameters(prm, p, "subsection Box compression", selected);
  prm.leave_subsection();
  if (!selected)
    return;
  const std::string w = "subsection Box compression, parameter ";
  if (!(c.final_side > 0.) || !(c.initial_side > c.final_side))
    invalid(p.file, w + "'Final side'", "must be > 0 and below 'Initial side'");
  if (!(c.height > 0.))
    invalid(p.file, w + "'Height'", "must be > 0");
  if (!(c.strain_rate > 0.))
    invalid(p.file, w + "'Strain rate'", "must be > 0 (1/tau)");
}

void PouringProtocol::declare_parameters(ParameterHandler &prm)
{
  prm.enter_subsection("Pouring");
  prm.declare_entry("Container", "cylinder", Patterns::Selection("cylinder|box"),
                    "A vertical cylinder (seed 003) or a square box of four walls (seed 000), on a floor.");
  prm.declare_entry("Container diameter", "40", Patterns::Double(0.),
                    "Inner diameter of the cylinder, or the box's side [d] (seed 003: 40; seed 000: a box of 0.1 m).");
  DepositionSettings::declare_parameters(prm, "At most this long for the packing to settle [tau] (seed 003: 100 with the fall).");
  prm.leave_subsection();
}

void PouringProtocol::parse_parameters(ParameterHandler &prm, RunParameters &p, bool selected)
{
  PouringSettings &c = p.pouring;
  prm.enter_subsection("Pouring");
  c.container          = prm.get("Container");
  c.container_diameter = prm.get_double("Container diameter");
  c.deposition         = DepositionSettings::parse_parameters(prm, p, "subsection Pouring", selected);
  prm.leave_subsection();
  if (selected && !(c.container_diameter > 2. * c.deposition.wall_exclusion + 2.))
    invalid(p.file, "subsection Pouring, parameter 'Container diameter'",
            "must exceed twice 'Wall exclusion' plus 2 (diameters): the bulk needs room");
}

namespace
{
std::string num(double x) { return csv_number(x, 10); }

struct Row
{
  std::string phase;
  double      t = 0., side = 0., surface = 0., energy = 0., Z = 0.; ///< tau, d, d, m g d, -
};

/// What the two protocols share after their scene is built: the phases, the bulk measurement,
/// the outputs. box: the compression's settings, nullptr for pouring; container: the x, y extent
/// of the packing (its centre, and the cylinder's radius or the box's half sides; none: the
/// periodic box's whole extent). resume: from the run folder's checkpoint, if there is one.
int deposit(const RunParameters &p, SphereScene scene, const DepositionSettings &m, const BoxCompressionSettings *box,
            const PackingRegion &container, const std::string &what, bool resume)
{
  const auto         t0 = std::chrono::steady_clock::now();
  Particles         &P  = scene.particles;
  Domain            &D  = scene.domain;
  const DemSettings  ds = dem_settings(p, scene);
  const double       d  = 2. * p.spheres.sizes.mean_radius, g = -p.spheres.gravity.z(), tau = std::sqrt(d / g);
  double             m_mean = 0.;
  for (double mb : P.mass)
    m_mean += mb / P.n_bodies();
  const double e_unit = m_mean * g * d;
  RunOutput    out(p, has_checkpoint(p, resume));
  install_interrupt_handlers();
  open_sphere_run(out, p, scene, ds, what);
  {
    char line[200];
    std::snprintf(line, sizeof line, "  units: d = %.4g m, tau = sqrt(d/g) = %.4g s = %.0f steps, m g d = %.4g J\n", d, tau,
                  tau / ds.dt, e_unit);
    out.log() << line;
  }
  DemStepper       st(P, D, scene.walls, *p.spheres.laws, ds);
  // The protocol's variables (in the checkpoint).
  std::vector<Row> rows;
  int              below   = 0;     // rows in a row below the settled energy, in the running phase
  bool             settled = false;
  auto             write_rows = [&] {
    std::ostringstream o;
    o << "phase,time,side,surface_height,translational_energy,Z\n";
    for (const Row &r : rows)
      o << r.phase << "," << num(r.t) << "," << num(r.side) << "," << num(r.surface) << "," << num(r.energy) << "," << num(r.Z)
        << "\n";
    out.write("deposition.csv", o.str());
  };
  const PackingRegion &xy = container;
  auto record = [&](const char *phase) {
    Row r;
    r.phase   = phase;
    r.t       = st.time() / tau;
    r.side    = D.L.x() / d;
    r.surface = free_surface_height(P, D, xy, 2. * d) / d;
    double ke = 0.; // translational: see deposition.h
    for (unsigned b = 0; b < P.n_bodies(); ++b)
      ke += 0.5 * P.mass[b] * P.v[b].squaredNorm();
    r.energy = ke / P.n_bodies() / e_unit;
    r.Z       = 2. * touching_bodies(P, D, st).size() / P.n_bodies();
    rows.push_back(r);
    return r.energy;
  };
  SphereRun       run(st, D, P, out.log(), p.progress_every, write_rows, p.spheres.rattler_contacts, t0);
  SphereSnapshots snapshots(out.directory(), p.snapshots);
  run.enable_checkpoints(
    p, resume,
    [&](BinaryOut &o) {
      o.put(std::uint64_t(rows.size()));
      for (const Row &r : rows)
        o.put(r.phase), o.put(r.t), o.put(r.side), o.put(r.surface), o.put(r.energy), o.put(r.Z);
      o.put(below), o.put(settled);
      snapshots.save_state(o);
    },
    [&](BinaryIn &in) {
      rows.resize(in.count(8));
      for (Row &r : rows)
        in.get(r.phase), in.get(r.t), in.get(r.side), in.get(r.surface), in.get(r.energy), in.get(r.Z);
      in.get(below), in.get(settled);
      snapshots.load_state(in);
    });
  if (!run.resume())
    snapshots.write(P, D, st);
  const long every = std::max(1l, std::lround(m.output_interval * tau / ds.dt));
  // A stage of at most T tau; `until_settled`: it ends at the second row in a row below the
  // settled energy (one row could be a momentary dip, e.g. between two avalanches of the surface).
  // Returns whether it ended settled: its last two rows below.
  auto phase = [&](const char *name, double T, bool until_settled) {
    const unsigned long n = std::max(0l, std::lround(T * tau / ds.dt));
    run.steps(
      name, n,
      [&](unsigned long k) {
        if (k == 0)
          below = 0;
        return false;
      },
      [&](unsigned long k) {
        if ((k + 1) % every == 0 || k + 1 == n)
          {
            below = record(name) < m.settled_energy ? below + 1 : 0;
            return until_settled && below >= 2;
          }
        return false;
      });
    return below >= 2;
  };
  if (box)
    {
      if (run.stage())
        {
          phase("settling", m.settling_time, false);
          snapshots.write(P, D, st);
        }
      if (run.stage())
        {
          const double rate = box->strain_rate / tau, T = std::log(box->initial_side / box->final_side) / box->strain_rate;
          D.rate            = Vec3(-rate, -rate, 0.);
          phase("compression", T, false);
          D.rate.setZero();
          snapshots.write(P, D, st);
        }
      if (run.stage())
        settled = phase("relaxation", box->relaxation_time, true);
    }
  else if (run.stage())
    settled = phase("settling", m.settling_time, true);
  snapshots.write(P, D, st);
  write_rows();

  // The bulk.
  const double  h_s = free_surface_height(P, D, xy, 2. * d);
  PackingRegion bulk = xy;
  bulk.z_lo          = m.wall_exclusion * d;
  bulk.z_hi          = h_s - m.surface_exclusion * d;
  const double  e    = m.wall_exclusion * d;
  if (bulk.radius > 0.)
    bulk.radius -= e;
  if (bulk.half_x > 0.)
    {
      bulk.half_x -= e;
      bulk.half_y -= e;
    }
  const bool   thick = bulk.z_hi - bulk.z_lo >= 2. * d;
  const double phi   = thick ? packing_fraction(P, D, bulk, m.line_spacing * d) : 0.;
  const auto [Z, n_bulk] = region_coordination(P, D, st, bulk);
  // The profile over the whole x, y extent (walls included), slabs of d / 4.
  std::vector<double> edges;
  for (double z = 0.; z < h_s + d; z += 0.25 * d)
    edges.push_back(z);
  const std::vector<double> prof = packing_profile(P, D, xy, edges, m.line_spacing * d);
  {
    std::ostringstream o;
    o << "z,volume_fraction\n";
    for (std::size_t k = 0; k < prof.size(); ++k)
      o << num(0.5 * (edges[k] + edges[k + 1]) / d) << "," << num(prof[k]) << "\n";
    out.write("profile.csv", o.str());
  }
  const double wall = run.seconds();
  using Json        = nlohmann::ordered_json;
  Json o;
  o["parameter_file"]   = p.file;
  o["driver"]           = p.driver;
  o["complete"]         = settled && thick;
  o["settled"]          = settled;
  o["source"]           = source_version();
  o["machine"]          = machine_description();
  o["settings"]         = fingerprint_settings(p.fingerprint);
  o["n_bodies"]         = P.n_bodies();
  o["n_spheres"]        = P.n_spheres();
  o["grain"]            = {{"shape", p.spheres.shape.name()},
                           {"spheres_per_body", double(P.n_spheres()) / P.n_bodies()},
                           {"bumpiness", p.spheres.shape.bumpiness()},
                           {"volume", P.solid_volume() / P.n_bodies()}};
  o["diameter"]         = d;
  o["tau"]              = tau;
  o["time_step"]        = ds.dt;
  o["steps"]            = st.steps();
  o["neighbour_builds"] = st.pairs().builds();
  o["processes"]      = parallel::size();
  o["pair_share"]     = st.pair_share(); // the most of the pair list one process computes
  o["time"]             = st.time() / tau;
  o["final_side"]       = D.L.x() / d;
  o["surface_height"]   = h_s / d;
  o["area"] = (xy.radius > 0. ? M_PI * xy.radius * xy.radius : xy.half_x > 0. ? 4. * xy.half_x * xy.half_y : D.L.x() * D.L.y()) /
              (d * d); // the container's floor [d^2]
  o["bulk"] = {{"z_lo", bulk.z_lo / d}, {"z_hi", bulk.z_hi / d}, {"radius", bulk.radius / d},
               {"half_side", bulk.half_x / d}, {"bodies", n_bulk}};
  o["packing_fraction"] = thick ? Json(phi) : Json(nullptr);
  o["Z"]                = Z;
  o["translational_energy"] = rows.empty() ? 0. : rows.back().energy;
  o["wall_time"]        = {{"total", wall}, {"per_particle_step", wall / std::max(1.0, double(st.steps()) * P.n_bodies())}};
  struct rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  o["peak_memory_mb"] = usage.ru_maxrss / 1024.;
  out.write("summary.json", o.dump(2) + "\n");
  run.finish();
  char line[300];
  std::snprintf(line, sizeof line,
                "done: %lu steps in %.1f s (%.3g us per particle-step); surface at %.2f d, bulk %.2f-%.2f d (%u bodies): "
                "packing fraction %.4f, Z %.3f\n",
                st.steps(), wall, 1e6 * wall / std::max(1.0, double(st.steps()) * P.n_bodies()), h_s / d, bulk.z_lo / d,
                bulk.z_hi / d, n_bulk, phi, Z);
  out.log() << line << "results: " << out.directory() << "/deposition.csv, profile.csv, summary.json"
            << (p.snapshots ? ", snapshots.pvd" : "") << "\n";
  if (!settled)
    throw NumericalError("the packing did not settle: translational kinetic energy per body " + std::to_string(rows.back().energy) +
                         " m g d at the end, above 'Settled kinetic energy' (" + std::to_string(m.settled_energy) +
                         "); its packing fraction is written but it is not a static state (allow more time)");
  if (!thick)
    throw NumericalError("the packing's bulk is thinner than 2 d (surface at " + std::to_string(h_s / d) +
                         " d, exclusions included): no packing fraction; use more spheres or smaller exclusions");
  return 0;
}
} // namespace

int BoxCompressionProtocol::run(const RunParameters &p, bool resume) const
{
  const BoxCompressionSettings &c = p.box_compression;
  const double                  d = 2. * p.spheres.sizes.mean_radius;
  const Vec3                    L(c.initial_side * d, c.initial_side * d, c.height * d);
  SphereScene                   scene = RandomGas(p).place(Vec3::Zero(), L, {{true, true, false}}, 0.);
  PlaneWall                     floor, ceiling;
  ceiling.point  = Vec3(0., 0., L.z());
  ceiling.normal = -Vec3::UnitZ();
  scene.walls.planes = {floor, ceiling};
  std::ostringstream what;
  what << "box compression: " << scene.particles.n_bodies() << " spheres in " << c.initial_side << " d x " << c.initial_side
       << " d x " << c.height << " d (gas v = " << scene.particles.solid_volume() / L.prod() << "), settled "
       << c.deposition.settling_time << " tau, x and y at " << c.strain_rate << " / tau to " << c.final_side << " d";
  PackingRegion whole; // the periodic box's x, y extent
  return deposit(p, std::move(scene), c.deposition, &c, whole, what.str(), resume);
}

int PouringProtocol::run(const RunParameters &p, bool resume) const
{
  const PouringSettings &c = p.pouring;
  const double           d = 2. * p.spheres.sizes.mean_radius, half = 0.5 * c.container_diameter * d;
  const bool             cylinder = c.container == "cylinder";
  // The gas fills the container from the floor up: the height its volume fraction asks for (the
  // cylinder's area, or the box's).
  const RandomGas gas(p);
  const double    H     = gas.solid_volume() / (p.spheres.gas_fraction * (cylinder ? M_PI : 4.) * half * half);
  SphereScene     scene = gas.place(Vec3(-half, -half, 0.), Vec3(2. * half, 2. * half, H), {{false, false, false}},
                                  cylinder ? half : 0.);
  scene.walls.planes.push_back(PlaneWall()); // the floor
  PackingRegion xy;
  if (cylinder)
    {
      CylinderWall cyl;
      cyl.radius = half;
      scene.walls.cylinders.push_back(cyl);
      xy.radius = half;
    }
  else
    {
      for (int k = 0; k < 2; ++k)
        for (double side : {-1., 1.})
          {
            PlaneWall w;
            w.point[k]  = side * half;
            w.normal[k] = -side;
            w.normal.z() = 0.;
            scene.walls.planes.push_back(w);
          }
      xy.half_x = xy.half_y = half;
    }
  std::ostringstream what;
  what << "pouring: " << scene.particles.n_bodies() << " bodies (" << p.spheres.shape.name() << ", "
       << scene.particles.n_spheres() << " spheres), a gas of v = " << p.spheres.gas_fraction << " " << H / d << " d high, into a " << c.container << " of "
       << c.container_diameter << " d";
  return deposit(p, std::move(scene), c.deposition, nullptr, xy, what.str(), resume);
}
} // namespace softgrains
