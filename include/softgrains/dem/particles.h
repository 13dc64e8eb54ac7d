#pragma once
// Rigid bodies in 3D made of spheres: a plain sphere is a body of one sphere at its centre, a clump
// (a bumpy sphere, seed 000) a body of several overlapping spheres fixed in its frame. Bodies know
// nothing of the stepper that moves them or of the laws between their spheres (Siconos layering).
//
// Invariants: the spheres of body b are [first_sphere[b], first_sphere[b] + n_spheres[b]);
// sphere_x[s] = x[b] + q[b] * offset[s] after update_sphere_positions(); q[b] is a unit quaternion;
// inertia[b] > 0 holds the principal moments in the body frame (an isotropic I for a sphere).
#include <softgrains/core/types.h>

#include <Eigen/Geometry>

#include <cstdint>
#include <vector>

namespace softgrains
{
using Quat = Eigen::Quaterniond;

struct SphereSpec
{
  Vec3   offset = Vec3::Zero(); ///< centre in the body frame, relative to the body's centre of mass [m]
  double radius = 0.;           ///< [m], > 0
};

class Particles
{
public:
  /// A solid sphere of density rho: m = 4/3 pi rho R^3, I = 2/5 m R^2. Returns its body index.
  unsigned add_sphere(const Vec3 &x, double radius, double density, unsigned material);
  /// A disk of a planar (2D) scene, per unit thickness: m = pi rho R^2, I = m R^2 / 2 about its
  /// axis (z; the stepper's isotropic moment: a disk in the plane only turns about z), volume
  /// pi R^2 (an area times the unit thickness). Returns its body index.
  unsigned add_disk(const Vec3 &x, double radius, double density, unsigned material);
  /// A rigid clump: the spheres (offsets from the centre of mass, in the body frame whose axes
  /// are the principal axes), its mass, principal moments and volume (clump.h computes them from
  /// the union of the spheres), placed at x with orientation q.
  unsigned add_clump(const Vec3 &x, const Quat &q, const std::vector<SphereSpec> &spheres, double mass,
                     const Vec3 &principal_inertia, double volume, unsigned material);

  unsigned n_bodies() const { return static_cast<unsigned>(x.size()); }
  unsigned n_spheres() const { return static_cast<unsigned>(radius.size()); }
  /// True when every body is a single sphere at its centre (isotropic inertia, no sphere offsets):
  /// the stepper then skips the clump kinematics.
  bool all_single_spheres() const { return clumps_ == 0; }

  /// sphere_x from the bodies' positions and orientations.
  void update_sphere_positions();

  /// Sum over the bodies of m v, of x × m v + I_world omega (about the origin), and of
  /// 1/2 m v^2 + 1/2 omega . I_world omega.
  Vec3   linear_momentum() const;
  Vec3   angular_momentum() const;
  double kinetic_energy() const;
  /// The body-frame -> world inertia tensor of body b: R diag(I) R^T.
  Mat3 world_inertia(unsigned b) const;
  /// Sum of the bodies' volumes (a clump's: of the union of its spheres).
  double solid_volume() const;

  // Bodies.
  std::vector<Vec3>     x, v, omega;            ///< centre of mass, its velocity, angular velocity (world)
  std::vector<Quat>     q;                      ///< body -> world rotation
  std::vector<double>   mass, inv_mass;
  std::vector<Vec3>     inertia;                ///< principal moments, body frame
  std::vector<unsigned> first_sphere, sphere_count;
  std::vector<double>   body_volume;            ///< the solid's volume (a clump: of the union)

  // Spheres.
  std::vector<Vec3>     sphere_x;               ///< world centre
  std::vector<Vec3>     offset;                 ///< body frame
  std::vector<double>   radius;
  std::vector<unsigned> body;
  std::vector<std::uint16_t> material;

private:
  unsigned clumps_ = 0;
};
} // namespace softgrains
