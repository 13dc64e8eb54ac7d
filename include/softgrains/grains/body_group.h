#pragma once
// The body interface the contact layer talks to (Moreau–Jean, DESIGN.md "Time stepping").
//
// A group of bodies of one kind (rigid disks and walls now; deformable FE grains of one mesh
// template next) gives the contact layer three things per step and takes one back:
//   1. its free velocity  v_free = v_n + K^-1 h F  (K = M for rigid bodies, M + h^2 theta^2 K_t
//      for deformable ones, where the same factorisation is reused for 2. and 4.);
//   2. its compliance on a contact point: for the rows H_c of a contact, the columns
//      G_c = K^-1 H_c^T, so that the Delassus block W_cc = sum_bodies H_c G_c and a change of
//      impulse dr moves the body's velocity by G_c dr;
//   3. (2. applied during the NLGS sweeps) velocities kept in a flat array of generalised DOFs;
//   4. it takes the converged impulses back: v = v_free + K^-1 H^T r, then updates q.
// Rigid bodies have 3 DOFs and dense 3-vectors H_c, G_c (Contact::hn_a ...). A deformable
// grain's H_c touches the DOFs of one node (node side) or of one segment (two nodes), and G_c is
// a column of its condensed compliance; the NLGS kernel then updates the grain's contact-point
// velocities instead of a 3-vector. The time stepper calls only the functions below, so adding
// that group does not change the NLGS loop of rigid contacts.
#include <softgrains/contact/contact.h>

namespace softgrains
{
class BodyGroup
{
public:
  virtual ~BodyGroup() = default;
  /// v_free from v_n and the external forces of this step (and, for FE bodies, Newton's
  /// residual).
  virtual void free_velocity(double h, double theta) = 0;
  /// Fills the H rows and G columns of the body side `a` (true) or `b` of contact c.
  virtual void relation(Contact &c, bool side_a) const = 0;
  /// Positions from the end-of-step velocity: q += h ((1-theta) v_n + theta v_{n+1}).
  virtual void update_positions(double h, double theta) = 0;
};
} // namespace softgrains
