#pragma once
// Force laws of DEM contacts between spheres (and between a sphere and a wall), ASPECT-style: one
// small interface, the laws registered by name (contact_laws.cc), each declaring and parsing its
// own parameters (its own subsection of "Contact laws"), chosen per pair of materials.
//
// A law is written once for what it sees of a contact (ContactPoint: overlap, normal, relative
// velocity at the contact point, effective mass and radius), in 3D; a disk contact in a plane is
// the same contact with its z components zero, so the laws serve 2D disks as they are. Its hot
// loop over a list of sphere pairs is compiled per law (ContactLawLoop<Law>, Lethe's habit: a small
// non-template base, the per-contact work inlined).
//
// Material pair index: pair(a, b) = a * (n + 1) + b for grain materials a, b < n; index n is the
// walls' material. Invariant after a force(): |f_t| <= mu |f_n| (the Coulomb slider).
#include <softgrains/core/types.h>

#include <memory>
#include <string>
#include <vector>

namespace dealii
{
class ParameterHandler;
}

namespace softgrains
{
class MaterialTable;
class Particles;
struct Domain;
struct PairEntry;

/// Where a law's pair loop adds its forces: the bodies' force and torque arrays, and (when
/// virial is set) the contacts' sum of f_j ⊗ d_ij, with d_ij = x_j - x_i (the stress times V),
/// one sum per chunk of bodies: a pair adds to virial[chunk_of[body of i]] (the stepper sums the
/// chunks in order, so that the sum does not depend on how the pairs are split between processes).
struct PairForceTarget
{
  const Particles       *particles = nullptr;
  const Domain          *domain    = nullptr;
  double                 dt        = 0.;
  std::vector<Vec3>     *force = nullptr, *torque = nullptr;
  std::vector<Mat3>     *virial   = nullptr;
  const unsigned        *chunk_of = nullptr;
};

/// What a law sees of one contact between body i and body j (or a wall, j).
struct ContactPoint
{
  double delta = 0.;            ///< normal overlap, > 0 [m]
  Vec3   n     = Vec3::UnitX(); ///< unit normal from i to j
  double vn    = 0.;            ///< (v_j - v_i) . n at the contact point, < 0 approaching [m/s]
  Vec3   vt    = Vec3::Zero();  ///< tangential part of v_j - v_i at the contact point [m/s]
  double m_eff = 0.;            ///< m_i m_j / (m_i + m_j) (a wall: m_i) [kg]
  double R_eff = 0.;            ///< R_i R_j / (R_i + R_j) (a plane: R_i) [m]
  double dt    = 0.;            ///< time step [s]
};

/// The force on j (on i: its opposite) = fn n + ft.
struct ContactForce
{
  double fn      = 0.;
  Vec3   ft      = Vec3::Zero();
  bool   sliding = false;
};

class ContactLaw
{
public:
  virtual ~ContactLaw() = default;
  virtual std::string name() const = 0;
  /// A copy (its own pair table: a protocol may set other materials on it).
  virtual std::shared_ptr<ContactLaw> clone() const = 0;
  /// Builds the per-pair table (friction from the material table, the walls' from its wall
  /// coefficient; the law's own constants from its parameters) for materials.size() grain
  /// materials and the walls. Throws InputError naming file and parameter when the parameters do
  /// not fit the materials (e.g. a list of moduli of the wrong length).
  virtual void set_materials(const MaterialTable &materials, const std::string &file) = 0;
  /// Scales the tangential spring stiffness by f > 0 (Göncü & Luding prepare their samples with
  /// k_t / k_n = 0.01 instead of 0.2: f = 0.05). For a clone: the law's constants change.
  virtual void scale_tangential_stiffness(double f) = 0;
  /// The force of one contact; xi is the pair's tangential spring, rotated into the tangent plane
  /// by the caller, advanced and truncated here.
  virtual ContactForce force(unsigned pair, const ContactPoint &c, Vec3 &xi) const = 0;
  /// dF_n/d delta at overlap delta (for the time step's stability check) [N/m].
  virtual double normal_stiffness(unsigned pair, double delta, double R_eff) const = 0;
  /// The duration of a binary collision of two bodies of effective mass m_eff and radius R_eff,
  /// that the time step is a fraction of [s]. (Linear: pi / omega; Hertz: at the law's reference
  /// impact velocity.)
  virtual double contact_time(unsigned pair, double m_eff, double R_eff) const = 0;
  /// The stress that makes a pressure dimensionless for the pair at mean radius <r> [Pa]: linear
  /// k_n / (2 <r>) (Göncü & Luding's p = 2 <r> tr(sigma) / (3 k_n) = P / that), Hertz E*.
  virtual double stress_scale(unsigned pair, double mean_radius) const = 0;
  /// Elastic energy stored in the contact (normal and tangential springs) [J].
  virtual double elastic_energy(unsigned pair, double delta, double R_eff, const Vec3 &xi) const = 0;
  /// Adds the forces of the touching pairs of the list (its pairs' histories advanced, a pair
  /// that does not touch has its history zeroed). The loop is compiled per law (contact_loop.h).
  virtual void add_pair_forces(std::vector<PairEntry> &pairs, const PairForceTarget &target) const = 0;
  /// One line for the log: the constants of the law for the pair (e.g. k_n, e, mu).
  virtual std::string describe(unsigned pair, double m_eff, double R_eff) const = 0;
};

/// The registered laws' names ("linear spring-dashpot", "Hertz-Mindlin").
std::vector<std::string> contact_law_names();
/// Subsection "Contact laws": the default law, the per-pair choice and each law's subsection.
void declare_contact_law_parameters(dealii::ParameterHandler &prm);

/// The laws of a scene and which one acts between each pair of materials.
struct ContactLaws
{
  std::vector<std::shared_ptr<ContactLaw>> laws;  ///< the laws some pair uses
  std::vector<std::uint8_t>                of_pair; ///< law index per material pair (n + 1)^2
  unsigned                                 n_materials = 0; ///< grain materials (walls: index n)
  unsigned pair(unsigned a, unsigned b) const { return a * (n_materials + 1) + b; }
  unsigned wall_pair(unsigned a) const { return pair(a, n_materials); }
  const ContactLaw &of(unsigned a, unsigned b) const { return *laws[of_pair[pair(a, b)]]; }
  /// The same laws with the friction of another material table and the tangential springs scaled by
  /// kt_factor (e.g. a preparation with soft tangential springs or without friction).
  ContactLaws with_materials(const MaterialTable &materials, const std::string &file, double kt_factor = 1.) const;
};

/// Parses subsection "Contact laws" for n_materials grain materials into the laws each pair
/// uses, with their tables set for the material table. Throws InputError naming file and
/// parameter.
ContactLaws parse_contact_laws(dealii::ParameterHandler &prm, const MaterialTable &materials, const std::string &file);
} // namespace softgrains
