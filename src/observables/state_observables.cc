#include <softgrains/observables/geometry.h>
#include <softgrains/observables/state_observables.h>

#include <algorithm>
#include <cmath>

namespace softgrains
{
StateObservables measure_state(const Scene &scene, const std::vector<Contact> &contacts, double h,
                               const Vec2 &lo, const Vec2 &hi, double P, const ObservableSettings &s)
{
  StateObservables o;
  o.box_lo = lo;
  o.box_hi = hi;
  const unsigned N = scene.n_grains();
  const double   V = (hi - lo).prod();

  // Packing fraction of the box and of the bulk window.
  const Vec2 m = Vec2::Constant(s.bulk_margin * s.mean_diameter);
  const Vec2 blo = lo + m, bhi = hi - m;
  double     area = 0., bulk_area = 0.;
  for (unsigned i = 0; i < N; ++i)
    {
      area += scene.grain_area(i);
      bulk_area += disk_rectangle_area(scene.position(i), scene.grains[i].radius, blo, bhi);
    }
  o.phi      = area / V;
  o.phi_bulk = (bhi - blo).minCoeff() > 0. ? bulk_area / (bhi - blo).prod() : 0.;

  // Force threshold relative to the mean normal force of closed contacts.
  double   fsum = 0.;
  unsigned nclosed = 0;
  for (const Contact &c : contacts)
    if (c.rn > 0.)
      fsum += c.rn / h, ++nclosed;
  const double threshold = nclosed ? s.force_threshold * fsum / nclosed : 0.;
  auto carries = [&](const Contact &c) { return c.rn > 0. && c.rn / h > threshold; };

  // Rattlers, iteratively.
  const bool          friction = scene.effects().friction;
  const unsigned      c_min    = friction ? 2 : 3;
  std::vector<char>   rattler(N, 0);
  std::vector<unsigned> count(N);
  for (bool changed = true; changed;)
    {
      std::fill(count.begin(), count.end(), 0);
      for (const Contact &c : contacts)
        {
          if (!carries(c) || rattler[c.a])
            continue;
          if (scene.is_wall(c.b))
            ++count[c.a];
          else if (!rattler[c.b])
            ++count[c.a], ++count[c.b];
        }
      changed = false;
      for (unsigned i = 0; i < N; ++i)
        if (!rattler[i] && count[i] < c_min)
          rattler[i] = 1, changed = true;
    }

  // Connectivity, stress, forces.
  unsigned n_pairs = 0, n_pairs_star = 0, n_sliding = 0, n_frictional = 0;
  double   lsum = 0., fn_sum = 0.;
  std::vector<unsigned> grain_contacts(N, 0);
  Eigen::Matrix2d sigma = Eigen::Matrix2d::Zero();
  for (const Contact &c : contacts)
    {
      const Vec2 f = (c.rn * c.n + c.rt * c.t) / h; // on grain a
      // Love–Weber: sum over grains of -f (x) (x_c - x_grain); a pair gives f_a (x) l.
      if (scene.is_wall(c.b))
        sigma -= f * (c.point - scene.position(c.a)).transpose();
      else
        sigma += f * (scene.position(c.a) - scene.position(c.b)).transpose();
      if (!carries(c))
        continue;
      o.max_cone_excess = std::max(o.max_cone_excess, (std::abs(c.rt) - c.mu * c.rn) / h);
      if (scene.is_wall(c.b))
        continue;
      ++n_pairs;
      lsum += (scene.position(c.a) - scene.position(c.b)).norm();
      fn_sum += c.rn / h;
      if (c.mu > 0.)
        {
          ++n_frictional;
          n_sliding += (std::abs(c.rt) >= c.mu * c.rn * (1. - 1e-9));
        }
      if (!rattler[c.a] && !rattler[c.b])
        {
          ++n_pairs_star;
          ++grain_contacts[c.a];
          ++grain_contacts[c.b];
        }
    }
  o.sigma = sigma / V;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(0.5 * (o.sigma + o.sigma.transpose()));
  o.sigma1  = eig.eigenvalues()(1);
  o.sigma2  = eig.eigenvalues()(0);
  o.P_sigma = 0.5 * (o.sigma1 + o.sigma2);
  if (nclosed)
    o.max_cone_excess /= (fsum / nclosed);

  unsigned n_rattlers = std::count(rattler.begin(), rattler.end(), 1);
  o.n_force_pairs     = n_pairs;
  o.Z                 = N ? 2. * n_pairs / N : 0.;
  o.Z_star            = N > n_rattlers ? 2. * n_pairs_star / (N - n_rattlers) : 0.;
  o.rattler_fraction  = N ? double(n_rattlers) / N : 0.;
  unsigned bulk_contacts = 0;
  for (unsigned i = 0; i < N; ++i)
    {
      const Vec2 x = scene.position(i);
      if (!rattler[i] && x.x() > blo.x() && x.x() < bhi.x() && x.y() > blo.y() && x.y() < bhi.y())
        ++o.n_bulk_grains, bulk_contacts += grain_contacts[i];
    }
  o.Z_star_bulk = o.n_bulk_grains ? double(bulk_contacts) / o.n_bulk_grains : 0.;
  o.mean_f      = n_pairs ? fn_sum / n_pairs : 0.;
  o.mean_l      = n_pairs ? lsum / n_pairs : 0.;
  o.sigma_l     = o.mean_f * o.mean_l / (s.mean_diameter * s.mean_diameter);
  o.eq1_ratio   = P > 0. ? o.phi * o.Z * o.sigma_l / (M_PI * P) : 0.;
  o.sliding_fraction = n_frictional ? double(n_sliding) / n_frictional : 0.;
  o.kinetic_energy   = scene.kinetic_energy();

  for (const Contact &c : contacts)
    {
      const double gap = scene.is_wall(c.b) ?
                           scene.wall_distance(c.b - N, scene.position(c.a)) - scene.grains[c.a].radius :
                           (scene.position(c.a) - scene.position(c.b)).norm() - scene.grains[c.a].radius -
                             scene.grains[c.b].radius;
      o.max_penetration = std::max(o.max_penetration, -gap);
    }
  return o;
}
} // namespace softgrains
