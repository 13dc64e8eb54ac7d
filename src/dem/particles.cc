#include <softgrains/dem/particles.h>

#include <cmath>
#include <stdexcept>

namespace softgrains
{
unsigned Particles::add_sphere(const Vec3 &xc, double R, double density, unsigned mat)
{
  const double m = 4. / 3. * M_PI * density * R * R * R;
  const unsigned b =
    add_clump(xc, Quat::Identity(), {SphereSpec{Vec3::Zero(), R}}, m, Vec3::Constant(0.4 * m * R * R), m / density, mat);
  --clumps_; // a body of one sphere at its centre is no clump
  return b;
}

unsigned Particles::add_disk(const Vec3 &xc, double R, double density, unsigned mat)
{
  const double   m = M_PI * density * R * R;
  const unsigned b =
    add_clump(xc, Quat::Identity(), {SphereSpec{Vec3::Zero(), R}}, m, Vec3::Constant(0.5 * m * R * R), m / density, mat);
  --clumps_;
  return b;
}

unsigned Particles::add_clump(const Vec3 &xc, const Quat &qc, const std::vector<SphereSpec> &spheres, double m,
                              const Vec3 &I, double volume, unsigned mat)
{
  if (spheres.empty() || !(m > 0.) || !(I.minCoeff() > 0.))
    throw std::invalid_argument("Particles::add_clump: a body needs spheres, a mass > 0 and principal moments > 0");
  const unsigned b = n_bodies();
  x.push_back(xc);
  v.push_back(Vec3::Zero());
  omega.push_back(Vec3::Zero());
  q.push_back(qc.normalized());
  mass.push_back(m);
  inv_mass.push_back(1. / m);
  inertia.push_back(I);
  first_sphere.push_back(n_spheres());
  sphere_count.push_back(static_cast<unsigned>(spheres.size()));
  body_volume.push_back(volume);
  for (const SphereSpec &s : spheres)
    {
      if (!(s.radius > 0.))
        throw std::invalid_argument("Particles::add_clump: a sphere radius must be > 0");
      offset.push_back(s.offset);
      radius.push_back(s.radius);
      body.push_back(b);
      material.push_back(static_cast<std::uint16_t>(mat));
      sphere_x.push_back(xc + q.back() * s.offset);
    }
  ++clumps_;
  return b;
}

void Particles::update_sphere_positions()
{
  if (all_single_spheres())
    {
      sphere_x = x;
      return;
    }
  for (unsigned b = 0; b < n_bodies(); ++b)
    {
      const Mat3 R = q[b].toRotationMatrix();
      for (unsigned s = first_sphere[b]; s < first_sphere[b] + sphere_count[b]; ++s)
        sphere_x[s] = x[b] + R * offset[s];
    }
}

double Particles::solid_volume() const
{
  double v = 0.;
  for (double b : body_volume)
    v += b;
  return v;
}

Mat3 Particles::world_inertia(unsigned b) const
{
  const Mat3 R = q[b].toRotationMatrix();
  return R * inertia[b].asDiagonal() * R.transpose();
}

Vec3 Particles::linear_momentum() const
{
  Vec3 P = Vec3::Zero();
  for (unsigned b = 0; b < n_bodies(); ++b)
    P += mass[b] * v[b];
  return P;
}

Vec3 Particles::angular_momentum() const
{
  Vec3 L = Vec3::Zero();
  for (unsigned b = 0; b < n_bodies(); ++b)
    L += mass[b] * x[b].cross(v[b]) + world_inertia(b) * omega[b];
  return L;
}

double Particles::kinetic_energy() const
{
  double e = 0.;
  for (unsigned b = 0; b < n_bodies(); ++b)
    e += 0.5 * mass[b] * v[b].squaredNorm() + 0.5 * omega[b].dot(world_inertia(b) * omega[b]);
  return e;
}
} // namespace softgrains
