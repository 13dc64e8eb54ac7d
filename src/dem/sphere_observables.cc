#include <softgrains/dem/contact_loop.h>
#include <softgrains/dem/sphere_observables.h>

#include <algorithm>
#include <map>
#include <utility>

namespace softgrains
{
std::vector<PairContactForce> pair_contact_forces(const Particles &p, const Domain &d, const DemStepper &st)
{
  std::vector<PairContactForce> out;
  const ContactLaws   &laws = st.laws();
  const NeighbourList &list = st.pairs();
  const bool           single = p.all_single_spheres(), deforming = d.deforming();
  for (std::size_t k = 0; k < laws.laws.size(); ++k)
    for (const PairEntry &e : list.by_law[k])
      {
        ContactPoint     c;
        PairContactForce f;
        Vec3             bri, brj;
        if (!pair_contact_point(p, d, e, single, deforming, c, f.d, bri, brj))
          continue;
        c.dt    = 0.;
        Vec3 xi = e.xi;
        rotate_into_tangent_plane(xi, c.n);
        const ContactForce cf = laws.laws[k]->force(laws.pair(p.material[e.i], p.material[e.j]), c, xi);
        f.i                   = e.i;
        f.j                   = e.j;
        f.fn                  = cf.fn;
        f.ft                  = cf.ft;
        f.sliding             = cf.sliding;
        out.push_back(f);
      }
  return out;
}

std::vector<std::pair<unsigned, unsigned>> touching_bodies(const Particles &p, const Domain &d, const DemStepper &st)
{
  std::vector<std::pair<unsigned, unsigned>> touching;
  for_each_sphere_contact(p, d, st, [&](const PairEntry &e, std::size_t, double) {
    const unsigned a = p.body[e.i], b = p.body[e.j];
    touching.emplace_back(std::min(a, b), std::max(a, b));
  });
  std::sort(touching.begin(), touching.end());
  touching.erase(std::unique(touching.begin(), touching.end()), touching.end());
  return touching;
}

SphereState measure_spheres(const Particles &p, const Domain &d, const DemStepper &st, unsigned rattler_contacts)
{
  SphereState s;
  s.time            = st.time();
  const double V    = d.volume();
  s.volume_fraction = p.solid_volume() / V;
  s.stress          = st.virial() / V;
  s.pressure        = s.stress.trace() / d.dimension(); // 2D: sigma_zz = 0
  const unsigned nb = p.n_bodies();
  // Touching body pairs (the sphere pairs of two clumps are one contact), their sliding share.
  unsigned           sphere_contacts = 0, sliding = 0;
  double             elastic = 0.;
  const ContactLaws &laws    = st.laws();
  for_each_sphere_contact(p, d, st, [&](const PairEntry &e, std::size_t k, double delta) {
    const double Ri = p.radius[e.i], Rj = p.radius[e.j];
    ++sphere_contacts;
    sliding += e.sliding;
    elastic += laws.laws[k]->elastic_energy(laws.pair(p.material[e.i], p.material[e.j]), delta, Ri * Rj / (Ri + Rj), e.xi);
  });
  const std::vector<std::pair<unsigned, unsigned>> touching = touching_bodies(p, d, st);
  s.contacts         = static_cast<unsigned>(touching.size());
  s.Z                = nb ? 2. * s.contacts / nb : 0.;
  s.sliding_fraction = sphere_contacts ? double(sliding) / sphere_contacts : 0.;
  s.elastic_energy   = nb ? elastic / nb : 0.;
  s.kinetic_energy   = nb ? p.kinetic_energy() / nb : 0.;
  // Rattlers: peel bodies with fewer than rattler_contacts contacts until none is left.
  std::vector<unsigned>              count(nb, 0);
  std::vector<std::vector<unsigned>> nbr(nb);
  for (const auto &[a, b] : touching)
    {
      ++count[a];
      ++count[b];
      nbr[a].push_back(b);
      nbr[b].push_back(a);
    }
  std::vector<char>     rattler(nb, 0);
  std::vector<unsigned> stack;
  for (unsigned b = 0; b < nb; ++b)
    if (count[b] < rattler_contacts)
      {
        rattler[b] = 1;
        stack.push_back(b);
      }
  while (!stack.empty())
    {
      const unsigned b = stack.back();
      stack.pop_back();
      for (unsigned c : nbr[b])
        if (!rattler[c] && --count[c] < rattler_contacts)
          {
            rattler[c] = 1;
            stack.push_back(c);
          }
    }
  unsigned n_r = 0, c_star = 0;
  for (unsigned b = 0; b < nb; ++b)
    n_r += rattler[b];
  for (const auto &[a, b] : touching)
    c_star += !rattler[a] && !rattler[b];
  s.rattler_fraction = nb ? double(n_r) / nb : 0.;
  s.Z_star           = nb > n_r ? 2. * c_star / (nb - n_r) : 0.;
  return s;
}
} // namespace softgrains
