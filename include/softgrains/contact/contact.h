#pragma once
// One contact = one relation (gap and kinematics in a local frame) + one law (Signorini–Coulomb
// with the pair's mu). Between a grain `a` and a body `b` (grain or wall).
#include <softgrains/core/types.h>

namespace softgrains
{
enum class ContactStatus : std::uint8_t
{
  open,         ///< r = 0
  stick,        ///< u = 0, |r_t| <= mu r_n
  slide_plus,   ///< u_t > 0, r_t = -mu r_n
  slide_minus   ///< u_t < 0, r_t = +mu r_n
};

/// Invariants after every local solve: rn >= 0, |rt| <= mu rn.
/// The normal n points from b into a; t = (-n_y, n_x). u = (u_n, u_t) is the velocity of a
/// relative to b at the contact point in that frame, so u_n > 0 separates.
struct Contact
{
  std::uint32_t a = 0, b = 0;
  Vec2          n, t, point;
  double        gap = 0.; ///< at the start of the step (negative = penetration)
  double        mu  = 0.;

  // Relation: rows of H for each body (b's rows carry the minus sign) and the compliance
  // columns G = M^-1 H^T. The Delassus block is W = H_a G_a + H_b G_b (2x2, symmetric).
  Vec3   hn_a = Vec3::Zero(), ht_a = Vec3::Zero(), hn_b = Vec3::Zero(), ht_b = Vec3::Zero();
  Vec3   gn_a = Vec3::Zero(), gt_a = Vec3::Zero(), gn_b = Vec3::Zero(), gt_b = Vec3::Zero();
  double w_nn = 0., w_nt = 0., w_tt = 0.;
  double gap_term = 0.; ///< g~/(h theta), g~ = g_n + h (1 - theta) u_n(v_n)

  double        rn = 0., rt = 0.; ///< impulses over the step (force = r / h)
  ContactStatus status = ContactStatus::open;

  std::uint64_t key() const { return (std::uint64_t(a) << 32) | b; }
};
} // namespace softgrains
