#pragma once
// Sphere samples: radii drawn from a size distribution and the spheres placed at random, not
// overlapping (random sequential addition, largest first, with a cell grid), in a cuboid or a
// cylinder: the "random granular gas" of Göncü & Luding (seed 002, Sec. 2) and the generation
// region of a pouring (seed 003). Deterministic for a given seed.
#include <softgrains/dem/particles.h>

#include <array>
#include <vector>

namespace softgrains
{
struct SphereSizes
{
  enum class Kind
  {
    uniform,    ///< radii uniform in [r_min, r_max], r_max / r_min = w, mean <r> (Göncü & Luding)
    by_material ///< every sphere of material k has radius <r> ratio_k (seed 003: d_B = alpha d_A)
  };
  Kind                kind   = Kind::uniform;
  double              mean_radius = 1e-3; ///< <r> [m]
  double              w      = 1.5;       ///< r_max / r_min (uniform)
  std::vector<double> ratio  = {1.};      ///< per material (by_material)
};

struct SphereSample
{
  std::vector<Vec3>     centres;
  std::vector<double>   radii;
  std::vector<unsigned> material;
};

/// Sum of 4/3 pi r^3.
double sphere_volume(const std::vector<double> &radii);
/// Sum of pi r^2 (disks of unit thickness: their volume).
double disk_area(const std::vector<double> &radii);

/// Radii for n spheres with the given materials (uniform: the material does not matter).
std::vector<double> sphere_radii(const SphereSizes &sizes, const std::vector<unsigned> &material, unsigned seed);

/// Materials of n spheres by number fractions (the counts rounded, shuffled by the seed).
std::vector<unsigned> assign_materials(unsigned n, const std::vector<double> &fractions, unsigned seed);

/// Places spheres of the given radii in the region, not overlapping each other (and inside the
/// region's faces where they are not periodic: `periodic` per axis of the cuboid [lo, lo + L];
/// a cylinder of radius `cylinder_radius` > 0 about the z axis through the cuboid's centre
/// further bounds x, y). Throws NumericalError when a sphere finds no place in 10^5 tries (the
/// gas is too dense for random addition: lower the volume fraction).
/// Bodies placed at random: centres and orientations.
struct BodySample
{
  std::vector<Vec3> centres;
  std::vector<Quat> orientations; ///< identity for a sphere at its body's centre
};

/// Random sequential addition of bodies made of spheres (offsets from the body's centre in its
/// frame, at their final size): each at a random position and, unless it is one sphere at its
/// centre, a random orientation (uniform on SO(3)), kept when none of its spheres overlaps a
/// sphere placed before; largest bounding sphere first; the bounding sphere inside the region's
/// faces and cylinder as for place_spheres. A clump's bumps may interlock with a neighbour's in
/// the gas: the test is sphere by sphere, not by bounding spheres, so a gas of rods can be as
/// dense as 0.2. Throws NumericalError as place_spheres. planar: the centres in the plane
/// z = lo_z + L_z / 2 (disks of a 2D scene; single spheres only), placed in x and y.
BodySample place_bodies(const std::vector<std::vector<SphereSpec>> &bodies, const Vec3 &lo, const Vec3 &L,
                        const std::array<bool, 3> &periodic, double cylinder_radius, unsigned seed, bool planar = false);

SphereSample place_spheres(const std::vector<double> &radii, const std::vector<unsigned> &material, const Vec3 &lo,
                           const Vec3 &L, const std::array<bool, 3> &periodic, double cylinder_radius, unsigned seed,
                           bool planar = false);
} // namespace softgrains
