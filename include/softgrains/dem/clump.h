#pragma once
// Rigid clumps of overlapping spheres (seed 000's rough "bumpy" grains): the mass properties of
// the union of the spheres, and the bumpy-sphere shape. The union's volume, centre of mass and
// inertia tensor come from a midpoint rule on a grid over its bounding box (a point counts once
// however many spheres hold it); the spheres are then expressed in the principal frame about the
// centre of mass, which is the body frame Particles::add_clump expects.
#include <softgrains/dem/particles.h>

#include <vector>

namespace softgrains
{
struct ClumpShape
{
  std::vector<SphereSpec> spheres; ///< offsets in the principal frame, from the centre of mass
  double                  volume = 0.;            ///< of the union [m^3]
  Vec3                    inertia = Vec3::Zero(); ///< principal moments per unit density [m^5], ascending
  Vec3                    centre  = Vec3::Zero(); ///< centre of mass in the input frame
  Mat3                    axes    = Mat3::Identity(); ///< principal axes (columns) in the input frame, det +1
  double                  bounding_radius = 0.;   ///< max |offset| + radius
};

/// The union of the spheres (offsets in any frame) on a grid of `resolution` cells along the
/// longest side of its bounding box (relative error of the volume about 1 / resolution^2 for
/// smooth parts; tests/test_dem_clumps.cc measures it).
ClumpShape clump_shape(const std::vector<SphereSpec> &spheres, unsigned resolution = 128);

/// A bumpy sphere: a core of radius R and `bumps` spheres of radius roughness R whose centres lie
/// on the core's surface, spread evenly (Fibonacci lattice). roughness > 0.
std::vector<SphereSpec> bumpy_sphere(double R, unsigned bumps, double roughness);

/// Adds the clump of `shape` with density rho at x, orientation q. Returns its body index.
unsigned add_clump(Particles &p, const ClumpShape &shape, double rho, const Vec3 &x, const Quat &q, unsigned material);
} // namespace softgrains
