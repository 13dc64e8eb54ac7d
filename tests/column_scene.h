#pragma once
// The column of test_rigid_column and test_contact_solver: n disks of radius R stacked with
// gaps under gravity g on a floor, between two frictionless side walls 0.001 R away.
#include <softgrains/scene/scene.h>

inline softgrains::Scene column_scene(unsigned n, double R, double g, double gap, double mu)
{
  using namespace softgrains;
  Scene s;
  s.materials = MaterialTable({Material{1000., mu}}, FrictionRule::geometric, 0.);
  s.gravity   = Vec2(0., -g);
  for (unsigned k = 0; k < n; ++k)
    s.add_grain(k, Vec2(0., R + gap + k * (2. * R + gap)), R, 0);
  Wall floor, left, right;
  floor.normal = Vec2(0., 1.);
  left.normal  = Vec2(1., 0.);
  right.normal = Vec2(-1., 0.);
  s.add_wall(floor, Vec2(0., 0.));
  s.add_wall(left, Vec2(-R * 1.001, 0.));
  s.add_wall(right, Vec2(R * 1.001, 0.));
  s.finalize();
  return s;
}
