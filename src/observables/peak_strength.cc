#include <softgrains/observables/peak_strength.h>

#include <algorithm>
#include <cmath>

namespace softgrains
{
double sin_phi_lim(double delta, double k, double mu)
{
  // Jerves & Galindo-Torres, Eq. 8 (and the clamping of Eq. 11).
  const double c = std::cos(2. * delta) - mu * std::sin(2. * delta);
  // k -> infinity (a branch vector along x under a vertical load): the limit (1 - c) / (1 + c).
  const double s = std::isfinite(k) ? ((k - 1.) - (k + 1.) * c) / ((k + 1.) - (k - 1.) * c) : (1. - c) / (1. + c);
  return std::isfinite(s) ? std::clamp(s, 0., 1.) : 1.;
}

PeakStrength peak_strength(const Scene &scene, const std::vector<Contact> &contacts, const Vec2 &lo, const Vec2 &hi,
                           bool load_along_y, double force_threshold)
{
  PeakStrength out;
  // Force-carrying inner contacts: grain-grain with r_n above the threshold times the mean.
  double   mean = 0.;
  unsigned n    = 0;
  for (const Contact &c : contacts)
    if (!scene.is_wall(c.b) && c.rn > 0.)
      mean += c.rn, ++n;
  if (n == 0)
    return out;
  mean /= n;
  std::vector<const Contact *> inner;
  std::vector<unsigned>        count(scene.n_grains(), 0);
  for (const Contact &c : contacts)
    if (!scene.is_wall(c.b) && c.rn > force_threshold * mean)
      {
        inner.push_back(&c);
        ++count[c.a], ++count[c.b];
      }
  // Lambda_1 along y: L_1 = the width (top and bottom walls), L_2 = the height. Along x the
  // packing is turned by 90 degrees: delta -> pi/2 - delta and the sides swap (Eq. 11, upper).
  const double W = hi.x() - lo.x(), H = hi.y() - lo.y();
  const double L1 = load_along_y ? W : H, L2 = load_along_y ? H : W;
  for (const Contact *c : inner)
    {
      const Vec2 d = scene.position(c->a) - scene.position(c->b);
      double     delta = std::atan2(std::abs(d.y()), std::abs(d.x())); // folded into [0, pi/2]
      if (!load_along_y)
        delta = 0.5 * M_PI - delta;
      ContactStrength s;
      s.a       = c->a;
      s.b       = c->b;
      s.delta   = delta;
      s.k       = (L2 / L1) * (std::sin(delta) > 0. ? std::cos(delta) / std::sin(delta) : HUGE_VAL);
      s.sliding = count[c->a] >= 2 && count[c->b] >= 2;
      // Rolling: mu drops out of Eq. 8 (Sec. 2.2.1). The printed Eq. 9 has another denominator,
      // (k - 1) + (k + 1) cos 2 delta, which does not follow from Eq. 8 at mu = 0; we use Eq. 8.
      s.mu          = s.sliding ? c->mu : 0.;
      s.sin_phi_lim = sin_phi_lim(delta, s.k, s.mu);
      (s.sliding ? out.n_sliding : out.n_rolling)++;
      out.contacts.push_back(s);
    }
  std::sort(out.contacts.begin(), out.contacts.end(),
            [](const ContactStrength &x, const ContactStrength &y) { return x.delta < y.delta; });
  const auto  &v     = out.contacts;
  const double range = v.empty() ? 0. : v.back().delta - v.front().delta;
  if (v.empty())
    return out;
  if (range <= 1e-12)
    {
      for (const ContactStrength &s : v)
        out.mean_sin_phi_lim += s.sin_phi_lim / v.size();
      return out;
    }
  // Eq. 12: the trapezoid rule over the contacts sorted by delta.
  for (std::size_t a = 0; a + 1 < v.size(); ++a)
    out.mean_sin_phi_lim += (v[a].sin_phi_lim + v[a + 1].sin_phi_lim) * (v[a + 1].delta - v[a].delta);
  out.mean_sin_phi_lim /= 2. * range;
  return out;
}
} // namespace softgrains
