#include <softgrains/scene/scene.h>

#include <cmath>
#include <numeric>
#include <stdexcept>

namespace softgrains
{
unsigned Scene::add_grain(std::uint64_t id, const Vec2 &x, double radius, unsigned material)
{
  if (!walls.empty())
    throw std::logic_error("Scene: add every grain before the first wall");
  grains.push_back({id, radius, material});
  q.emplace_back(x.x(), x.y(), 0.);
  v.emplace_back(Vec3::Zero());
  return grains.size() - 1;
}

unsigned Scene::add_wall(const Wall &wall, const Vec2 &point)
{
  Wall w   = wall;
  w.normal = w.normal.normalized();
  walls.push_back(w);
  q.emplace_back(point.x(), point.y(), 0.);
  Vec3 vel = Vec3::Zero();
  if (w.mode == WallMode::velocity)
    vel.head<2>() = w.speed * w.normal;
  v.push_back(vel);
  return q.size() - 1;
}

void Scene::finalize()
{
  inv_mass.assign(n_bodies(), Mat3::Zero());
  mass.assign(n_bodies(), 0.);
  for (unsigned i = 0; i < grains.size(); ++i)
    {
      const double r = grains[i].radius;
      const double m = mass_scale_ * materials[grains[i].material].density * M_PI * r * r;
      mass[i]        = m;
      // Disk: M = diag(m, m, m R^2 / 2); with fixed rotations the moment of inertia is infinite.
      inv_mass[i].diagonal() = Vec3(1. / m, 1. / m, fixed_rotations ? 0. : 2. / (m * r * r));
    }
  for (unsigned w = 0; w < walls.size(); ++w)
    {
      const unsigned b = wall_body(w);
      if (walls[w].mode == WallMode::force)
        {
          mass[b]                          = mass_scale_ * walls[w].mass;
          const Vec2 &n                    = walls[w].normal;
          inv_mass[b].topLeftCorner<2, 2>() = (n * n.transpose()) / mass[b];
        }
    }
}

void Scene::set_mass_scale(double s)
{
  if (!(s >= 1.) || !std::isfinite(s))
    throw std::invalid_argument("Scene::set_mass_scale: the scale must be finite and >= 1");
  if (s == mass_scale_)
    return;
  mass_scale_ = s;
  finalize();
  for (DeformableGrain &g : deformable)
    g.set_mass_scale(s);
}

Effects Scene::effects() const
{
  Effects e;
  e.friction = materials.any_friction();
  for (unsigned w = 0; w < walls.size(); ++w)
    e.friction = e.friction || wall_mu(w) > 0.;
  e.gravity    = gravity.squaredNorm() > 0.;
  e.deformable = !deformable.empty();
  return e;
}

double Scene::grain_area(unsigned i) const { return M_PI * grains[i].radius * grains[i].radius; }

double Scene::total_grain_area() const
{
  double a = 0.;
  for (unsigned i = 0; i < grains.size(); ++i)
    a += grain_area(i);
  for (const DeformableGrain &g : deformable)
    a += g.state().area;
  return a;
}

double Scene::total_grain_mass() const
{
  double m = 0.;
  for (unsigned i = 0; i < grains.size(); ++i)
    m += mass[i];
  for (const DeformableGrain &g : deformable)
    m += g.mass();
  return m;
}

double Scene::kinetic_energy() const
{
  double e = 0.;
  for (unsigned i = 0; i < grains.size(); ++i)
    {
      const double r = grains[i].radius;
      e += 0.5 * mass[i] * (v[i].head<2>().squaredNorm() + 0.5 * r * r * v[i].z() * v[i].z());
    }
  for (const DeformableGrain &g : deformable)
    e += 0.5 * g.v.dot(g.mass_times(g.v));
  return e;
}

namespace
{
/// Each grain's mass and momentum (rigid first, then deformable).
std::vector<std::pair<double, Vec2>> grain_momenta(const Scene &s)
{
  std::vector<std::pair<double, Vec2>> m;
  m.reserve(s.grains.size() + s.deformable.size());
  for (unsigned i = 0; i < s.grains.size(); ++i)
    m.emplace_back(s.mass[i], s.mass[i] * s.v[i].head<2>());
  for (const DeformableGrain &g : s.deformable)
    {
      // Momentum p = sum over the x (y) rows of M v.
      const Eigen::VectorXd Mv = g.mass_times(g.v);
      Vec2                  p  = Vec2::Zero();
      for (unsigned a = 0; a < g.mesh().n_nodes(); ++a)
        p += Mv.segment<2>(2 * a);
      m.emplace_back(g.mass(), p);
    }
  return m;
}
} // namespace

std::vector<double> Scene::translational_kinetic_energies() const
{
  const std::vector<std::pair<double, Vec2>> m = grain_momenta(*this);
  std::vector<double>                        e(m.size());
  for (unsigned i = 0; i < m.size(); ++i)
    e[i] = i < grains.size() ? 0.5 * mass[i] * v[i].head<2>().squaredNorm()
                             : 0.5 * m[i].second.squaredNorm() / m[i].first; // KE of the centre: |p|^2 / (2 m)
  return e;
}

Vec2 Scene::centre_of_mass_velocity() const
{
  double M = 0.;
  Vec2   P = Vec2::Zero();
  for (const auto &[m, p] : grain_momenta(*this))
    M += m, P += p;
  return M > 0. ? Vec2(P / M) : Vec2::Zero();
}

double Scene::relative_translational_kinetic_energy() const
{
  const Vec2 V = centre_of_mass_velocity();
  double     e = 0.;
  for (const auto &[m, p] : grain_momenta(*this))
    e += 0.5 * m * (p / m - V).squaredNorm();
  return e;
}

double Scene::translational_kinetic_energy() const
{
  const std::vector<double> e = translational_kinetic_energies();
  return std::accumulate(e.begin(), e.end(), 0.);
}
} // namespace softgrains
