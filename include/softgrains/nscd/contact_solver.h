#pragma once
// The contact problem of one time step and the interface of the methods that solve it.
// ASPECT-style: one small interface, implementations registered by name (`Contact solver/Method`),
// each declaring and parsing its own parameters; io/ only calls the two functions at the end.
#include <softgrains/contact/contact.h>
#include <softgrains/contact/node_contact.h>
#include <softgrains/nscd/contact_block.h>

#include <memory>
#include <string>
#include <vector>

namespace dealii
{
class ParameterHandler;
}

namespace softgrains
{
/// How a solve went. The convergence measure is the same for every method (nlgs_solver.h):
/// the change an exact local solve makes to each contact, in the quadratic norm
/// ||dr||_2 / ||r||_2 and the maximum norm max_c |dr_c| / (||r||_1 / N_active).
struct SolverReport
{
  unsigned sweeps    = 0; ///< iterations of the method (NLGS: sweeps over all contacts)
  double   quad_norm = 0.;
  double   max_norm  = 0.;
  bool     converged = true; ///< false: stopped at the iteration cap (counted and reported by the drivers)
  double   exchange_seconds = 0.; ///< of the solve's wall time, the MPI exchanges (subdomain ordering)
};

struct ContactPartition;

/// One step's contact problem: u = u_free + W r on every contact with the exact
/// Signorini-Coulomb law. The state is kept consistent with the impulses: v holds the rigid
/// bodies' v_free + sum_c G_c r_c, each ContactBlock its u = H v_free + W r (on entry: the warm
/// start; on exit: the solution).
struct ContactProblem
{
  std::vector<Contact>      &contacts;
  std::vector<NodeContact>  &node_contacts;
  std::vector<Vec3>         &v;
  std::vector<ContactBlock> &blocks;
  bool                       friction; ///< false: frictionless kernels (no tangential work at all)
  /// The parts of these contacts (contact_partition.h) for a solver with subdomains() > 0; null
  /// or one part: the whole problem in list order on every process. With a partition under MPI,
  /// a block's u is up to date on exit only on the process of the grain's part (r, the impulses
  /// and v everywhere).
  const ContactPartition *partition = nullptr;
};

class ContactSolver
{
public:
  virtual ~ContactSolver() = default;
  /// Throws NumericalError on a non-finite impulse; an unconverged solve is reported, not thrown.
  virtual SolverReport solve(ContactProblem &problem) const = 0;
  virtual std::string  name() const = 0;
  /// The stopping tolerance in the quadratic norm (for summaries).
  virtual double tolerance() const = 0;
  /// The same method stopping at `tolerance` in the quadratic norm, its other stopping criteria
  /// scaled by the same factor (a protocol that needs one stage solved tighter than another).
  virtual std::shared_ptr<const ContactSolver> with_tolerance(double tolerance) const = 0;
  /// The number of parts of the contact graph the method sweeps in (a ContactPartition, which
  /// the caller computes once per contact set and passes in ContactProblem::partition; under MPI
  /// each process sweeps its block of parts); 0: the method takes no partition.
  virtual unsigned subdomains() const { return 0; }
  /// With subdomains: the steps between two partitions of the bodies (the caller classifies each
  /// step's contacts under the last one in between).
  virtual unsigned repartition_interval() const { return 1; }
};

/// The registered methods, by their `Method` name.
std::vector<std::string> contact_solver_names();

/// Declares subsection "Contact solver": `Method` and every method's parameters.
void declare_contact_solver_parameters(dealii::ParameterHandler &prm);

/// The method selected in subsection "Contact solver", built from its parameters. Throws
/// InputError("subsection Contact solver, parameter 'X': <what is valid>") for invalid values.
std::shared_ptr<const ContactSolver> parse_contact_solver(dealii::ParameterHandler &prm);
} // namespace softgrains
