#pragma once
// Nonlinear Gauss–Seidel over the contacts (the LMGC90 reference solver).
#include <softgrains/contact/contact.h>
#include <softgrains/contact/node_contact.h>
#include <softgrains/nscd/contact_block.h>

#include <vector>

namespace softgrains
{
/// Convergence criterion, evaluated after every sweep on the impulse changes dr of the sweep:
///   quadratic norm  e_quad = ||dr||_2 / ||r||_2
///   maximum norm    e_max  = max_c |dr_c| / (||r||_1 / N_active)
/// The sweep loop stops when e_quad <= tolerance and e_max <= max_tolerance. The maximum norm
/// measures each contact against the mean impulse rather than its own, so a contact that has
/// just closed (r went from 0 to a finite value) keeps the loop going until it has settled.
/// Without friction, a mutual node-to-segment pair (NodeContact::mate) is solved as one 2x2
/// problem (docs/design.md, "Mutual node-to-segment pairs").
struct NlgsSettings
{
  double   tolerance     = 1e-5;
  double   max_tolerance = 1e-4;
  unsigned max_sweeps    = 2000;
  bool     mutual_pairs  = true; ///< false: every contact on its own (for comparisons)
};

struct NlgsReport
{
  unsigned sweeps    = 0;
  double   quad_norm = 0.;
  double   max_norm  = 0.;
  bool     converged = true;
};

/// Solves the contact problem u = u_free + W r with the exact local law on every contact.
/// Works on body velocities: v holds v_free + sum_c G_c r_c on entry (warm start) and on exit,
/// so each contact update costs O(1) whatever the number of contacts.
/// The frictionless kernel has no tangential arithmetic at all (effects the scene did not ask for
/// are not computed).
class NlgsSolver
{
public:
  explicit NlgsSolver(const NlgsSettings &s) : settings_(s) {}
  NlgsReport solve(std::vector<Contact> &contacts, std::vector<Vec3> &v, bool friction) const;
  /// Rigid contacts and deformable-node contacts together: node contacts read and update the
  /// grains' condensed blocks (ContactBlock::u) instead of body velocities.
  NlgsReport solve(std::vector<Contact> &contacts, std::vector<NodeContact> &node_contacts, std::vector<Vec3> &v,
                   std::vector<ContactBlock> &blocks, bool friction) const;
  const NlgsSettings &settings() const { return settings_; }

private:
  NlgsSettings settings_;
};
} // namespace softgrains
