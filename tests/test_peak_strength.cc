// The contact-network prediction of the peak friction angle (Jerves & Galindo-Torres, seed 004;
// observables/peak_strength.h) against references computed independently:
//   - with k = 1 Eq. 8 is Rowe's (1962) regular-packing stress ratio, Lambda_1/Lambda_2 =
//     cot(alpha - phi_mu) cot(alpha), alpha = pi/2 - delta, turned into sin(Phi) by Eq. 7
//     (derived separately in the paper, Eq. 2); to round-off;
//   - a hand-built rhombus of four equal disks (branch angle 60 degrees, box 4R x (2 sqrt 3 + 2)R)
//     gives the value worked out by hand from Eq. 8, 11, 12: k = (3 + sqrt 3)/6,
//     cos 2d - mu sin 2d = -(2 + sqrt 3)/4 at mu = 1/2; a fifth disk touching one of them only
//     fails by rolling (mu dropped);
//   - the load along x equals the load along y on the packing turned by 90 degrees.
#include <softgrains/observables/peak_strength.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace softgrains;

TEST(PeakStrength, RegularPackingIsRowe)
{
  for (double deg = 5.; deg < 89.; deg += 7.)
    for (double mu : {0., 0.1, 0.3, 0.7})
      {
        const double delta = deg * M_PI / 180., alpha = 0.5 * M_PI - delta, phi_mu = std::atan(mu);
        const double R     = 1. / std::tan(alpha - phi_mu) / std::tan(alpha);
        double       rowe  = (R - 1.) / (R + 1.);
        if (alpha - phi_mu <= 0.) // the contact cannot fail: Lambda_1/Lambda_2 unbounded
          rowe = 1.;
        rowe = std::clamp(rowe, 0., 1.);
        EXPECT_NEAR(sin_phi_lim(delta, 1., mu), rowe, 1e-12) << "delta " << deg << " deg, mu " << mu;
      }
}

namespace
{
Contact touching(unsigned a, unsigned b, double mu)
{
  Contact c;
  c.a  = a;
  c.b  = b;
  c.rn = 1e-6;
  c.mu = mu;
  return c;
}
} // namespace

TEST(PeakStrength, FourDiskRhombusByHand)
{
  const double R = 1e-3, a = std::sqrt(3.) * R, b = R; // |branch| = 2R, delta = 60 degrees
  Scene        s;
  s.materials = MaterialTable({Material{1000., 0.5}}, FrictionRule::geometric, 0.);
  s.add_grain(0, Vec2(-b, 0.), R, 0); // left
  s.add_grain(1, Vec2(0., a), R, 0);  // top
  s.add_grain(2, Vec2(b, 0.), R, 0);  // right
  s.add_grain(3, Vec2(0., -a), R, 0); // bottom
  s.add_grain(4, Vec2(-b - 2. * R, 0.), R, 0); // touches the left disk only: rolls
  s.finalize();
  const std::vector<Contact> contacts = {touching(1, 0, 0.5), touching(2, 1, 0.5), touching(3, 2, 0.5), touching(0, 3, 0.5),
                                         touching(4, 0, 0.5)};
  const Vec2 lo(-b - R, -a - R), hi(b + R, a + R); // the rhombus's box, 4R x (2 sqrt 3 + 2) R
  const PeakStrength ps = peak_strength(s, contacts, lo, hi, true, 1e-6);
  ASSERT_EQ(ps.contacts.size(), 5u);
  EXPECT_EQ(ps.n_sliding, 4u);
  EXPECT_EQ(ps.n_rolling, 1u);
  // By hand: k = (H/W) cot 60 = ((2 sqrt 3 + 2)/4) / sqrt 3 = (3 + sqrt 3)/6; c = cos 120 - (1/2) sin 120.
  const double k = (3. + std::sqrt(3.)) / 6., c = -(2. + std::sqrt(3.)) / 4.;
  const double by_hand = ((k - 1.) - (k + 1.) * c) / ((k + 1.) - (k - 1.) * c); // 0.915819...
  // The rolling contact (along x, delta = 0): k -> infinity, mu dropped: (1 - cos 0)/(1 + cos 0) = 0.
  for (const ContactStrength &cs : ps.contacts)
    if (cs.sliding)
      {
        EXPECT_NEAR(cs.delta, M_PI / 3., 1e-12);
        EXPECT_NEAR(cs.k, k, 1e-12);
        EXPECT_NEAR(cs.sin_phi_lim, by_hand, 1e-12);
      }
    else
      {
        EXPECT_NEAR(cs.delta, 0., 1e-12);
        EXPECT_EQ(cs.mu, 0.);
        EXPECT_NEAR(cs.sin_phi_lim, 0., 1e-12);
      }
  // Eq. 12 over delta = 0 (one contact, 0) and pi/3 (four, by_hand): the trapezoid gives the
  // mean of the two ends over the interval.
  EXPECT_NEAR(ps.mean_sin_phi_lim, 0.5 * (0. + by_hand), 1e-12);
  EXPECT_NEAR(by_hand, 0.915819, 1e-6);
}

TEST(PeakStrength, LoadAlongXIsTheTurnedPacking)
{
  const double R = 1e-3;
  Scene        s, t; // t: s turned by 90 degrees, (x, y) -> (-y, x)
  s.materials = t.materials = MaterialTable({Material{1000., 0.4}}, FrictionRule::geometric, 0.);
  const Vec2 x[3] = {Vec2(0., 0.), Vec2(1.6 * R, 1.2 * R), Vec2(3.2 * R, 0.)};
  for (unsigned i = 0; i < 3; ++i)
    s.add_grain(i, x[i], R, 0), t.add_grain(i, Vec2(-x[i].y(), x[i].x()), R, 0);
  s.finalize(), t.finalize();
  // Three contacts (the third a hand-made long-range one along x), so that every grain has two
  // and each contact slides with its mu.
  const std::vector<Contact> c = {touching(1, 0, 0.4), touching(2, 1, 0.4), touching(2, 0, 0.4)};
  const PeakStrength a = peak_strength(s, c, Vec2(-R, -R), Vec2(4.2 * R, 2.2 * R), false, 1e-6);
  const PeakStrength b = peak_strength(t, c, Vec2(-2.2 * R, -R), Vec2(R, 4.2 * R), true, 1e-6);
  ASSERT_EQ(a.contacts.size(), 3u);
  EXPECT_EQ(a.n_sliding, 3u);
  EXPECT_NEAR(a.mean_sin_phi_lim, b.mean_sin_phi_lim, 1e-12);
  EXPECT_GT(a.mean_sin_phi_lim, 0.);
  for (unsigned k = 0; k < 3; ++k)
    EXPECT_NEAR(a.contacts[k].sin_phi_lim, b.contacts[k].sin_phi_lim, 1e-12);
}
