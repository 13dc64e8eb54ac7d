#include <softgrains/observables/geometry.h>
#include <softgrains/observables/state_observables.h>
#include <softgrains/observables/voronoi.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace softgrains
{
namespace
{
/// One interacting pair of bodies: grains are numbered rigid first, then deformable
/// (Nr + g); `wall` >= 0 for a grain–wall pair.
struct Pair
{
  unsigned a = 0, b = 0;
  int      wall = -1;
  Vec2     f = Vec2::Zero(); ///< total force on a, N/m
  double   fn_max = 0.;      ///< largest normal force of its contacts (force-carrying test)
};
} // namespace

std::vector<double> wall_normal_forces(const Scene &scene, const std::vector<Contact> &contacts,
                                       const std::vector<NodeContact> &node_contacts, double h)
{
  std::vector<double> f(scene.walls.size(), 0.);
  if (!(h > 0.))
    return f;
  for (const Contact &c : contacts)
    if (scene.is_wall(c.b))
      {
        // A line: the contacts' normal forces. A segment (two-sided, touched at its ends too): the
        // total contact force on the grains along its normal, friction included.
        const Wall &W = scene.walls[c.b - scene.n_grains()];
        f[c.b - scene.n_grains()] += (W.is_segment() ? (c.rn * c.n + c.rt * c.t).dot(W.normal) : c.rn) / h;
      }
  for (const NodeContact &c : node_contacts)
    if (c.target == NodeContact::Target::rigid && scene.is_wall(c.b))
      f[c.b - scene.n_grains()] += c.rn / h;
  return f;
}

StateObservables measure_state(const Scene &scene, const std::vector<Contact> &contacts,
                               const std::vector<NodeContact> &node_contacts, double h, const Vec2 &lo, const Vec2 &hi,
                               double P, const ObservableSettings &s)
{
  StateObservables o;
  o.box_lo = lo;
  o.box_hi = hi;
  const unsigned Nr = scene.n_grains(), Nd = scene.deformable.size(), N = Nr + Nd;
  const double   V  = (hi - lo).prod();

  // Centroids and areas; packing fraction of the box and of the bulk window.
  const Vec2          m = Vec2::Constant(s.bulk_margin * s.mean_diameter);
  const Vec2          blo = lo + m, bhi = hi - m;
  std::vector<Vec2>   centre(N);
  double              area = 0., bulk_area = 0.;
  auto inside = [&](const Vec2 &x) { return x.x() > blo.x() && x.x() < bhi.x() && x.y() > blo.y() && x.y() < bhi.y(); };
  for (unsigned i = 0; i < Nr; ++i)
    {
      centre[i] = scene.position(i);
      area += scene.grain_area(i);
      bulk_area += disk_rectangle_area(scene.position(i), scene.grains[i].radius, blo, bhi);
    }
  for (unsigned g = 0; g < Nd; ++g)
    {
      const DeformableGrain &grain = scene.deformable[g];
      centre[Nr + g]               = grain.centroid();
      const std::vector<double> J  = grain.cell_dilatation();
      for (unsigned c = 0; c < grain.mesh().cells.size(); ++c)
        {
          // Cell area and centroid (bilinear cell: mean of its corners is close enough for the
          // window test; the area is exact).
          const unsigned nv = grain.mesh().nodes_per_cell();
          Vec2           x  = Vec2::Zero();
          for (unsigned k = 0; k < nv; ++k)
            x += grain.position(grain.mesh().cells[c][k]) / double(nv);
          const double a = J[c] * grain.mesh().cell_area[c] * std::pow(grain.radius() * grain.mesh().area_scale, 2);
          area += a;
          if (inside(x))
            bulk_area += a;
        }
    }
  o.phi      = area / V;
  // The bulk window must hold a sample of the bulk: at least 4 mean diameters each way (about
  // 15 grains). Smaller (a box under 2 x 'Bulk margin' + 4 diameters), the bulk values are
  // undefined (NaN: an empty CSV field, JSON null), not 0 or a fraction above the packing limit.
  const bool bulk = (bhi - blo).minCoeff() >= 4. * s.mean_diameter;
  o.phi_bulk      = bulk ? bulk_area / (bhi - blo).prod() : std::nan("");

  // Pairs, stress, cone, penetration.
  std::map<std::uint64_t, Pair> pairs;
  // f is the force on body a; a pair of grains is stored once, as (min, max) with the force
  // on the first.
  auto add = [&](unsigned a, unsigned b, int wall, const Vec2 &f, double fn) {
    const bool          w   = wall >= 0;
    const unsigned      lo_ = w ? a : std::min(a, b), hi_ = w ? 0u : std::max(a, b);
    const std::uint64_t key = (std::uint64_t(lo_) << 32) | (w ? 0xffff0000u + unsigned(wall) : hi_);
    Pair               &p   = pairs[key];
    p.a                     = lo_;
    p.b                     = hi_;
    p.wall                  = wall;
    p.f += (w || a == lo_) ? f : Vec2(-f);
    p.fn_max = std::max(p.fn_max, fn);
  };
  Eigen::Matrix2d sigma = Eigen::Matrix2d::Zero();
  // The walls' side of the balance: the trace of -(1/V) sum over wall contacts of f (x) (x_c - o),
  // o the box centre (f on the grain). For grains at rest it equals the Love-Weber trace.
  const Vec2 o_box  = 0.5 * (lo + hi);
  double     walls_trace = 0.;
  double          fsum = 0.;
  unsigned        nclosed = 0, n_sliding = 0, n_frictional = 0;
  for (const Contact &c : contacts)
    {
      const Vec2 f = (c.rn * c.n + c.rt * c.t) / h; // on grain a
      // Love–Weber: sum over grains of -f (x) (x_c - x_grain).
      sigma -= f * (c.point - scene.position(c.a)).transpose();
      if (!scene.is_wall(c.b))
        sigma += f * (c.point - scene.position(c.b)).transpose();
      else
        walls_trace -= f.dot(c.point - o_box);
      add(c.a, scene.is_wall(c.b) ? 0 : c.b, scene.is_wall(c.b) ? int(c.b - Nr) : -1, f, c.rn / h);
      if (c.rn > 0.)
        fsum += c.rn / h, ++nclosed;
      const double gap = scene.is_wall(c.b) ?
                           scene.wall_distance(c.b - Nr, scene.position(c.a)) - scene.grains[c.a].radius :
                           (scene.position(c.a) - scene.position(c.b)).norm() - scene.grains[c.a].radius -
                             scene.grains[c.b].radius;
      o.max_penetration = std::max(o.max_penetration, -gap);
    }
  for (const NodeContact &c : node_contacts)
    {
      const DeformableGrain &A = scene.deformable[c.ga];
      const Vec2             f = (c.rn * c.n + c.rt * c.t) / h; // on grain A at its node
      const Vec2             xp = A.position(c.node);
      sigma -= f * (xp - centre[Nr + c.ga]).transpose();
      double gap = 0.;
      if (c.target == NodeContact::Target::segment)
        {
          const DeformableGrain &B = scene.deformable[c.b];
          const Vec2 q0 = B.position(c.node0), q1 = B.position(c.node1), e = (q1 - q0).normalized();
          sigma += f * (q0 + c.xi * (q1 - q0) - centre[Nr + c.b]).transpose();
          add(Nr + c.ga, Nr + c.b, -1, f, c.rn / h);
          gap = (xp - q0).dot(Vec2(e.y(), -e.x()));
        }
      else if (scene.is_wall(c.b))
        {
          walls_trace -= f.dot(xp - o_box);
          add(Nr + c.ga, 0, int(c.b - Nr), f, c.rn / h);
          gap = scene.wall_distance(c.b - Nr, xp);
        }
      else
        {
          sigma += f * (c.point - scene.position(c.b)).transpose();
          add(Nr + c.ga, c.b, -1, f, c.rn / h);
          gap = (xp - scene.position(c.b)).norm() - scene.grains[c.b].radius;
        }
      if (c.rn > 0.)
        fsum += c.rn / h, ++nclosed;
      o.max_penetration = std::max(o.max_penetration, -gap);
    }
  const double mean_contact_f = nclosed ? fsum / nclosed : 0.;
  const double threshold      = s.force_threshold * mean_contact_f;
  // Coulomb cone on every force-carrying contact; sliding counted on grain contacts with mu > 0.
  auto cone_and_sliding = [&](double rn, double rt, double mu, bool grain_pair) {
    if (!(rn > 0.) || rn / h <= threshold)
      return;
    o.max_cone_excess = std::max(o.max_cone_excess, (std::abs(rt) - mu * rn) / h);
    if (grain_pair && mu > 0.)
      {
        ++n_frictional;
        n_sliding += (std::abs(rt) >= mu * rn * (1. - 1e-9));
      }
  };
  for (const Contact &c : contacts)
    cone_and_sliding(c.rn, c.rt, c.mu, !scene.is_wall(c.b));
  for (const NodeContact &c : node_contacts)
    cone_and_sliding(c.rn, c.rt, c.mu, c.target == NodeContact::Target::segment || !scene.is_wall(c.b));
  if (mean_contact_f > 0.)
    o.max_cone_excess /= mean_contact_f;
  o.sigma = sigma / V;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(0.5 * (o.sigma + o.sigma.transpose()));
  o.sigma1  = eig.eigenvalues()(1);
  o.sigma2  = eig.eigenvalues()(0);
  o.P_sigma = 0.5 * (o.sigma1 + o.sigma2);
  o.P_walls = 0.5 * walls_trace / V;

  // Rattlers, iteratively, on force-carrying pairs.
  auto carries = [&](const Pair &p) { return p.fn_max > threshold && p.fn_max > 0.; };
  const unsigned        c_min = scene.effects().friction ? 2 : 3;
  std::vector<char>     rattler(N, 0);
  std::vector<unsigned> count(N);
  for (bool changed = true; changed;)
    {
      std::fill(count.begin(), count.end(), 0);
      for (const auto &[k, p] : pairs)
        {
          if (!carries(p) || rattler[p.a])
            continue;
          if (p.wall >= 0)
            ++count[p.a];
          else if (!rattler[p.b])
            ++count[p.a], ++count[p.b];
        }
      changed = false;
      for (unsigned i = 0; i < N; ++i)
        if (!rattler[i] && count[i] < c_min)
          rattler[i] = 1, changed = true;
    }

  unsigned              n_pairs = 0, n_pairs_star = 0;
  double                lsum = 0., fn_sum = 0.;
  std::vector<unsigned> grain_contacts(N, 0);
  for (const auto &[k, p] : pairs)
    {
      if (p.wall >= 0 || !carries(p))
        continue;
      ++n_pairs;
      const Vec2 l = centre[p.a] - centre[p.b];
      lsum += l.norm();
      fn_sum += std::abs(p.f.dot(l.normalized()));
      if (!rattler[p.a] && !rattler[p.b])
        {
          ++n_pairs_star;
          ++grain_contacts[p.a];
          ++grain_contacts[p.b];
        }
    }
  const unsigned n_rattlers = std::count(rattler.begin(), rattler.end(), 1);
  o.n_force_pairs           = n_pairs;
  o.Z                       = N ? 2. * n_pairs / N : 0.;
  o.Z_star                  = N > n_rattlers ? 2. * n_pairs_star / (N - n_rattlers) : 0.;
  o.rattler_fraction        = N ? double(n_rattlers) / N : 0.;
  unsigned bulk_contacts    = 0;
  for (unsigned i = 0; i < N; ++i)
    if (!rattler[i] && inside(centre[i]))
      ++o.n_bulk_grains, bulk_contacts += grain_contacts[i];
  if (!bulk)
    o.n_bulk_grains = 0;
  o.Z_star_bulk      = bulk && o.n_bulk_grains ? double(bulk_contacts) / o.n_bulk_grains : std::nan("");
  o.mean_f           = n_pairs ? fn_sum / n_pairs : 0.;
  o.mean_l           = n_pairs ? lsum / n_pairs : 0.;
  o.sigma_l          = o.mean_f * o.mean_l / (s.mean_diameter * s.mean_diameter);
  o.eq1_ratio        = P > 0. ? o.phi * o.Z * o.sigma_l / (M_PI * P) : 0.;
  o.sliding_fraction = n_frictional ? double(n_sliding) / n_frictional : 0.;
  o.kinetic_energy   = scene.kinetic_energy();
  {
    const std::vector<double> ke = scene.translational_kinetic_energies();
    for (unsigned i = 0; i < N; ++i)
      if (rattler[i])
        o.rattler_translational_kinetic_energy += ke[i];
  }
  if (s.voronoi)
    {
      std::vector<double> radius(N);
      for (unsigned i = 0; i < Nr; ++i)
        radius[i] = scene.grains[i].radius;
      for (unsigned g = 0; g < Nd; ++g)
        radius[Nr + g] = std::sqrt(scene.deformable[g].state().area / M_PI);
      VoronoiCells v  = radical_voronoi(centre, radius, lo, hi);
      o.voronoi_area  = std::move(v.area);
      o.voronoi_total = v.total;
    }
  return o;
}
} // namespace softgrains
