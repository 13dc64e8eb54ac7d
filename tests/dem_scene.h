#pragma once
// Small DEM scenes for the tests: one law for every pair, one material.
#include <softgrains/dem/dem_stepper.h>
#include <softgrains/dem/hertz_mindlin.h>
#include <softgrains/dem/linear_spring_dashpot.h>
#include <softgrains/grains/material.h>

namespace softgrains::test
{
inline ContactLaws one_law(std::shared_ptr<ContactLaw> law, double mu, double wall_mu)
{
  const MaterialTable m({Material{1000., mu}}, FrictionRule::geometric, wall_mu);
  law->set_materials(m, "test");
  ContactLaws laws;
  laws.laws        = {law};
  laws.of_pair     = {0, 0, 0, 0};
  laws.n_materials = 1;
  return laws;
}

inline Domain open_domain()
{
  Domain d;
  d.periodic = {{false, false, false}};
  return d;
}
} // namespace softgrains::test
