#pragma once
// Samples of disks: radii with a size dispersion, and a geometric deposition that places them
// dense but not touching, deterministic for a seed.
#include <softgrains/core/types.h>

#include <string>
#include <vector>

namespace softgrains
{
enum class SizeDistribution
{
  uniform,   ///< d uniform in [d_mean (1 - s), d_mean (1 + s)]
  bidisperse ///< 50:50 (by number) of two diameters with ratio d_large/d_small; mean d_mean
};

struct SampleSpec
{
  unsigned         n_grains     = 100;
  double           mean_diameter = 1e-3;
  SizeDistribution distribution = SizeDistribution::uniform;
  double           dispersion   = 0.1; ///< s of the uniform distribution, in [0, 1)
  double           diameter_ratio = 1.4;
  double           aspect_ratio = 1.;    ///< box height / width expected after deposition
  double           deposition_gap = 0.02; ///< radii inflated by (1 + gap) while depositing
  unsigned         seed = 1;
};

struct DiskSample
{
  std::vector<Vec2>   centres;
  std::vector<double> radii;
  double              width = 0., height = 0.; ///< the box [0, width] x [0, height]
  /// Initial (v_x, v_y, omega) of each grain [m/s, rad/s]; empty: all at rest.
  std::vector<Vec3> velocities;
  /// Material of each grain (from 0); empty: assigned by the number fractions.
  std::vector<unsigned> materials;
};

/// Radii for the spec, in a random order (deterministic for the seed).
std::vector<double> sample_radii(const SampleSpec &spec);

/// Geometric deposition (Visscher & Bolsterli 1972 style, as in Cantor's ref. [39]): each disk
/// falls vertically at a random abscissa, then rolls over the disks it meets down to a position
/// cradled by two supports (or a wall, or the floor). Disks are deposited with radii inflated
/// by (1 + gap), so in the result no two disks touch and none touches a wall.
/// The box width gives about spec.aspect_ratio at a packing fraction of 0.8.
DiskSample deposit(const SampleSpec &spec);

/// Reads one grain per line ('#' comments) from a file: "x y radius" [m], optionally followed by
/// "vx vy omega" [m/s, rad/s] and then "material" (an index from 0); lines without them are at
/// rest (material: by the fractions), but either every line gives a material or none does.
/// With width and height > 0 every disk must lie inside the box [0, width] x [0, height].
/// Throws InputError naming the file and line for unreadable lines, non-positive radii, disks
/// outside the box or overlapping each other.
DiskSample read_sample(const std::string &file, double width, double height);
} // namespace softgrains
