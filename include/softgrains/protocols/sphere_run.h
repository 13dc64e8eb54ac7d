#pragma once
// What the 3D sphere protocols share: stepping a DemStepper with progress lines and SIGINT/SIGTERM
// handling, and the cosine path of a periodic box's sides (Göncü & Luding: "the boundaries were
// displaced using a cosine wave function to avoid shocks").
#include <softgrains/dem/dem_stepper.h>
#include <softgrains/dem/sphere_scene.h>

#include <chrono>
#include <functional>
#include <ostream>
#include <string>

namespace softgrains
{
class RunOutput;

/// What every sphere protocol writes first: its line in the log (code, file, then `what`), the
/// scene's lines, and the starting gas as LAMMPS data when Spheres/Write LAMMPS data asks for it.
void open_sphere_run(RunOutput &out, const RunParameters &p, const SphereScene &scene, const DemSettings &ds,
                     const std::string &what);

/// How a sphere protocol prepares its sample: the random gas compressed along a cosine to v_0 in
/// 'Preparation time', relaxed at constant volume for 'Relaxation time', with a friction of its own
/// for every pair (< 0: the materials') and the tangential springs scaled.
struct PreparationSettings
{
  double initial_fraction = 0.6;  ///< v_0
  double time             = 0.1;  ///< s: gas -> v_0
  double relaxation_time  = 0.05; ///< s at v_0
  double friction         = -1.;
  double kt_factor        = 1.;
  /// Its five parameters, in the protocol's subsection (entered by the caller); v0_doc: what
  /// 'Initial volume fraction' is for that protocol.
  static void declare_parameters(dealii::ParameterHandler &prm, const char *default_v0, const std::string &v0_doc);
  /// Parses and checks them (v_0 above the gas's volume fraction); `where` names the subsection.
  static PreparationSettings parse_parameters(dealii::ParameterHandler &prm, const RunParameters &p, const std::string &where,
                                              bool selected);
  /// The laws of the preparation: the scene's with this friction and tangential stiffness.
  ContactLaws laws(const RunParameters &p) const;
};

class SphereRun
{
public:
  /// progress_every: steps between progress lines (0: none); save: writes the rows so far (called
  /// before an interrupt is reported).
  SphereRun(DemStepper &stepper, Domain &domain, const Particles &particles, std::ostream &log, unsigned long progress_every,
            std::function<void()> save, unsigned rattler_contacts);

  /// One step (the virial computed if want_virial or a progress line is due). Throws Interrupted
  /// (not resumable) after save() when SIGINT/SIGTERM arrived.
  void step(const char *phase, bool want_virial);

  /// The box's sides (the periodic ones, all by the same factor) from scale a to b along a cosine
  /// in T seconds: rate = (ds/dt) / s at each step's midpoint. `at_step(k, n)` is asked before each
  /// step whether it wants the virial and called after it with the step done (k from 0 to n - 1).
  /// Returns n, the leg's steps.
  unsigned long cosine_leg(const char *phase, double a, double b, double T,
                  const std::function<bool(unsigned long k, unsigned long n)> &wants_virial,
                  const std::function<void(unsigned long k, unsigned long n)> &after_step);

  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }

private:
  DemStepper                           &st_;
  Domain                               &d_;
  const Particles                      &p_;
  std::ostream                         &log_;
  unsigned long                         progress_;
  std::function<void()>                 save_;
  unsigned                              rattler_contacts_;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};
} // namespace softgrains
