#pragma once
// Rigid walls of a sphere scene: planes (a point, the unit normal pointing into the grains, a
// velocity) and cylinders (grains inside, axis through a point). A sphere touches a wall when its
// distance to it is below its radius; the contact has the material pair (sphere, walls) and its
// own tangential spring, one per sphere and wall.
#include <softgrains/core/types.h>

#include <vector>

namespace softgrains
{
struct PlaneWall
{
  Vec3 point    = Vec3::Zero();
  Vec3 normal   = Vec3::UnitZ(); ///< unit, towards the grains
  Vec3 velocity = Vec3::Zero();
};

struct CylinderWall
{
  Vec3   point  = Vec3::Zero();  ///< on the axis
  Vec3   axis   = Vec3::UnitZ(); ///< unit
  double radius = 1.;            ///< the grains are inside
};

struct Walls
{
  std::vector<PlaneWall>    planes;
  std::vector<CylinderWall> cylinders;
  /// After a step: the force the grains exert on each wall (planes first, then cylinders) [N].
  std::vector<Vec3> force;
  bool empty() const { return planes.empty() && cylinders.empty(); }
  unsigned size() const { return static_cast<unsigned>(planes.size() + cylinders.size()); }
};
} // namespace softgrains
