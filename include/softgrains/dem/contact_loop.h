#pragma once
// The pair loop of a contact law, compiled per law: the contact kinematics of two spheres (of
// plain spheres or clumps), the law's force, and its application to both bodies. Included by the
// translation units that define laws only.
#include <softgrains/dem/contact_law.h>
#include <softgrains/dem/domain.h>
#include <softgrains/dem/neighbour_list.h>
#include <softgrains/dem/particles.h>

#include <cmath>

namespace softgrains
{
/// Rotates a tangential spring into the plane normal to n, keeping its length (the pair's frame
/// turns with the pair; Luding 2008, Sec. 2.2: the spring must stay tangential).
[[gnu::always_inline]] inline void rotate_into_tangent_plane(Vec3 &xi, const Vec3 &n)
{
  const double len2 = xi.squaredNorm();
  if (len2 == 0.)
    return;
  xi -= xi.dot(n) * n;
  const double now2 = xi.squaredNorm();
  // sqrt(f) = (1 + f)/2 - (f - 1)^2/8 + ...: the normal turns by theta ~ omega dt per step, so
  // f - 1 ~ theta^2 and the first-order form is exact to theta^4 (one division, no square root).
  if (now2 > 0.)
    {
      const double f = len2 / now2;
      xi *= f < 1.1 ? 0.5 * (1. + f) : std::sqrt(f);
    }
}

/// The contact of a listed pair: false when the spheres do not touch; else c (all but dt), the
/// separation d = x_j - x_i (of the pair's image) and the branches from the bodies' centres of
/// mass to the contact point x_i + (R_i - delta/2) n. single: every body is one sphere at its
/// centre; deforming: the box's strain rate adds its affine velocity rate ∘ d.
[[gnu::always_inline]] inline bool pair_contact_point(const Particles &p, const Domain &dom, const PairEntry &e, bool single,
                                                      bool deforming, ContactPoint &c, Vec3 &d, Vec3 &bri, Vec3 &brj)
{
  const unsigned i = e.i, j = e.j;
  d = p.sphere_x[j] - p.sphere_x[i];
  if (e.shift[0] | e.shift[1] | e.shift[2])
    for (int k = 0; k < 3; ++k)
      d[k] += e.shift[k] * dom.L[k];
  const double Ri = p.radius[i], Rj = p.radius[j], touch = Ri + Rj, r2 = d.squaredNorm();
  if (r2 >= touch * touch)
    return false;
  const double r = std::sqrt(r2);
  c.n            = d / r;
  c.delta        = touch - r;
  const unsigned bi = single ? i : p.body[i], bj = single ? j : p.body[j];
  const double   ai = Ri - 0.5 * c.delta, aj = Rj - 0.5 * c.delta;
  bri = ai * c.n;
  brj = -aj * c.n;
  if (!single)
    {
      bri += p.sphere_x[i] - p.x[bi];
      brj += p.sphere_x[j] - p.x[bj];
    }
  Vec3 vrel = p.v[bj] + p.omega[bj].cross(brj) - p.v[bi] - p.omega[bi].cross(bri);
  if (deforming)
    vrel += dom.rate.cwiseProduct(d);
  c.vn    = vrel.dot(c.n);
  c.vt    = vrel - c.vn * c.n;
  c.m_eff = p.mass[bi] * p.mass[bj] / (p.mass[bi] + p.mass[bj]);
  c.R_eff = Ri * Rj / touch;
  return true;
}

/// Law provides `ContactForce force_inline(unsigned pair, const ContactPoint &, Vec3 &xi) const`,
/// marked always_inline: in the shared library GCC otherwise calls it through the PLT (measured:
/// 24 % of a frictional run in the call itself, 2026-12-24).
template <class Law>
class ContactLawLoop : public ContactLaw
{
public:
  std::shared_ptr<ContactLaw> clone() const override { return std::make_shared<Law>(static_cast<const Law &>(*this)); }

  ContactForce force(unsigned pair, const ContactPoint &c, Vec3 &xi) const override
  {
    return static_cast<const Law &>(*this).force_inline(pair, c, xi);
  }

  void add_pair_forces(std::vector<PairEntry> &pairs, const PairForceTarget &t) const override
  {
    const Law       &law = static_cast<const Law &>(*this);
    const Particles &p   = *t.particles;
    const Domain    &dom = *t.domain;
    const bool       single = p.all_single_spheres(), deforming = dom.deforming();
    const unsigned   nm1 = n_pair_materials_;
    std::vector<Vec3> &F = *t.force, &T = *t.torque;
    Mat3              *virial = t.virial ? t.virial->data() : nullptr;
    ContactPoint       c;
    c.dt = t.dt;
    for (PairEntry &e : pairs)
      {
        const unsigned i = e.i, j = e.j;
        Vec3           d, bri, brj;
        if (!pair_contact_point(p, dom, e, single, deforming, c, d, bri, brj))
          {
            e.xi.setZero();
            e.sliding = 0;
            continue;
          }
        const unsigned bi = single ? i : p.body[i], bj = single ? j : p.body[j];
        rotate_into_tangent_plane(e.xi, c.n);
        const unsigned     pair = p.material[i] * nm1 + p.material[j];
        const ContactForce f    = law.force_inline(pair, c, e.xi);
        e.sliding               = f.sliding;
        const Vec3 fj           = f.fn * c.n + f.ft;
        F[bj] += fj;
        F[bi] -= fj;
        T[bj] += brj.cross(fj);
        T[bi] -= bri.cross(fj);
        if (virial)
          virial[t.chunk_of[bi]].noalias() += fj * d.transpose();
      }
  }

protected:
  unsigned n_pair_materials_ = 1; ///< n + 1: the row length of the pair table
};
} // namespace softgrains
