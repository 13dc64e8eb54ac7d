#pragma once
// Exact areas used by the observables.
#include <softgrains/core/types.h>

namespace softgrains
{
/// Area of the disk (centre c, radius r) inside the axis-aligned rectangle [lo, hi]; exact.
double disk_rectangle_area(const Vec2 &c, double r, const Vec2 &lo, const Vec2 &hi);
} // namespace softgrains
