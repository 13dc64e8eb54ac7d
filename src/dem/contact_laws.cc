// The contact laws of DEM scenes, their parameters and their registry.
#include <softgrains/dem/hertz_mindlin.h>
#include <softgrains/dem/linear_spring_dashpot.h>
#include <softgrains/grains/material.h>
#include <softgrains/io/parameter_helpers.h>

#include <deal.II/base/parameter_handler.h>

#include <cmath>
#include <cstdio>
#include <sstream>

namespace softgrains
{
using dealii::ParameterHandler;
namespace Patterns = dealii::Patterns;

namespace
{
/// Friction per pair index (n + 1)^2: the grain pairs from the table, the walls' from its wall
/// coefficient.
std::vector<double> pair_friction(const MaterialTable &m)
{
  const unsigned      n = m.size();
  std::vector<double> mu((n + 1) * (n + 1), m.wall_mu());
  for (unsigned a = 0; a < n; ++a)
    for (unsigned b = 0; b < n; ++b)
      mu[a * (n + 1) + b] = m.mu(a, b);
  return mu;
}

std::string fmt(const char *f, double a, double b = 0., double c = 0., double d = 0.)
{
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c, d);
  return buf;
}
} // namespace

// ---------------------------------------------------------------- linear spring-dashpot

void LinearSpringDashpot::declare_parameters(ParameterHandler &prm)
{
  prm.enter_subsection("Linear spring-dashpot");
  prm.declare_entry("Normal stiffness", "1e5", Patterns::Double(0.), "k_n [N/m], > 0 (Göncü & Luding, Table 1: 1e5 in their units).");
  prm.declare_entry("Tangential stiffness ratio", "0.2", Patterns::Double(0.),
                    "k_t / k_n [-] (Göncü & Luding: 1/5; 0.01 for their soft-spring preparation).");
  prm.declare_entry("Damping", "absolute", Patterns::Selection("absolute|effective mass"),
                    "absolute: the damping coefficients are in kg/s (f = -gamma v; Göncü & Luding); effective mass: "
                    "per unit effective mass, in 1/s (f = -m_eff gamma v; LAMMPS gran/hooke/history).");
  prm.declare_entry("Normal damping", "0", Patterns::Double(0.),
                    "gamma_n, >= 0 [kg/s or 1/s, see Damping]: the restitution coefficient e_n = exp(-eta t_c) with "
                    "eta = gamma_n / (2 m_eff) is in the log.");
  prm.declare_entry("Tangential damping", "0", Patterns::Double(0.), "gamma_t, >= 0 [kg/s or 1/s, see Damping].");
  prm.leave_subsection();
}

std::shared_ptr<ContactLaw> LinearSpringDashpot::parse_parameters(ParameterHandler &prm, const std::string &file)
{
  prm.enter_subsection("Linear spring-dashpot");
  Constants c;
  c.kn       = prm.get_double("Normal stiffness");
  c.kt_ratio = prm.get_double("Tangential stiffness ratio");
  c.per_mass = prm.get("Damping") == "effective mass";
  c.gamma_n  = prm.get_double("Normal damping");
  c.gamma_t  = prm.get_double("Tangential damping");
  prm.leave_subsection();
  const std::string where = "subsection Contact laws, subsection Linear spring-dashpot, parameter ";
  if (!(c.kn > 0.))
    invalid(file, where + "'Normal stiffness'", "must be > 0 (N/m)");
  if (!(c.kt_ratio > 0.))
    invalid(file, where + "'Tangential stiffness ratio'", "must be > 0 (a frictional pair needs a tangential spring)");
  return std::make_shared<LinearSpringDashpot>(c);
}

void LinearSpringDashpot::set_materials(const MaterialTable &m, const std::string &)
{
  mu_                = pair_friction(m);
  n_pair_materials_  = m.size() + 1;
}

double LinearSpringDashpot::contact_time(unsigned, double m_eff, double) const
{
  const double eta = (k_.per_mass ? k_.gamma_n * m_eff : k_.gamma_n) / (2. * m_eff);
  const double w2  = k_.kn / m_eff - eta * eta;
  // Overdamped: no rebound; the time scale is then the spring's 1/omega_0.
  return w2 > 0. ? M_PI / std::sqrt(w2) : 1. / std::sqrt(k_.kn / m_eff);
}

double LinearSpringDashpot::elastic_energy(unsigned pair, double delta, double, const Vec3 &xi) const
{
  return 0.5 * k_.kn * delta * delta + (mu_[pair] > 0. ? 0.5 * k_.kn * k_.kt_ratio * xi.squaredNorm() : 0.);
}

std::string LinearSpringDashpot::describe(unsigned pair, double m_eff, double) const
{
  const double eta = (k_.per_mass ? k_.gamma_n * m_eff : k_.gamma_n) / (2. * m_eff);
  const double tc  = contact_time(pair, m_eff, 0.);
  return fmt("linear spring-dashpot k_n = %g N/m, k_t = %g N/m, t_c = %g s, e_n = %g", k_.kn, k_.kn * k_.kt_ratio, tc,
             std::exp(-eta * tc)) +
         fmt(", mu = %g", mu_[pair]);
}

// ---------------------------------------------------------------- Hertz-Mindlin

double HertzMindlin::tsuji_alpha(double e)
{
  // Tsuji, Tanaka & Ishida (1992), Powder Technol. 71, 239: the polynomial fit of alpha(e), as
  // LAMMPS' damping tsuji uses it.
  return 1.2728 - 4.2783 * e + 11.087 * e * e - 22.348 * std::pow(e, 3) + 27.467 * std::pow(e, 4) -
         18.022 * std::pow(e, 5) + 4.8218 * std::pow(e, 6);
}

double HertzMindlin::restitution_of(double alpha)
{
  // y'' = -y^1.5 - alpha y^0.25 y', y(0) = 0, y'(0) = 1, until y returns to 0; e = -y'(end).
  auto   acc = [alpha](double y, double v) { return y > 0. ? -y * std::sqrt(y) - alpha * std::sqrt(std::sqrt(y)) * v : 0.; };
  double y = 0., v = 1.;
  const double h = 2e-4;
  for (int k = 0; k < 1000000; ++k)
    {
      const double k1y = v, k1v = acc(y, v);
      const double k2y = v + 0.5 * h * k1v, k2v = acc(y + 0.5 * h * k1y, v + 0.5 * h * k1v);
      const double k3y = v + 0.5 * h * k2v, k3v = acc(y + 0.5 * h * k2y, v + 0.5 * h * k2v);
      const double k4y = v + h * k3v, k4v = acc(y + h * k3y, v + h * k3v);
      const double yn = y + h / 6. * (k1y + 2. * k2y + 2. * k3y + k4y);
      const double vn = v + h / 6. * (k1v + 2. * k2v + 2. * k3v + k4v);
      if (yn <= 0. && k > 0)
        {
          // Linear interpolation of v at y = 0 within the step.
          const double s = y / (y - yn);
          return -(v + s * (vn - v));
        }
      y = yn;
      v = vn;
    }
  return 0.; // overdamped: it never comes back out
}

double HertzMindlin::restitution_alpha(double e)
{
  if (e >= 1.)
    return 0.;
  double lo = 0., hi = 1.;
  while (restitution_of(hi) > e && hi < 1e3)
    hi *= 2.;
  for (int it = 0; it < 40 && hi - lo > 1e-7 * hi; ++it)
    {
      const double mid = 0.5 * (lo + hi);
      (restitution_of(mid) > e ? lo : hi) = mid;
    }
  return 0.5 * (lo + hi);
}

void HertzMindlin::declare_parameters(ParameterHandler &prm)
{
  prm.enter_subsection("Hertz-Mindlin");
  prm.declare_entry("Young modulus", "1e7", Patterns::List(Patterns::Double(0.)),
                    "E of each grain material [Pa], > 0: one value for all, or one per material.");
  prm.declare_entry("Poisson ratio", "0.3", Patterns::List(Patterns::Double(-0.99, 0.5)),
                    "nu of each grain material [-]: one value for all, or one per material.");
  prm.declare_entry("Wall Young modulus", "0", Patterns::Double(0.), "E of the walls [Pa]; 0: rigid walls.");
  prm.declare_entry("Wall Poisson ratio", "0.3", Patterns::Double(-0.99, 0.5), "nu of the walls [-].");
  prm.declare_entry("Restitution coefficient", "0.5", Patterns::Double(0., 1.),
                    "Normal restitution e, 0 < e <= 1: the damping eta_n = alpha(e) sqrt(m_eff k) with Tsuji's alpha.");
  prm.declare_entry("Restitution damping", "exact", Patterns::Selection("exact|tsuji"),
                    "exact: alpha solved so that a collision has the restitution coefficient; tsuji: Tsuji's "
                    "polynomial fit alpha(e), as LAMMPS' damping tsuji (gives e = 0.853 for 0.8, 0.616 for 0.5).");
  prm.declare_entry("Tangential damping ratio", "1", Patterns::Double(0.), "eta_t / eta_n [-] (LAMMPS' x_gamma_t).");
  prm.declare_entry("Reference impact velocity", "1", Patterns::Double(0.),
                    "Impact velocity [m/s] of the binary collision whose duration sets the automatic time step, > 0.");
  prm.leave_subsection();
}

std::shared_ptr<ContactLaw> HertzMindlin::parse_parameters(ParameterHandler &prm, const std::string &file)
{
  prm.enter_subsection("Hertz-Mindlin");
  Constants c;
  c.young                    = doubles(prm.get("Young modulus"));
  c.poisson                  = doubles(prm.get("Poisson ratio"));
  c.wall_young               = prm.get_double("Wall Young modulus");
  c.wall_poisson             = prm.get_double("Wall Poisson ratio");
  c.restitution              = prm.get_double("Restitution coefficient");
  c.tsuji                    = prm.get("Restitution damping") == "tsuji";
  c.tangential_damping_ratio = prm.get_double("Tangential damping ratio");
  c.reference_velocity       = prm.get_double("Reference impact velocity");
  prm.leave_subsection();
  const std::string where = "subsection Contact laws, subsection Hertz-Mindlin, parameter ";
  for (double E : c.young)
    if (!(E > 0.))
      invalid(file, where + "'Young modulus'", "every value must be > 0 (Pa)");
  if (c.young.empty())
    invalid(file, where + "'Young modulus'", "needs a value");
  if (c.poisson.empty())
    invalid(file, where + "'Poisson ratio'", "needs a value");
  if (!(c.restitution > 0.))
    invalid(file, where + "'Restitution coefficient'", "must be in (0, 1]");
  if (!(c.reference_velocity > 0.))
    invalid(file, where + "'Reference impact velocity'", "must be > 0 (m/s)");
  return std::make_shared<HertzMindlin>(c);
}

void HertzMindlin::set_materials(const MaterialTable &m, const std::string &file)
{
  const unsigned n     = m.size();
  const std::string w  = "subsection Contact laws, subsection Hertz-Mindlin, parameter ";
  if (k_.young.size() != 1 && k_.young.size() != n)
    invalid(file, w + "'Young modulus'", "needs one value or one per material (" + std::to_string(n) + ")");
  if (k_.poisson.size() != 1 && k_.poisson.size() != n)
    invalid(file, w + "'Poisson ratio'", "needs one value or one per material (" + std::to_string(n) + ")");
  alpha_ = k_.tsuji ? tsuji_alpha(k_.restitution) : restitution_alpha(k_.restitution);
  n_pair_materials_ = n + 1;
  const std::vector<double> mu = pair_friction(m);
  // Per material (the walls last): 1/E compliance (1 - nu^2)/E and shear compliance (2 - nu)/G.
  std::vector<double> cE(n + 1), cG(n + 1);
  for (unsigned a = 0; a <= n; ++a)
    {
      const bool   wall = a == n;
      const double E    = wall ? k_.wall_young : k_.young[k_.young.size() == 1 ? 0 : a];
      const double nu   = wall ? k_.wall_poisson : k_.poisson[k_.poisson.size() == 1 ? 0 : a];
      if (wall && E == 0.)
        cE[a] = cG[a] = 0.; // rigid
      else
        {
          const double G = E / (2. * (1. + nu));
          cE[a]          = (1. - nu * nu) / E;
          cG[a]          = (2. - nu) / G;
        }
    }
  pair_.assign((n + 1) * (n + 1), {});
  for (unsigned a = 0; a <= n; ++a)
    for (unsigned b = 0; b <= n; ++b)
      {
        PairConstants &k = pair_[a * (n + 1) + b];
        k.E              = 1. / (cE[a] + cE[b]);
        k.G              = 1. / (cG[a] + cG[b]);
        k.mu             = mu[a * (n + 1) + b];
      }
}

double HertzMindlin::normal_stiffness(unsigned pair, double delta, double R_eff) const
{
  return 2. * pair_[pair].E * std::sqrt(R_eff * delta); // d/d delta of 4/3 E* sqrt(R*) delta^1.5
}

double HertzMindlin::contact_time(unsigned pair, double m_eff, double R_eff) const
{
  const double E = pair_[pair].E;
  return 2.868 * std::pow(m_eff * m_eff / (R_eff * E * E * k_.reference_velocity), 0.2);
}

double HertzMindlin::elastic_energy(unsigned pair, double delta, double R_eff, const Vec3 &xi) const
{
  const PairConstants &k = pair_[pair];
  const double         a = std::sqrt(R_eff * delta);
  return 8. / 15. * k.E * a * delta * delta + (k.mu > 0. ? 0.5 * 8. * kt_scale_ * k.G * a * xi.squaredNorm() : 0.);
}

std::string HertzMindlin::describe(unsigned pair, double m_eff, double R_eff) const
{
  const PairConstants &k = pair_[pair];
  return fmt("Hertz-Mindlin E* = %g Pa, G* = %g Pa, e = %g (alpha %g)", k.E, k.G, k_.restitution, alpha_) +
         fmt(", t_c(v_ref) = %g s, mu = %g", contact_time(pair, m_eff, R_eff), k.mu);
}

// ---------------------------------------------------------------- registry

namespace
{
/// A law's name, its subsection's declaration and its parser. Adding a law is one line here.
struct LawEntry
{
  const char *name;
  void (*declare)(ParameterHandler &);
  std::shared_ptr<ContactLaw> (*parse)(ParameterHandler &, const std::string &);
};
const LawEntry law_entries[] = {
  {"linear spring-dashpot", &LinearSpringDashpot::declare_parameters, &LinearSpringDashpot::parse_parameters},
  {"Hertz-Mindlin", &HertzMindlin::declare_parameters, &HertzMindlin::parse_parameters},
};

std::string law_pattern()
{
  std::string s;
  for (const LawEntry &e : law_entries)
    s += (s.empty() ? "" : "|") + std::string(e.name);
  return s;
}
} // namespace

std::vector<std::string> contact_law_names()
{
  std::vector<std::string> v;
  for (const LawEntry &e : law_entries)
    v.emplace_back(e.name);
  return v;
}

void declare_contact_law_parameters(ParameterHandler &prm)
{
  prm.enter_subsection("Contact laws");
  prm.declare_entry("Law", law_entries[0].name, Patterns::Selection(law_pattern()),
                    "The force law of every pair of materials (sphere scenes) that 'Pair laws' does not name.");
  prm.declare_entry("Pair laws", "", Patterns::Anything(),
                    "Laws of particular pairs of materials: 'a b: law; ...' with material indices from 0, or 'wall' for "
                    "the walls (e.g. '0 1: Hertz-Mindlin; 0 wall: linear spring-dashpot'). Empty: 'Law' for all.");
  for (const LawEntry &e : law_entries)
    e.declare(prm);
  prm.leave_subsection();
}

ContactLaws ContactLaws::with_materials(const MaterialTable &materials, const std::string &file, double kt_factor) const
{
  ContactLaws c = *this;
  for (auto &law : c.laws)
    {
      law = law->clone();
      law->set_materials(materials, file);
      law->scale_tangential_stiffness(kt_factor);
    }
  return c;
}

ContactLaws parse_contact_laws(ParameterHandler &prm, const MaterialTable &materials, const std::string &file)
{
  prm.enter_subsection("Contact laws");
  const std::string def   = prm.get("Law");
  const std::string pairs = prm.get("Pair laws");
  std::vector<std::shared_ptr<ContactLaw>> all;
  for (const LawEntry &e : law_entries)
    all.push_back(e.parse(prm, file));
  prm.leave_subsection();

  const unsigned n = materials.size();
  auto law_index = [&](const std::string &name) -> int {
    for (unsigned k = 0; k < std::size(law_entries); ++k)
      if (name == law_entries[k].name)
        return static_cast<int>(k);
    return -1;
  };
  std::vector<int> chosen((n + 1) * (n + 1), law_index(def));
  const std::string where = "subsection Contact laws, parameter 'Pair laws'";
  std::stringstream list(pairs);
  std::string       item;
  while (std::getline(list, item, ';'))
    {
      if (item.find_first_not_of(" \t") == std::string::npos)
        continue;
      const auto colon = item.find(':');
      if (colon == std::string::npos)
        invalid(file, where, "'" + item + "' is not 'a b: law'");
      std::stringstream ab(item.substr(0, colon));
      std::string       sa, sb, extra;
      ab >> sa >> sb;
      if (sa.empty() || sb.empty() || (ab >> extra))
        invalid(file, where, "'" + item + "' does not name two materials before ':'");
      auto material = [&](const std::string &s) -> unsigned {
        if (s == "wall")
          return n;
        char        *end = nullptr;
        const long   v   = std::strtol(s.c_str(), &end, 10);
        if (*end != '\0' || v < 0 || v >= static_cast<long>(n))
          invalid(file, where, "'" + s + "' is not a material index in [0, " + std::to_string(n - 1) + "] or 'wall'");
        return static_cast<unsigned>(v);
      };
      const unsigned a = material(sa), b = material(sb);
      std::string    name = item.substr(colon + 1);
      name.erase(0, name.find_first_not_of(" \t"));
      name.erase(name.find_last_not_of(" \t") + 1);
      const int k = law_index(name);
      if (k < 0)
        invalid(file, where, "unknown law '" + name + "'; valid: " + law_pattern());
      if (a == n && b == n)
        invalid(file, where, "a pair needs at least one grain material");
      chosen[a * (n + 1) + b] = chosen[b * (n + 1) + a] = k;
    }

  ContactLaws out;
  out.n_materials = n;
  out.of_pair.assign(chosen.size(), 0);
  std::vector<int> slot(all.size(), -1);
  for (std::size_t q = 0; q < chosen.size(); ++q)
    {
      const int k = chosen[q];
      if (slot[k] < 0)
        {
          slot[k] = static_cast<int>(out.laws.size());
          all[k]->set_materials(materials, file);
          out.laws.push_back(all[k]);
        }
      out.of_pair[q] = static_cast<std::uint8_t>(slot[k]);
    }
  return out;
}
} // namespace softgrains
