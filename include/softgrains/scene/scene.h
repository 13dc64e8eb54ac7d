#pragma once
// The scene: grains, walls, materials and the effects they switch on.
#include <softgrains/core/types.h>
#include <softgrains/grains/deformable_grain.h>
#include <softgrains/grains/material.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace softgrains
{
/// A rigid disk grain. The global id survives any reordering or MPI partitioning.
struct Grain
{
  std::uint64_t id       = 0;
  double        radius   = 0.;
  unsigned      material = 0;
};

enum class WallMode
{
  fixed,    ///< never moves
  velocity, ///< moves along its normal at a prescribed speed
  force     ///< has a mass and moves along its normal under an applied force
};

/// A rigid line or segment. It can only translate along its own normal. A line (infinite
/// half_length) is one-sided: its normal points into the domain and a grain's gap is its signed
/// distance along it. A segment, centred at the wall body's point and spanning half_length either
/// way along the tangent t = (-n_y, n_x), is two-sided: a grain touches it at the segment's point
/// closest to its centre (a face or an end) along the line joining the two.
struct Wall
{
  std::string name;
  Vec2        normal = Vec2(0., 1.);
  double      half_length = HUGE_VAL; ///< m; HUGE_VAL: an infinite line
  WallMode    mode   = WallMode::fixed;
  double      mass   = 0.; ///< kg per metre of thickness, force mode only
  double      speed  = 0.; ///< m/s along +normal, velocity mode only
  double      force  = 0.; ///< N per metre along +normal (pushing into the domain), force mode only
  double      friction = -1.; ///< grain-wall mu; < 0: the material table's wall friction

  bool is_segment() const { return std::isfinite(half_length); }
  Vec2 tangent() const { return Vec2(-normal.y(), normal.x()); }
};

/// Which effects a scene calls for; the step loop runs only these (DESIGN.md "Scenes call for
/// effects").
struct Effects
{
  bool friction   = false; ///< some pair or the walls have mu > 0: tangential work is done
  bool gravity    = false; ///< a non-zero gravity vector
  bool deformable = false; ///< some grain is a finite-element body: Newton and FE work
};

/// Bodies are numbered grains first, then walls: body(N + w) is wall w.
/// Every body has the generalised coordinates q = (x, y, theta) and velocity v; for a wall, (x, y)
/// is a point of the line. The inverse mass matrix encodes what a body may do: a wall's only
/// non-zero entry is the translation along its normal, a fixed wall's is zero.
class Scene
{
public:
  std::vector<Grain> grains; ///< rigid disks
  std::vector<Wall>  walls;
  /// Finite-element grains. Their ids share one numbering with the rigid grains.
  std::vector<DeformableGrain> deformable;
  MaterialTable      materials;
  Vec2               gravity = Vec2::Zero(); ///< m/s^2

  std::vector<Vec3> q, v;     ///< state of every body
  std::vector<Mat3> inv_mass; ///< M^-1 of every body (3x3)
  std::vector<double> mass;   ///< grain mass (walls: their mass, 0 if not force-driven)
  /// The rigid disks translate only: their inverse mass has no rotational entry (finalize()), so
  /// no contact torque turns them (Sample/Grain rotations = fixed).
  bool fixed_rotations = false;

  unsigned add_grain(std::uint64_t id, const Vec2 &x, double radius, unsigned material);
  unsigned add_wall(const Wall &wall, const Vec2 &point);
  /// Computes masses and inverse masses; call after the last add_*.
  void finalize();
  /// Quasi-static mass scaling: every grain's and force-driven wall's mass is the materials' (or
  /// the wall's own) times s >= 1. Static equilibria do not depend on it; the stable step of a
  /// pre-stressed deformable grain grows as sqrt(s) (docs/design.md, "Quasi-static mass scaling").
  void   set_mass_scale(double s);
  double mass_scale() const { return mass_scale_; }

  unsigned n_grains() const { return grains.size(); }
  unsigned n_bodies() const { return q.size(); }
  unsigned wall_body(unsigned w) const { return grains.size() + w; }
  bool     is_wall(unsigned body) const { return body >= grains.size(); }
  Vec2     position(unsigned body) const { return q[body].head<2>(); }
  /// The point of wall w closest to x: x's projection on a line, clamped to the ends on a segment.
  Vec2 wall_closest_point(unsigned w, const Vec2 &x) const
  {
    const Wall &W = walls[w];
    const Vec2  p = position(wall_body(w)), t = W.tangent();
    const double s = t.dot(x - p);
    return p + (W.is_segment() ? std::clamp(s, -W.half_length, W.half_length) : s) * t;
  }
  /// Distance of a point from wall w: a line's signed distance (positive inside the domain), a
  /// segment's distance from its closest point (never negative).
  double wall_distance(unsigned w, const Vec2 &x) const
  {
    if (!walls[w].is_segment())
      return walls[w].normal.dot(x - position(wall_body(w)));
    return (x - wall_closest_point(w, x)).norm();
  }
  /// The unit contact normal from wall w towards x: a line's normal; for a segment the direction
  /// from its closest point to x (the segment's normal on the side of x if x lies on it).
  Vec2 wall_contact_normal(unsigned w, const Vec2 &x) const
  {
    const Wall &W = walls[w];
    if (!W.is_segment())
      return W.normal;
    const Vec2   d = x - wall_closest_point(w, x);
    const double l = d.norm();
    if (l > 0.)
      return d / l;
    return W.normal.dot(x - position(wall_body(w))) < 0. ? Vec2(-W.normal) : W.normal;
  }

  /// Friction coefficient between any grain and wall w.
  double  wall_mu(unsigned w) const { return walls[w].friction >= 0. ? walls[w].friction : materials.wall_mu(); }
  Effects effects() const;
  double  grain_area(unsigned i) const;
  /// Sum of the current areas of all grains, rigid and deformable.
  double  total_grain_area() const;
  double  total_grain_mass() const;
  double  kinetic_energy() const;
  /// The part of it in the grains' centre-of-mass motion: no rotation, no vibration.
  double  translational_kinetic_energy() const;
  /// Per grain (rigid first, then deformable): 1/2 m |v_centre|^2.
  std::vector<double> translational_kinetic_energies() const;
  /// Velocity of the grains' common centre of mass (sum of m v_centre over the total mass). In a
  /// box whose four walls are force-driven nothing holds the sample in place: a net momentum
  /// left by the ramp drifts grains and walls together for ever.
  Vec2 centre_of_mass_velocity() const;
  /// The translational kinetic energy in the frame of that centre of mass: sum 1/2 m |v - V|^2.
  double relative_translational_kinetic_energy() const;

private:
  double mass_scale_ = 1.;
};
} // namespace softgrains
