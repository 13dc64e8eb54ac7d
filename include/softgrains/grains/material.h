#pragma once
// Materials and the friction coefficient of each pair of materials.
#include <softgrains/core/types.h>
#include <tuple>
#include <vector>

namespace softgrains
{
struct Material
{
  double density  = 1000.; ///< kg/m^3 (2D: mass per unit area per metre of thickness)
  double friction = 0.;    ///< this material's own coefficient, used by the mixing rules
};

enum class FrictionRule
{
  geometric,  ///< mu_AB = sqrt(mu_A mu_B) (seed 003, Eq. 5 at x = 1/2)
  arithmetic, ///< mu_AB = (mu_A + mu_B)/2
  table       ///< mu_AB read from an explicit table (unlisted pairs fall back to geometric)
};

/// Friction per pair of grain materials, plus the grain–wall coefficient.
/// Invariant: mu(a,b) == mu(b,a) >= 0.
class MaterialTable
{
public:
  MaterialTable() = default;
  MaterialTable(std::vector<Material> materials, FrictionRule rule, double wall_friction);
  /// The same with explicit pair coefficients (a, b, mu) over the rule's (Materials/Friction table).
  MaterialTable(std::vector<Material> materials, FrictionRule rule, double wall_friction,
                const std::vector<std::tuple<unsigned, unsigned, double>> &pairs);

  /// Overrides one pair (only meaningful with FrictionRule::table, but allowed always).
  void set_pair(unsigned a, unsigned b, double mu);

  double mu(unsigned a, unsigned b) const { return pair_mu_[a * n_ + b]; }
  double wall_mu() const { return wall_mu_; }
  const Material &operator[](unsigned i) const { return materials_[i]; }
  unsigned size() const { return n_; }
  /// A copy in which every grain pair has the coefficient mu (the walls keep theirs): a sample
  /// prepared frictionless and sheared with friction (Driver = biaxial, 'Preparation friction').
  MaterialTable with_grain_friction(double mu) const;
  /// True if any grain pair or the walls carry friction: the scene then needs tangential work.
  bool any_friction() const;

private:
  std::vector<Material> materials_;
  std::vector<double>   pair_mu_;
  unsigned              n_       = 0;
  double                wall_mu_ = 0.;
};
} // namespace softgrains
