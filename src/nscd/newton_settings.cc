// NewtonSettings' parameters (subsection Deformable grains): the Newton loop of a step with
// deformable grains declares and parses its own entries.
#include <softgrains/nscd/moreau_jean.h>

#include <deal.II/base/parameter_handler.h>

namespace softgrains
{
namespace Patterns = dealii::Patterns;

void NewtonSettings::declare_parameters(dealii::ParameterHandler &prm)
{
  prm.enter_subsection("Deformable grains");
  prm.declare_entry("Newton tolerance", "1e-7", Patterns::Double(0.),
                    "Newton stops when h theta max|dv| (the position change of one more iteration) is below this "
                    "times the grain diameter [-].");
  prm.declare_entry("Newton maximum iterations", "30", Patterns::Integer(1), "Per step; then the step is cut.");
  prm.declare_entry("Maximum step cuts", "8", Patterns::Integer(0),
                    "A failing step (inverted element, Newton not converging, K^ not positive definite) is halved at "
                    "most this many times in a row before the run stops with a message.");
  prm.declare_entry("Maximum mass shift", "0", Patterns::Double(0.),
                    "When M + h^2 theta^2 K_t is not positive definite, Newton first iterates with the modified matrix "
                    "K^ + alpha M, alpha = 1, 4, 16, ... up to this value [-], and cuts the step only if that fails. "
                    "0 = cut at once. Converges to the same state (docs/design.md); faster under sudden pressure steps, "
                    "slower on slow ramps (docs/accuracy_vs_cost.md).");
  prm.declare_entry("Maximum mass boost", "0", Patterns::Double(0.),
                    "Quasi-static runs (compaction): when a grain's M + h^2 theta^2 K_t is not positive definite, that "
                    "grain's mass is multiplied by 4 and its velocity divided by 4 (momentum kept, kinetic energy "
                    "quartered) and the step retried at the same size, up to this factor per grain and pressure level "
                    "(calibration: increment) [-]; only then is the step cut. 0 = cut at once. The stable states are static, masses do not enter "
                    "them (docs/design.md, \"Mass boost\"; docs/accuracy_vs_cost.md).");
  prm.declare_entry("Iteration matrix", "every iteration",
                    Patterns::Selection("every iteration|once per step|kept across steps"),
                    "every iteration: full Newton (tangent, factorisation and condensed contact blocks refreshed at "
                    "each iteration). once per step: those of the step's first iteration are kept (chord method; "
                    "each later iteration assembles the internal force only). kept across steps: each grain keeps "
                    "its factorisation from step to step and refreshes it only when its Newton iterates stop "
                    "contracting (by 4x per iteration), when the step size changes, or at a checkpoint. The same "
                    "tolerance decides convergence in all three (docs/accuracy_vs_cost.md).");
  prm.leave_subsection();
}

NewtonSettings NewtonSettings::parse_parameters(dealii::ParameterHandler &prm)
{
  NewtonSettings n;
  prm.enter_subsection("Deformable grains");
  n.tolerance      = prm.get_double("Newton tolerance");
  n.max_iterations = prm.get_integer("Newton maximum iterations");
  n.max_cuts       = prm.get_integer("Maximum step cuts");
  n.max_shift      = prm.get_double("Maximum mass shift");
  n.max_boost      = prm.get_double("Maximum mass boost");
  const std::string m = prm.get("Iteration matrix");
  n.matrix = m == "once per step"     ? IterationMatrix::once_per_step :
             m == "kept across steps" ? IterationMatrix::kept_across_steps :
                                        IterationMatrix::every_iteration;
  prm.leave_subsection();
  return n;
}

std::vector<std::string> NewtonSettings::parameter_keys()
{
  return {"Deformable grains/Newton tolerance",   "Deformable grains/Newton maximum iterations",
          "Deformable grains/Maximum step cuts",  "Deformable grains/Maximum mass shift",
          "Deformable grains/Maximum mass boost", "Deformable grains/Iteration matrix"};
}
} // namespace softgrains
