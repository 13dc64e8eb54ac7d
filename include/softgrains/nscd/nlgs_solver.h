#pragma once
// Nonlinear Gauss–Seidel over the contacts (the LMGC90 reference solver).
#include <softgrains/nscd/active_set_newton.h>
#include <softgrains/nscd/contact_solver.h>

#include <memory>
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
///
/// Relaxation omega (successive over-relaxation of the projected Gauss-Seidel, as Siconos'
/// NSGS "omega"): each contact's new impulse is r + omega (r_local - r), projected back into the
/// cone (r_n >= 0, |r_t| <= mu r_n); omega = 1 is the plain NLGS and runs the unrelaxed kernel
/// (bit for bit the same as without the option). Its fixed point is the same exact solution;
/// docs/performance.md measures sweeps, time and the stable states against omega.
struct NlgsSettings
{
  double   tolerance     = 1e-5;
  double   max_tolerance = 1e-4;
  unsigned max_sweeps    = 2000;
  bool     mutual_pairs  = true; ///< false: every contact on its own (for comparisons)
  double   relaxation    = 1.;   ///< omega, in (0, 2)
  /// Rigid contacts swept colour by colour, each colour in parallel (OpenMP); results do not
  /// depend on the thread count ('Ordering = colours').
  bool     coloured      = false;
  /// 'Ordering = subdomains': the number K of parts of the contact graph (contact_partition.h),
  /// swept part by part, then the contacts between parts; under MPI each process sweeps its
  /// block of parts. The result depends on K, not on the process count. 0: another ordering.
  unsigned subdomains    = 0;
  unsigned repartition_interval = 100; ///< steps between two METIS partitions (subdomains)
  /// Method nlgs-newton: frictionless rigid contacts get a Newton correction on their active set
  /// every `newton.interval` sweeps (active_set_newton.h); with friction it is plain NLGS.
  bool                     newton = false;
  NewtonCorrectionSettings newton_settings;
};

/// Solves the contact problem u = u_free + W r with the exact local law on every contact.
/// Works on body velocities: v holds v_free + sum_c G_c r_c on entry (warm start) and on exit,
/// so each contact update costs O(1) whatever the number of contacts.
/// The frictionless kernel has no tangential arithmetic at all (effects the scene did not ask for
/// are not computed).
class NlgsSolver final : public ContactSolver
{
public:
  explicit NlgsSolver(const NlgsSettings &s) : settings_(s) {}
  SolverReport solve(std::vector<Contact> &contacts, std::vector<Vec3> &v, bool friction) const;
  /// Rigid contacts and deformable-node contacts together: node contacts read and update the
  /// grains' condensed blocks (ContactBlock::u) instead of body velocities.
  /// With a partition of more than one part, the subdomain sweep (contact_partition.h).
  SolverReport solve(std::vector<Contact> &contacts, std::vector<NodeContact> &node_contacts, std::vector<Vec3> &v,
                     std::vector<ContactBlock> &blocks, bool friction,
                     const ContactPartition *partition = nullptr) const;
  SolverReport solve(ContactProblem &p) const override
  {
    return solve(p.contacts, p.node_contacts, p.v, p.blocks, p.friction, p.partition);
  }
  unsigned subdomains() const override { return settings_.subdomains; }
  unsigned repartition_interval() const override { return settings_.repartition_interval; }
  std::string         name() const override { return settings_.newton ? "nlgs-newton" : "nlgs"; }
  double              tolerance() const override { return settings_.tolerance; }
  /// The maximum-norm tolerance keeps its ratio to the quadratic one.
  std::shared_ptr<const ContactSolver> with_tolerance(double tolerance) const override
  {
    NlgsSettings s  = settings_;
    s.max_tolerance = settings_.max_tolerance * (tolerance / settings_.tolerance);
    s.tolerance     = tolerance;
    return std::make_shared<NlgsSolver>(s);
  }
  const NlgsSettings &settings() const { return settings_; }

  /// In subsection "Contact solver": Tolerance, Maximum norm tolerance, Maximum sweeps, Mutual
  /// pairs, Ordering, Subdomains, Repartition interval, Relaxation.
  static void         declare_parameters(dealii::ParameterHandler &prm);
  static NlgsSettings parse_parameters(dealii::ParameterHandler &prm);
  static std::shared_ptr<const ContactSolver> create(dealii::ParameterHandler &prm)
  {
    return std::make_shared<NlgsSolver>(parse_parameters(prm));
  }
  /// Method nlgs-newton: the NLGS parameters and, in the same subsection, Newton correction
  /// interval, Newton corrections per solve, Newton regularisation.
  static void declare_newton_parameters(dealii::ParameterHandler &prm);
  /// Its parameters that act on node contacts of deformable grains only.
  static std::vector<std::string> node_contact_only() { return {"Contact solver/Mutual pairs"}; }
  static std::shared_ptr<const ContactSolver> create_newton(dealii::ParameterHandler &prm);

private:
  NlgsSettings settings_;
};
} // namespace softgrains
