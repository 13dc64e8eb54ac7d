#include <softgrains/grains/material.h>

#include <algorithm>
#include <cmath>

namespace softgrains
{
MaterialTable::MaterialTable(std::vector<Material> materials, FrictionRule rule, double wall_friction)
  : materials_(std::move(materials)), n_(materials_.size()), wall_mu_(wall_friction)
{
  pair_mu_.resize(n_ * n_);
  for (unsigned a = 0; a < n_; ++a)
    for (unsigned b = 0; b < n_; ++b)
      {
        const double ma = materials_[a].friction, mb = materials_[b].friction;
        pair_mu_[a * n_ + b] = rule == FrictionRule::arithmetic ? 0.5 * (ma + mb) : std::sqrt(ma * mb);
      }
}

MaterialTable::MaterialTable(std::vector<Material> materials, FrictionRule rule, double wall_friction,
                             const std::vector<std::tuple<unsigned, unsigned, double>> &pairs)
  : MaterialTable(std::move(materials), rule, wall_friction)
{
  for (const auto &[a, b, mu] : pairs)
    set_pair(a, b, mu);
}

void MaterialTable::set_pair(unsigned a, unsigned b, double mu)
{
  pair_mu_[a * n_ + b] = mu;
  pair_mu_[b * n_ + a] = mu;
}

MaterialTable MaterialTable::with_grain_friction(double mu) const
{
  MaterialTable t = *this;
  std::fill(t.pair_mu_.begin(), t.pair_mu_.end(), mu);
  return t;
}

bool MaterialTable::any_friction() const
{
  if (wall_mu_ > 0.)
    return true;
  for (double m : pair_mu_)
    if (m > 0.)
      return true;
  return false;
}
} // namespace softgrains
