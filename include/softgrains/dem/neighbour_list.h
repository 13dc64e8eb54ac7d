#pragma once
// The candidate sphere pairs of a DEM step: a Verlet list (every pair of spheres of different
// bodies whose surfaces are closer than the skin at the build), found with a cell grid, with the
// periodic image of each pair fixed at the build and each pair's contact history (the tangential
// spring of the laws) carried over from one build to the next.
//
// Invariants: within a law's list the pairs are ordered by (i, j) with i < j; a pair not in a
// list has no contact for as long as needs_rebuild() is false; the history of a pair that was in
// the previous build is kept, a new pair's is zero.
#include <softgrains/dem/domain.h>
#include <softgrains/dem/particles.h>

#include <cstdint>
#include <vector>

namespace softgrains
{
class BinaryOut;
class BinaryIn;

/// One candidate pair. d = x_j + shift ∘ L - x_i is the separation of the image of j seen by i.
struct PairEntry
{
  std::uint32_t i = 0, j = 0;
  std::int8_t   shift[3] = {0, 0, 0};
  std::uint8_t  sliding  = 0;        ///< set by the law: |f_t| reached mu f_n at the last step
  Vec3          xi       = Vec3::Zero(); ///< tangential spring (history), m
};

/// The pair's separation x_j + shift ∘ L - x_i with the box's current sides.
inline Vec3 separation(const Particles &p, const Domain &d, const PairEntry &e)
{
  Vec3 x = p.sphere_x[e.j] - p.sphere_x[e.i];
  for (int k = 0; k < 3; ++k)
    x[k] += e.shift[k] * d.L[k];
  return x;
}

class NeighbourList
{
public:
  /// skin: extra distance over the touching distance R_i + R_j [m], > 0. law_of_pair[a * n + b]:
  /// the law (its index) of the materials a, b of the pair's spheres, n = n_materials.
  void build(const Particles &p, const Domain &d, double skin, const std::vector<std::uint8_t> &law_of_pair,
             unsigned n_materials, unsigned n_laws);
  /// Whether a pair not in the lists may touch now: twice the largest displacement of a sphere
  /// since the build (measured in the box's current affine frame) plus the box strain since the
  /// build times the list's range exceeds the skin.
  bool needs_rebuild(const Particles &p, const Domain &d) const;

  std::vector<std::vector<PairEntry>> by_law; ///< the pairs of each law
  unsigned long builds() const { return builds_; }
  std::size_t   n_pairs() const;
  /// Checkpoints: the pairs with their images and histories, and what needs_rebuild() compares
  /// with (the positions and box at the build), so that a resumed run rebuilds when the
  /// uninterrupted one does.
  void save_state(BinaryOut &out) const;
  void load_state(BinaryIn &in);

private:
  double            skin_ = 0., range_ = 0.;
  std::vector<Vec3> x_at_build_;
  Vec3              L_at_build_ = Vec3::Ones();
  unsigned long     builds_ = 0;
  // Scratch reused from build to build.
  std::vector<int>      cell_of_, cell_start_, sorted_;
  std::vector<Vec3>     wrapped_;
};
} // namespace softgrains
