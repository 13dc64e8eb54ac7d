#include <softgrains/nscd/contact_solver.h>
#include <softgrains/nscd/nlgs_solver.h>

#include <deal.II/base/parameter_handler.h>

namespace softgrains
{
namespace
{
/// The registry: a method's name, its parameter declarations and its factory. Adding a method
/// is one line here (an explicit table rather than static registration objects, which a
/// static library may drop at link time).
struct Method
{
  const char *name;
  void (*declare)(dealii::ParameterHandler &);
  std::shared_ptr<const ContactSolver> (*create)(dealii::ParameterHandler &);
};

const Method methods[] = {
  {"nlgs", &NlgsSolver::declare_parameters, &NlgsSolver::create},
  {"nlgs-newton", &NlgsSolver::declare_newton_parameters, &NlgsSolver::create_newton},
};
} // namespace

std::vector<std::string> contact_solver_names()
{
  std::vector<std::string> names;
  for (const Method &m : methods)
    names.emplace_back(m.name);
  return names;
}

void declare_contact_solver_parameters(dealii::ParameterHandler &prm)
{
  std::string pattern;
  for (const Method &m : methods)
    pattern += (pattern.empty() ? "" : "|") + std::string(m.name);
  prm.enter_subsection("Contact solver");
  prm.declare_entry("Method", methods[0].name, dealii::Patterns::Selection(pattern),
                    "The contact solver: nlgs = nonlinear Gauss-Seidel over the contacts with the exact local "
                    "Signorini-Coulomb law (the LMGC90 reference); nlgs-newton = the same with a Newton "
                    "correction of the frictionless rigid contacts on their active set every few sweeps (fewer "
                    "sweeps for large frictionless packings; with friction it is nlgs). docs/design.md, "
                    "\"The contact solver\".");
  for (const Method &m : methods)
    m.declare(prm);
  prm.leave_subsection();
}

std::shared_ptr<const ContactSolver> parse_contact_solver(dealii::ParameterHandler &prm)
{
  prm.enter_subsection("Contact solver");
  const std::string name = prm.get("Method");
  for (const Method &m : methods)
    if (name == m.name)
      {
        std::shared_ptr<const ContactSolver> s;
        try
          {
            s = m.create(prm);
          }
        catch (...)
          {
            prm.leave_subsection();
            throw;
          }
        prm.leave_subsection();
        return s;
      }
  prm.leave_subsection();
  throw InputError("subsection Contact solver, parameter 'Method': unknown method '" + name + "'");
}
} // namespace softgrains
