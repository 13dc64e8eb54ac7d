#include <softgrains/observables/geometry.h>

#include <algorithm>
#include <cmath>

namespace softgrains
{
namespace
{
// Antiderivative of sqrt(r^2 - x^2).
double chord_primitive(double x, double r)
{
  // (r - x)(r + x) rather than r^2 - x^2: exactly 0 at x = +-r even when the compiler
  // contracts to fused multiply-adds.
  x = std::clamp(x, -r, r);
  return 0.5 * (x * std::sqrt(std::max(0., (r - x) * (r + x))) + r * r * std::asin(x / r));
}

// Area of the disk (centred at the origin) in the quadrant {x <= X, y <= Y}:
// integral over x in [-r, min(X, r)] of (clamp(Y, -s, s) + s), s = sqrt(r^2 - x^2).
double quadrant_area(double X, double Y, double r)
{
  if (X <= -r || Y <= -r)
    return 0.;
  X = std::min(X, r);
  if (Y >= r)
    return 2. * (chord_primitive(X, r) - chord_primitive(-r, r));
  // Where |x| < xb = sqrt(r^2 - Y^2) the chord is cut at Y (integrand s + Y); outside it the
  // whole chord counts if Y > 0 (integrand 2 s) and nothing if Y < 0.
  const double xb = std::sqrt(std::max(0., (r - Y) * (r + Y)));
  auto         whole = [&](double a, double b) { // integral of 2 s over [a, b]
    return b > a ? 2. * (chord_primitive(b, r) - chord_primitive(a, r)) : 0.;
  };
  auto cut = [&](double a, double b) { // integral of s + Y over [a, b]
    return b > a ? chord_primitive(b, r) - chord_primitive(a, r) + Y * (b - a) : 0.;
  };
  double area = cut(-xb, std::min(X, xb));
  if (Y > 0.)
    area += whole(-r, std::min(X, -xb)) + whole(xb, X);
  return area;
}
} // namespace

double disk_rectangle_area(const Vec2 &c, double r, const Vec2 &lo, const Vec2 &hi)
{
  const Vec2 a = lo - c, b = hi - c;
  if (a.x() >= b.x() || a.y() >= b.y())
    return 0.;
  return quadrant_area(b.x(), b.y(), r) - quadrant_area(a.x(), b.y(), r) - quadrant_area(b.x(), a.y(), r) +
         quadrant_area(a.x(), a.y(), r);
}
} // namespace softgrains
