#pragma once
// The simulation box of a sphere scene: a cuboid [lo, lo + L) whose axes are each periodic or
// bounded (by walls, walls.h). Its sides may move: the strain rate rate[k] = dL_k/dt / L_k maps
// the bodies' positions affinely (x_k <- lo_k + (x_k - lo_k) L_k'/L_k), and the velocities the
// bodies carry are their fluctuations about that affine field, so the relative velocity of two
// spheres at a contact has the affine part rate ∘ (x_j - x_i) added (the same for images).
#include <softgrains/core/types.h>

#include <array>
#include <cmath>

namespace softgrains
{
struct Domain
{
  Vec3                lo       = Vec3::Zero();
  Vec3                L        = Vec3::Ones();
  std::array<bool, 3> periodic = {{true, true, true}};
  Vec3                rate     = Vec3::Zero(); ///< dL_k/dt / L_k [1/s] of the periodic axes
  /// A 2D scene: disks in the plane z = lo_z + L_z / 2 (L_z = 1 m, the unit thickness, so that
  /// volume() is the area), z bounded. Bodies that start in the plane stay in it exactly: every
  /// normal, force and velocity has a zero z component and every torque is about z.
  bool planar = false;

  unsigned dimension() const { return planar ? 2 : 3; }

  double volume() const { return L.prod(); }
  bool   deforming() const { return rate.squaredNorm() > 0.; }
  /// x wrapped into [lo, lo + L) along the periodic axes.
  Vec3 wrap(Vec3 x) const
  {
    for (int k = 0; k < 3; ++k)
      if (periodic[k])
        {
          x[k] -= L[k] * std::floor((x[k] - lo[k]) / L[k]);
          if (x[k] >= lo[k] + L[k]) // rounding of a value just below lo
            x[k] = lo[k];
        }
    return x;
  }
  /// The shortest periodic image of a separation (at most half a side along a periodic axis).
  Vec3 minimum_image(Vec3 d) const
  {
    for (int k = 0; k < 3; ++k)
      if (periodic[k])
        d[k] -= L[k] * std::nearbyint(d[k] / L[k]);
    return d;
  }
};
} // namespace softgrains
