#include <softgrains/dem/sphere_sample.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <string>

namespace softgrains
{
double sphere_volume(const std::vector<double> &radii)
{
  double v = 0.;
  for (double r : radii)
    v += 4. / 3. * M_PI * r * r * r;
  return v;
}

double disk_area(const std::vector<double> &radii)
{
  double a = 0.;
  for (double r : radii)
    a += M_PI * r * r;
  return a;
}

std::vector<unsigned> assign_materials(unsigned n, const std::vector<double> &fractions, unsigned seed)
{
  std::vector<unsigned> m(n, 0);
  if (fractions.size() <= 1)
    return m;
  const double total = std::accumulate(fractions.begin(), fractions.end(), 0.);
  unsigned     at    = 0;
  double       acc   = 0.;
  for (unsigned k = 0; k < fractions.size(); ++k)
    {
      acc += fractions[k] / total;
      const unsigned to = k + 1 == fractions.size() ? n : static_cast<unsigned>(std::lround(acc * n));
      for (; at < to && at < n; ++at)
        m[at] = k;
    }
  std::mt19937_64 rng(seed * 7919ull + 17);
  std::shuffle(m.begin(), m.end(), rng);
  return m;
}

std::vector<double> sphere_radii(const SphereSizes &s, const std::vector<unsigned> &material, unsigned seed)
{
  std::vector<double> r(material.size());
  std::mt19937_64     rng(seed * 104729ull + 3);
  if (s.kind == SphereSizes::Kind::uniform)
    {
      // Uniform in [r_min, w r_min] with mean <r>: r_min = 2 <r> / (1 + w).
      const double rmin = 2. * s.mean_radius / (1. + s.w);
      std::uniform_real_distribution<double> u(rmin, s.w * rmin);
      for (double &x : r)
        x = s.w == 1. ? s.mean_radius : u(rng);
    }
  else
    for (std::size_t i = 0; i < r.size(); ++i)
      r[i] = s.mean_radius * s.ratio[std::min<std::size_t>(material[i], s.ratio.size() - 1)];
  return r;
}

BodySample place_bodies(const std::vector<std::vector<SphereSpec>> &bodies, const Vec3 &lo, const Vec3 &L,
                        const std::array<bool, 3> &periodic, double cylinder_radius, unsigned seed, bool planar)
{
  const unsigned      n = static_cast<unsigned>(bodies.size());
  std::vector<double> bounding(n, 0.);
  double              rmax = 0.; // of the spheres
  for (unsigned b = 0; b < n; ++b)
    for (const SphereSpec &sp : bodies[b])
      {
        bounding[b] = std::max(bounding[b], sp.offset.norm() + sp.radius);
        rmax        = std::max(rmax, sp.radius);
      }
  std::vector<unsigned> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](unsigned a, unsigned b) { return bounding[a] > bounding[b]; });
  // A grid of cells of side >= 2 r_max: a new sphere can only overlap spheres of the 27 cells around it.
  int nc[3];
  for (int k = 0; k < 3; ++k)
    nc[k] = planar && k == 2 ? 1 : std::max(1, std::min(static_cast<int>(L[k] / (2. * rmax)), 512));
  struct Placed
  {
    Vec3   x;
    double r;
  };
  std::vector<std::vector<Placed>> cells(static_cast<std::size_t>(nc[0]) * nc[1] * nc[2]);
  auto cell_of = [&](Vec3 x, int c[3]) {
    for (int k = 0; k < 3; ++k)
      {
        if (periodic[k])
          x[k] -= L[k] * std::floor((x[k] - lo[k]) / L[k]);
        c[k] = std::clamp(static_cast<int>((x[k] - lo[k]) / L[k] * nc[k]), 0, nc[k] - 1);
      }
  };
  auto free_at = [&](const Vec3 &x, double R) {
    int c[3];
    cell_of(x, c);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          {
            int  cc[3] = {c[0] + dx, c[1] + dy, c[2] + dz};
            bool skip  = false;
            for (int k = 0; k < 3; ++k)
              if (cc[k] < 0 || cc[k] >= nc[k])
                {
                  if (!periodic[k])
                    skip = true;
                  cc[k] = (cc[k] + nc[k]) % nc[k];
                }
            if (skip)
              continue;
            for (const Placed &o : cells[(static_cast<std::size_t>(cc[2]) * nc[1] + cc[1]) * nc[0] + cc[0]])
              {
                Vec3 d = o.x - x;
                for (int k = 0; k < 3; ++k)
                  if (periodic[k])
                    d[k] -= L[k] * std::nearbyint(d[k] / L[k]);
                if (d.squaredNorm() < (R + o.r) * (R + o.r))
                  return false;
              }
          }
    return true;
  };
  BodySample out;
  out.centres.resize(n);
  out.orientations.assign(n, Quat::Identity());
  std::mt19937_64                        rng(seed * 1000003ull + 11);
  std::uniform_real_distribution<double> u(0., 1.);
  std::normal_distribution<double>       gauss;
  const Vec3                             centre = lo + 0.5 * L;
  std::vector<Vec3>                      world;
  for (unsigned i : order)
    {
      const double R      = bounding[i];
      const bool   turned = bodies[i].size() > 1 || bodies[i][0].offset.squaredNorm() > 0.;
      bool         placed = false;
      for (int attempt = 0; attempt < 100000 && !placed; ++attempt)
        {
          Vec3 x;
          for (int k = 0; k < 3; ++k)
            x[k] = planar && k == 2 ? lo[k] + 0.5 * L[k]
                   : periodic[k]    ? lo[k] + u(rng) * L[k]
                                    : lo[k] + R + u(rng) * (L[k] - 2. * R);
          if (cylinder_radius > 0. && std::hypot(x[0] - centre[0], x[1] - centre[1]) > cylinder_radius - R)
            continue;
          Quat q = Quat::Identity();
          if (turned) // uniform on SO(3): a normalised 4D Gaussian
            q = Quat(gauss(rng), gauss(rng), gauss(rng), gauss(rng)).normalized();
          world.clear();
          bool free = true;
          for (const SphereSpec &sp : bodies[i])
            {
              world.push_back(x + q * sp.offset);
              if (!free_at(world.back(), sp.radius))
                {
                  free = false;
                  break;
                }
            }
          if (!free)
            continue;
          for (std::size_t k = 0; k < world.size(); ++k)
            {
              int c[3];
              cell_of(world[k], c);
              cells[(static_cast<std::size_t>(c[2]) * nc[1] + c[1]) * nc[0] + c[0]].push_back({world[k], bodies[i][k].radius});
            }
          out.centres[i]      = x;
          out.orientations[i] = q;
          placed              = true;
        }
      if (!placed)
        throw NumericalError("sphere sample: no place found for body " + std::to_string(i) + " of " +
                             std::to_string(n) + " after 10^5 random tries: the gas is too dense for random "
                                                 "sequential addition (lower the gas volume fraction)");
    }
  return out;
}

SphereSample place_spheres(const std::vector<double> &radii, const std::vector<unsigned> &material, const Vec3 &lo,
                           const Vec3 &L, const std::array<bool, 3> &periodic, double cylinder_radius, unsigned seed,
                           bool planar)
{
  std::vector<std::vector<SphereSpec>> bodies(radii.size());
  for (std::size_t i = 0; i < radii.size(); ++i)
    bodies[i] = {{Vec3::Zero(), radii[i]}};
  SphereSample out;
  out.centres  = place_bodies(bodies, lo, L, periodic, cylinder_radius, seed, planar).centres;
  out.radii    = radii;
  out.material = material;
  return out;
}
} // namespace softgrains
