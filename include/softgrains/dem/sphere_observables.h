#pragma once
// What a sphere packing's state is measured by (Göncü & Luding, seed 002, Sec. 3): volume fraction
// v, the contact stress sigma = (1/V) sum_c f_c ⊗ l_c (compressive positive) and its pressure
// P = tr(sigma)/3, the coordination number Z = 2 C / N, rattlers (bodies with fewer than
// `rattler_contacts` contacts, removed until none is left: removing one lowers its neighbours'
// counts) and Z* = 2 C* / N* among the others, the sliding fraction, the elastic and kinetic
// energies.
#include <softgrains/dem/dem_stepper.h>

#include <utility>
#include <vector>

namespace softgrains
{
struct SphereState
{
  double   time = 0.;
  double   volume_fraction = 0.;
  Mat3     stress = Mat3::Zero(); ///< contact stress [Pa]
  double   pressure = 0.;         ///< tr(sigma) / 3 [Pa]
  unsigned contacts = 0;          ///< body pairs touching (a clump pair counts once)
  double   Z = 0., Z_star = 0., rattler_fraction = 0., sliding_fraction = 0.;
  double   elastic_energy = 0., kinetic_energy = 0.; ///< per body [J]
};

/// f(e, law, delta) for every sphere pair of the stepper's list that touches (delta > 0).
template <class F>
void for_each_sphere_contact(const Particles &p, const Domain &d, const DemStepper &st, F &&f)
{
  const ContactLaws &laws = st.laws();
  for (std::size_t k = 0; k < laws.laws.size(); ++k)
    for (const PairEntry &e : st.pairs().by_law[k])
      {
        const double delta = p.radius[e.i] + p.radius[e.j] - separation(p, d, e).norm();
        if (delta > 0.)
          f(e, k, delta);
      }
}

/// A touching pair's force at the stepper's current state: its law with the pair's tangential
/// spring as it is (no increment: dt = 0), on j (on i its opposite); d = x_j - x_i of the image.
struct PairContactForce
{
  unsigned i = 0, j = 0; ///< spheres
  Vec3     d  = Vec3::Zero();
  double   fn = 0.;
  Vec3     ft = Vec3::Zero();
  bool     sliding = false;
};
/// Every touching pair of the stepper's list (collective under MPI: it reads pairs()).
std::vector<PairContactForce> pair_contact_forces(const Particles &p, const Domain &d, const DemStepper &st);

/// The touching body pairs (a < b, each once: the sphere pairs of two clumps are one contact).
std::vector<std::pair<unsigned, unsigned>> touching_bodies(const Particles &p, const Domain &d, const DemStepper &st);

/// The state after a step that computed the virial (DemStepper::step(true)).
SphereState measure_spheres(const Particles &p, const Domain &d, const DemStepper &stepper, unsigned rattler_contacts = 4);
} // namespace softgrains
