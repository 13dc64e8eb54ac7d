#include <softgrains/io/atomic_file.h>
#include <softgrains/io/parameter_helpers.h>
#include <softgrains/io/parameters.h>
#include <softgrains/io/prm_reader.h>
#include <softgrains/protocols/protocol.h>

#include <deal.II/base/parameter_handler.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <sstream>

namespace softgrains
{
using dealii::ParameterHandler;
namespace Patterns = dealii::Patterns;

namespace
{
/// Calls f(path, value) for every "set Name = value" line of a .prm listing, path =
/// "Subsection/.../Name" (lines may already carry a path: the result is the same).
void for_each_setting(const std::string &listing, const std::function<void(const std::string &, const std::string &)> &f)
{
  auto trim = [](std::string x) {
    const auto a = x.find_first_not_of(" \t"), b = x.find_last_not_of(" \t");
    return a == std::string::npos ? std::string() : x.substr(a, b - a + 1);
  };
  std::vector<std::string> path;
  std::istringstream       in(listing);
  for (std::string line; std::getline(in, line);)
    {
      const std::string word = trim(line);
      if (word.rfind("subsection ", 0) == 0)
        path.push_back(trim(word.substr(11)));
      else if (word == "end" && !path.empty())
        path.pop_back();
      else if (word.rfind("set ", 0) == 0 && word.find('=') != std::string::npos)
        {
          const auto  eq  = word.find('=');
          std::string key;
          for (const std::string &s : path)
            key += s + "/";
          f(key + trim(word.substr(4, eq - 4)), trim(word.substr(eq + 1)));
        }
    }
}

void declare(ParameterHandler &prm)
{
  // First what the run does (`Driver`) and each protocol's subsection (protocols/protocol.h).
  declare_protocol_parameters(prm);
  prm.declare_entry("Grain model", "rigid", Patterns::Selection("rigid|deformable"),
                    "rigid: rigid disks (the limiting case). deformable: plane-strain neo-Hookean finite-element "
                    "grains on the mesh template 'Mesh' (subsection Deformable grains).");
  prm.declare_entry("Threads", "0", Patterns::Integer(0),
                    "Threads for the per-grain finite-element work of a step (OpenMP); 0: as many as the machine "
                    "has cores (or OMP_NUM_THREADS), shared among the MPI processes on the machine. The results "
                    "do not depend on it, and a checkpoint resumes with any value. Give 1 to each of several runs "
                    "that share a machine.");

  DeformableGrainSettings::declare_parameters(prm);
  NewtonSettings::declare_parameters(prm);

  prm.enter_subsection("Sample");
  prm.declare_entry("Number of grains", "200", Patterns::Integer(1), "Number of disks N_p.");
  prm.declare_entry("Mean diameter", "1e-3", Patterns::Double(0.), "Mean grain diameter d [m], > 0.");
  prm.declare_entry("Size distribution", "uniform", Patterns::Selection("uniform|bidisperse"),
                    "uniform: diameters uniform in [d(1-s), d(1+s)]; bidisperse: 50:50 by number of two "
                    "diameters with ratio 'Diameter ratio' and mean d.");
  prm.declare_entry("Size dispersion", "0.1", Patterns::Double(0., 0.99),
                    "s of the uniform distribution [-], in [0, 0.99].");
  prm.declare_entry("Diameter ratio", "1.4", Patterns::Double(1.), "d_large/d_small of the bidisperse distribution [-], >= 1.");
  prm.declare_entry("Seed", "1", Patterns::Integer(0), "Random seed of sizes, deposition and material assignment.");
  prm.declare_entry("Deposition gap", "0.02", Patterns::Double(0., 0.5),
                    "Radii are inflated by (1 + gap) during the geometric deposition, so that no two grains "
                    "touch at the start [-], in [0, 0.5].");
  prm.declare_entry("Aspect ratio", "1", Patterns::Double(0.05, 20.), "Expected box height/width after deposition [-].");
  prm.declare_entry("Positions file", "", Patterns::Anything(),
                    "If not empty: read the grains from this file instead of depositing them, one 'x y radius' "
                    "per line [m] ('#' starts a comment); relative paths are relative to the .prm file.");
  prm.declare_entry("Box width", "0", Patterns::Double(0.), "Box width [m] for a positions file (the box is [0, width] x [0, height]).");
  prm.declare_entry("Box height", "0", Patterns::Double(0.), "Box height [m] for a positions file.");
  prm.declare_entry("Grain rotations", "free", Patterns::Selection("free|fixed"),
                    "Rigid disks only. free: the disks turn (rolling). fixed: they translate only, as with an "
                    "infinite rolling resistance: the no-rolling limit that Rowe's and Jerves & Galindo-Torres' "
                    "strength of a packing assume (docs/jerves2021.md, 'Why Eq. 12 overshoots'). A positions "
                    "file may then give no spins.");
  prm.leave_subsection();

  SceneWalls::declare_parameters(prm);

  prm.enter_subsection("Materials");
  prm.declare_entry("Density", "1000", Patterns::Double(0.), "Grain density rho [kg/m^3] (2D: per metre of thickness), > 0.");
  prm.declare_entry("Young modulus", "1e7", Patterns::Double(0.),
                    "Young modulus E [Pa]; pressure levels are given as P/E. Rigid grains use it only as that unit.");
  prm.declare_entry("Grain friction", "0", Patterns::Double(0.),
                    "Grain-grain friction coefficient mu [-] when all grains share one material.");
  prm.declare_entry("Wall friction", "0", Patterns::Double(0.), "Grain-wall friction coefficient [-].");
  prm.declare_entry("Number of materials", "1", Patterns::Integer(1, 64), "Number of grain materials.");
  prm.declare_entry("Material fractions", "", Patterns::List(Patterns::Double(0., 1.)),
                    "Number fraction of each material (comma separated, summing to 1); empty: equal fractions.");
  prm.declare_entry("Material friction", "", Patterns::List(Patterns::Double(0.)),
                    "Friction coefficient of each material, used by the mixing rule; empty: 'Grain friction' for all.");
  prm.declare_entry("Friction mixing rule", "geometric", Patterns::Selection("geometric|arithmetic|table"),
                    "mu of a pair of materials A, B: geometric sqrt(mu_A mu_B), arithmetic (mu_A + mu_B)/2, or "
                    "table: from 'Friction table' (unlisted pairs: geometric).");
  prm.declare_entry("Friction table", "", Patterns::Anything(),
                    "Pairs 'a b mu' separated by ';' (materials numbered from 0), e.g. '0 1 0.3; 1 1 0.5'.");
  prm.leave_subsection();

  prm.enter_subsection("Gravity");
  prm.declare_entry("Gravity", "0, 0", Patterns::List(Patterns::Double(), 2, 2),
                    "Gravity vector g_x, g_y [m/s^2]; 0, 0 switches gravity off.");
  prm.leave_subsection();

  prm.enter_subsection("Time stepping");
  prm.declare_entry("Time step", "2e-5", Patterns::Double(0.),
                    "Time step h [s], > 0. Keep h well below d sqrt(rho/P) at the lowest pressure level.");
  prm.declare_entry("Theta", "1", Patterns::Double(0.5, 1.),
                    "theta of the Moreau-Jean scheme, in [0.5, 1]. 1 removes any penetration at the next step; "
                    "below 1 an impact leaves up to h(1-theta) times its speed of penetration (docs/design.md).");
  prm.declare_entry("Alert distance", "0.05", Patterns::Double(0.),
                    "Gap below which a pair enters the contact problem, in mean diameters [-].");
  prm.declare_entry("Adaptive alert distance", "true", Patterns::Bool(),
                    "Widen a step's alert distance to 2 h v_max when the bodies move fast enough to close by more "
                    "than 'Alert distance' within the step (v_max: the largest body or node speed at the step's start "
                    "and after the external forces): no contact is missed, however long the step. false: the fixed "
                    "distance; contacts found penetrating when first detected are counted (summary.json "
                    "missed_contacts) and reported (docs/accuracy_vs_cost.md, \"Rigid compaction: time step\").");
  prm.leave_subsection();

  declare_contact_solver_parameters(prm);

  prm.enter_subsection("Observables");
  prm.declare_entry("Bulk margin", "3", Patterns::Double(0.),
                    "The bulk window (bulk phi, bulk Z*) is the box inset by this many mean diameters [-].");
  prm.declare_entry("Force threshold", "1e-6", Patterns::Double(0.),
                    "A contact carries force if f_n > threshold x <f_n> [-] (Z, rattlers).");
  prm.declare_entry("Single-grain b", "0", Patterns::Double(0.),
                    "b of Eq. 5 from a single-grain calibration of the same template (summary.json of a calibration "
                    "run) [-]. With b > 0 the summary fits phi_max of Eq. 6 and gives Eq. 7's K; 0 = skip.");
  prm.declare_entry("Single-grain phi_max", "0", Patterns::Double(0., 1.),
                    "phi_p,max of the same single-grain Eq. 5 fit: with 'Single-grain b', the summary evaluates "
                    "Eq. 3 (K) and Eq. 4 (P) from the single grain at the same volumetric strain. 0 = skip.");
  prm.declare_entry("Voronoi cells", "false", Patterns::Bool(),
                    "Radical Voronoi cells of the grains at every stable state, clipped to the box: the mean "
                    "Voronoi strain eps_c = <-ln(V_l / V_l,0)> against the first stable state (Cantor et al. 2020).");
  prm.leave_subsection();

  prm.enter_subsection("Output");
  prm.declare_entry("Directory", "results/run", Patterns::Anything(),
                    "Run folder (created); relative paths are relative to the working directory.");
  prm.declare_entry("Snapshots", "true", Patterns::Bool(),
                    "Write a snapshot of grains, walls and contacts per stable state: snapshots/snapshot_NNNN.h5 (HDF5, "
                    "units as attributes) and the same blocks as VTU files indexed by snapshots.pvd (ParaView, "
                    "meshio); docs/outputs.md lists every field.");
  prm.declare_entry("Plots", "true", Patterns::Bool(), "Write PNG plots phi(P) and Z(phi) at the end (python3-matplotlib).");
  prm.declare_entry("Progress interval", "2000", Patterns::Integer(0), "Steps between progress lines (0: none).");
  prm.declare_entry("Checkpoint interval", "10", Patterns::Double(0.),
                    "Compaction and the sphere protocols: minutes of wall time between checkpoints (<dir>/checkpoint, "
                    "written atomically; a compaction also writes one at every stable state, every run one on "
                    "SIGINT/SIGTERM); 0 = none but the one on a signal. "
                    "softgrains case.prm --resume continues from it.");
  prm.leave_subsection();
}

} // namespace

std::vector<double> doubles(const std::string &s)
{
  std::vector<double> out;
  for (const std::string &x : dealii::Utilities::split_string_list(s))
    out.push_back(dealii::Utilities::string_to_double(x));
  return out;
}

[[noreturn]] void invalid(const std::string &file, const std::string &where, const std::string &what)
{
  throw InputError(file + ": " + where + ": " + what);
}

bool exists_or_invalid(const std::string &file, const std::string &where, const std::filesystem::path &path)
{
  std::error_code ec;
  const bool      found = std::filesystem::exists(path, ec);
  if (ec)
    invalid(file, where, quote_value(path.string()) + ": " + ec.message());
  return found;
}

void check_increasing(const std::string &file, const std::string &where, const std::vector<double> &v, bool positive)
{
  for (std::size_t k = 0; k < v.size(); ++k)
    {
      if (positive && !(v[k] > 0.))
        invalid(file, where, "every value must be > 0");
      if (k > 0 && !(v[k] > v[k - 1]))
        invalid(file, where, "values must increase");
    }
}

std::string canonical_fingerprint(const std::string &listing)
{
  // Defaults, by "Subsection/.../Name".
  static const std::map<std::string, std::string> defaults = [] {
    ParameterHandler prm;
    declare(prm);
    std::ostringstream all;
    prm.print_parameters(all, ParameterHandler::ShortPRM);
    std::map<std::string, std::string> d;
    for_each_setting(all.str(), [&](const std::string &key, const std::string &value) { d[key] = value; });
    return d;
  }();
  std::string out;
  for_each_setting(listing, [&](const std::string &key, const std::string &value) {
    if (key.rfind("Output/", 0) == 0 || key == "Threads") // neither changes the results
      return;
    const auto d = defaults.find(key);
    if (d == defaults.end() || d->second != value)
      out += "set " + key + " = " + value + "\n";
  });
  return out;
}

std::string fingerprint_without(const std::string &fingerprint, const std::set<std::string> &keys)
{
  std::string out;
  for_each_setting(canonical_fingerprint(fingerprint), [&](const std::string &key, const std::string &value) {
    if (!keys.count(key))
      out += "set " + key + " = " + value + "\n";
  });
  return out;
}

void print_parameters(std::ostream &out)
{
  ParameterHandler prm;
  declare(prm);
  // deal.II's styles show either the defaults (Text) or the patterns (Description); read its
  // JSON listing and print default, allowed values and documentation together.
  std::stringstream json;
  prm.print_parameters(json, ParameterHandler::OutputStyle(ParameterHandler::JSON | ParameterHandler::KeepDeclarationOrder));
  boost::property_tree::ptree tree;
  boost::property_tree::read_json(json, tree);
  out << "# softgrains parameters: 'set Name = default' as in a .prm file; allowed values and\n"
      << "# documentation (units in brackets) below each.\n";
  std::function<void(const boost::property_tree::ptree &, const std::string &)> walk =
    [&](const boost::property_tree::ptree &node, const std::string &indent) {
      for (const auto &[key, child] : node)
        {
          const std::string name = demangle_prm_name(key);
          if (child.count("default_value"))
            out << indent << "set " << name << " = " << child.get<std::string>("default_value") << "\n"
                << indent << "    # allowed: " << child.get<std::string>("pattern_description") << "\n"
                << indent << "    # " << child.get<std::string>("documentation") << "\n";
          else
            {
              out << "\n" << indent << "subsection " << name << "\n";
              walk(child, indent + "  ");
              out << indent << "end\n";
            }
        }
    };
  walk(tree, "");
}

RunParameters read_parameters(const std::string &file, const std::vector<std::string> &overrides)
{
  {
    std::error_code ec;
    if (!std::filesystem::exists(file, ec))
      throw InputError("parameter file " + quote_value(file) + (ec ? ": " + ec.message() : std::string(" does not exist")));
  }
  ParameterHandler prm;
  declare(prm);
  read_prm_file(prm, file, overrides); // then the command line's --set, checked the same way

  RunParameters p;
  p.file   = file;
  p.deformable  = prm.get("Grain model") == "deformable";
  p.threads     = prm.get_integer("Threads");
  p.grain  = DeformableGrainSettings::parse_parameters(prm, file, p.deformable);
  p.newton = NewtonSettings::parse_parameters(prm);
  const std::filesystem::path dir = std::filesystem::path(file).parent_path();

  p.walls = SceneWalls::parse_parameters(prm, file);
  prm.enter_subsection("Sample");
  p.sample.n_grains       = prm.get_integer("Number of grains");
  p.sample.mean_diameter  = prm.get_double("Mean diameter");
  p.sample.distribution   = prm.get("Size distribution") == "uniform" ? SizeDistribution::uniform : SizeDistribution::bidisperse;
  p.sample.dispersion     = prm.get_double("Size dispersion");
  p.sample.diameter_ratio = prm.get_double("Diameter ratio");
  p.sample.seed           = prm.get_integer("Seed");
  p.sample.deposition_gap = prm.get_double("Deposition gap");
  p.sample.aspect_ratio   = prm.get_double("Aspect ratio");
  p.positions_file        = prm.get("Positions file");
  p.box_width             = prm.get_double("Box width");
  p.box_height            = prm.get_double("Box height");
  p.fixed_rotations       = prm.get("Grain rotations") == "fixed";
  prm.leave_subsection();
  if (p.fixed_rotations && p.deformable)
    invalid(file, "subsection Sample, parameter 'Grain rotations'",
            "'fixed' is for rigid disks only (Grain model = rigid); deformable grains take 'free'");
  if (!(p.sample.mean_diameter > 0.))
    invalid(file, "subsection Sample, parameter 'Mean diameter'", "must be > 0 (a diameter in m)");
  if (!p.positions_file.empty())
    {
      if (std::filesystem::path(p.positions_file).is_relative())
        p.positions_file = (dir / p.positions_file).string();
      if (!exists_or_invalid(file, "subsection Sample, parameter 'Positions file'", p.positions_file))
        invalid(file, "subsection Sample, parameter 'Positions file'", "file " + quote_value(p.positions_file) + " does not exist");
      if (p.walls.kind == SceneWalls::Kind::box && (!(p.box_width > 0.) || !(p.box_height > 0.)))
        invalid(file, "subsection Sample, parameters 'Box width' and 'Box height'",
                "must both be > 0 with a positions file and Scene/Walls = box (the walls would overlap)");
    }

  prm.enter_subsection("Materials");
  const double rho      = prm.get_double("Density");
  p.young_modulus       = prm.get_double("Young modulus");
  const double mu       = prm.get_double("Grain friction");
  p.wall_friction       = prm.get_double("Wall friction");
  const unsigned n_mat  = prm.get_integer("Number of materials");
  p.material_fractions  = doubles(prm.get("Material fractions"));
  std::vector<double> mat_mu = doubles(prm.get("Material friction"));
  const std::string   rule   = prm.get("Friction mixing rule");
  const std::string   table  = prm.get("Friction table");
  prm.leave_subsection();
  if (!(rho > 0.))
    invalid(file, "subsection Materials, parameter 'Density'", "must be > 0 (kg/m^3)");
  if (!(p.young_modulus > 0.))
    invalid(file, "subsection Materials, parameter 'Young modulus'", "must be > 0 (Pa)");
  if (mat_mu.empty())
    mat_mu.assign(n_mat, mu);
  if (mat_mu.size() != n_mat)
    invalid(file, "subsection Materials, parameter 'Material friction'",
            "needs one value per material (" + std::to_string(n_mat) + ")");
  if (p.material_fractions.empty())
    p.material_fractions.assign(n_mat, 1. / n_mat);
  if (p.material_fractions.size() != n_mat)
    invalid(file, "subsection Materials, parameter 'Material fractions'", "needs one value per material (" + std::to_string(n_mat) + ")");
  {
    double sum = 0.;
    for (double f : p.material_fractions)
      sum += f;
    if (std::abs(sum - 1.) > 1e-9)
      invalid(file, "subsection Materials, parameter 'Material fractions'", "must sum to 1, got " + std::to_string(sum));
  }
  for (unsigned k = 0; k < n_mat; ++k)
    p.materials.push_back(Material{rho, mat_mu[k]});
  p.friction_rule = rule == "geometric" ? FrictionRule::geometric : rule == "arithmetic" ? FrictionRule::arithmetic : FrictionRule::table;
  for (const std::string &entry : dealii::Utilities::split_string_list(table, ';'))
    {
      std::istringstream is(entry);
      long               a, b;
      double             m;
      std::string        rest;
      if (!(is >> a >> b >> m) || (is >> rest) || a < 0 || b < 0 || a >= long(n_mat) || b >= long(n_mat) || m < 0.)
        invalid(file, "subsection Materials, parameter 'Friction table'",
                "entry " + quote_value(entry) + " is not 'a b mu' with materials in [0, " + std::to_string(n_mat - 1) + "] and mu >= 0");
      p.friction_table.emplace_back(a, b, m);
    }

  prm.enter_subsection("Gravity");
  const std::vector<double> g = doubles(prm.get("Gravity"));
  p.gravity = Vec2(g[0], g[1]);
  prm.leave_subsection();

  prm.enter_subsection("Time stepping");
  p.time.h          = prm.get_double("Time step");
  p.time.theta      = prm.get_double("Theta");
  p.alert_diameters = prm.get_double("Alert distance");
  p.time.alert      = p.alert_diameters * p.sample.mean_diameter;
  p.time.adaptive_alert = prm.get_bool("Adaptive alert distance");
  prm.leave_subsection();
  if (!(p.time.h > 0.))
    invalid(file, "subsection Time stepping, parameter 'Time step'", "must be > 0 (s)");

  try
    {
      p.contact_solver = parse_contact_solver(prm);
    }
  catch (const InputError &e)
    {
      throw InputError(file + ": " + e.what());
    }

  prm.enter_subsection("Observables");
  p.observables.bulk_margin     = prm.get_double("Bulk margin");
  p.observables.force_threshold = prm.get_double("Force threshold");
  p.observables.voronoi         = prm.get_bool("Voronoi cells");
  p.observables.single_grain_b  = prm.get_double("Single-grain b");
  p.observables.single_grain_phi_max = prm.get_double("Single-grain phi_max");
  p.observables.mean_diameter   = p.sample.mean_diameter;
  prm.leave_subsection();

  prm.enter_subsection("Output");
  p.output_directory           = prm.get("Directory");
  p.snapshots                  = prm.get_bool("Snapshots");
  p.plots                      = prm.get_bool("Plots");
  p.progress_every             = prm.get_integer("Progress interval");
  p.checkpoint_seconds         = 60. * prm.get_double("Checkpoint interval");
  prm.leave_subsection();
  // Last: a protocol's parameters may depend on all the others.
  p.protocol = parse_protocol(prm, p);
  // Every value that shapes the run (all but subsection Output) and differs from its default:
  // a checkpoint only resumes the case that wrote it, and a parameter added later at its
  // default (which keeps the old behaviour) does not invalidate older checkpoints.
  {
    std::ostringstream all;
    prm.print_parameters(all, ParameterHandler::ShortPRM);
    p.fingerprint = canonical_fingerprint(all.str());
  }
  if (p.output_directory.empty())
    invalid(file, "subsection Output, parameter 'Directory'", "must not be empty");
  return p;
}
} // namespace softgrains
