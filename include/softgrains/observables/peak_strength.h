#pragma once
// The peak friction angle predicted from the contact network (Jerves & Galindo-Torres, seed
// 004): per inner contact alpha the branch angle delta, the geometric factor k and the local
// strength sin(Phi_lim^alpha) (Eq. 8, Eq. 11 for the load direction), and the packing's
// <sin(Phi_lim)> (Eq. 12). Rigid disks only (the branch vector joins the centres).
#include <softgrains/contact/contact.h>
#include <softgrains/scene/scene.h>

#include <vector>

namespace softgrains
{
/// Eq. 8 (major stress Lambda_1 along y) for a contact at branch angle delta in [0, pi/2]:
///   sin* = ((k - 1) - (k + 1)[cos 2d - mu sin 2d]) / ((k + 1) - (k - 1)[cos 2d - mu sin 2d]),
/// clamped to [0, 1] as Eq. 11 says. With k = 1 it is Rowe's regular-packing result (Eq. 2).
double sin_phi_lim(double delta, double k, double mu);

struct ContactStrength
{
  unsigned a = 0, b = 0;     ///< the two grains
  double   delta = 0.;       ///< branch angle from the x axis, folded into [0, pi/2] (the box's mirror symmetry)
  double   k     = 0.;       ///< k^alpha = k_2 / k_1 = (L_2 / L_1) |cot delta| (L_1: the side Lambda_1 acts on)
  double   mu    = 0.;       ///< the pair's friction coefficient (0 when it fails by rolling)
  bool     sliding = true;   ///< both grains have >= 2 inner force-carrying contacts (Sec. 2.2.1); else rolling
  double   sin_phi_lim = 0.; ///< Eq. 8 / 11
};

struct PeakStrength
{
  std::vector<ContactStrength> contacts; ///< the inner force-carrying contacts, sorted by delta
  double   mean_sin_phi_lim = 0.;        ///< Eq. 12 (trapezoid rule over delta; the plain mean if all delta are equal)
  unsigned n_sliding = 0, n_rolling = 0;
};

/// The inner contacts (grain-grain, normal impulse above force_threshold times the mean) of the
/// state in the box [lo, hi]; load_along_y: Lambda_1 parallel to y (the biaxial protocol's axial
/// load; Eq. 11's lower line), else parallel to x (the upper line: the same with the packing
/// turned by 90 degrees).
PeakStrength peak_strength(const Scene &scene, const std::vector<Contact> &contacts, const Vec2 &lo, const Vec2 &hi,
                           bool load_along_y, double force_threshold);
} // namespace softgrains
