#pragma once
// One Moreau–Jean theta-method time step; its contact problem goes to a ContactSolver.
#include <softgrains/contact/contact_detection.h>
#include <softgrains/contact/node_detection.h>
#include <softgrains/nscd/contact_block.h>
#include <softgrains/nscd/contact_partition.h>
#include <softgrains/grains/body_group.h>
#include <softgrains/nscd/contact_solver.h>
#include <softgrains/nscd/nlgs_solver.h>

#include <memory>
#include <stdexcept>
#include <softgrains/scene/scene.h>

#include <vector>

namespace softgrains
{
class BinaryOut;
class BinaryIn;

struct TimeSettings
{
  double h     = 1e-5; ///< time step, s
  double theta = 1.;   ///< theta of the Moreau–Jean scheme, in [0.5, 1]
  double alert = 0.;   ///< alert distance of the detection, m
  /// Widen a step's alert distance to 2 h v_max when the bodies move fast enough to close by
  /// more than `alert` within it (v_max: the largest body or boundary-node speed, at the step's
  /// start and after the external forces), so that no contact is missed however long the step.
  bool adaptive_alert = true;
};

/// Which iteration matrix K^ = M + h^2 theta^2 K_t the Newton loop of a step uses. Every
/// choice converges to the same state (the residual is always the exact one); they differ in
/// how often K^ is assembled and factorised (docs/accuracy_vs_cost.md).
enum class IterationMatrix
{
  every_iteration, ///< full Newton: tangent, factorisation and condensed blocks at every iteration
  once_per_step,   ///< chord: those of the step's first iteration, kept for its later iterations
  kept_across_steps ///< modified Newton: a grain's K^ is kept from step to step and refreshed only
                    ///< when its iterates stop contracting, when h changes, or at a checkpoint
};

/// Newton loop of a step with deformable grains (DESIGN.md "Time stepping").
struct NewtonSettings
{
  /// Converged when h theta max|v_{k+1} - v_k| (the position change a further iteration would
  /// make) is below tolerance x the grain diameter.
  double   tolerance      = 1e-9;
  unsigned max_iterations = 25;
  /// A step whose Newton loop fails (inverted element, no convergence) is cut in two, at most
  /// this many times in a row, before the run stops.
  unsigned max_cuts = 6;
  /// When K^ = M + h^2 theta^2 K_t is not positive definite, iterate with K^ + alpha M,
  /// alpha = 1, 4, 16, ... up to this bound, before cutting the step (0: cut at once).
  double max_shift = 0.;
  IterationMatrix matrix = IterationMatrix::every_iteration;
  /// Quasi-static runs: when a grain's K^ is not positive definite, multiply that grain's mass
  /// by 4 and divide its velocity by 4 (momentum kept, kinetic energy quartered), then retry the
  /// step at the same size; up to this factor per grain until reset_mass_boosts(), and only then
  /// cut the step (0 or 1: cut at once). docs/design.md, "Mass boost".
  double max_boost = 0.;

  /// Its parameters, in subsection "Deformable grains" (they act on the deformable grains'
  /// Newton loop; rigid disks never read them).
  static void                     declare_parameters(dealii::ParameterHandler &prm);
  static NewtonSettings           parse_parameters(dealii::ParameterHandler &prm);
  static std::vector<std::string> parameter_keys(); ///< "Deformable grains/Name" of each
};

/// Whether the detection saw every contact. A pair enters the contact problem of a step only
/// if it is within the alert distance at the step's start; a pair that closes by more than
/// that within one step meets without having been in the problem, and the next step finds it
/// penetrating. Such "missed" contacts (penetrating when first detected) are what limits the
/// step of a rigid quasi-static compaction (docs/accuracy_vs_cost.md, "Rigid compaction: time
/// step"); the next step pushes them apart again.
struct DetectionDiagnostics
{
  unsigned long steps_widened = 0;  ///< steps whose alert distance was widened (TimeSettings::adaptive_alert)
  double        max_alert     = 0.; ///< the widest alert distance used, m
  unsigned long missed_contacts = 0;  ///< contacts penetrating when first detected, over all steps
  unsigned long steps_missed    = 0;  ///< steps that had any
  double        max_missed_depth = 0.; ///< deepest such penetration, m
};

struct StepTimings
{
  double fe = 0.; ///< assembly, factorisation and condensation of deformable grains
  double detection = 0., nlgs = 0., total = 0.; ///< seconds, accumulated over steps
};

/// The rigid bodies of a Scene (disks and walls) as a BodyGroup.
class RigidBodyGroup final : public BodyGroup
{
public:
  explicit RigidBodyGroup(Scene &scene) : scene_(scene) {}
  void free_velocity(double h, double theta) override;
  void relation(Contact &c, bool side_a) const override;
  /// Rows and columns of rigid body `body` for a contact at `point` with frame (n, t), with
  /// the given sign (+1 for side a, -1 for side b).
  void rows(unsigned body, const Vec2 &point, const Vec2 &n, const Vec2 &t, double sign, Vec3 &hn, Vec3 &ht, Vec3 &gn,
            Vec3 &gt) const;
  void update_positions(double h, double theta) override;
  /// v_n, kept for the theta position update and the gap prediction.
  const std::vector<Vec3> &previous_velocity() const { return v_prev_; }

private:
  Scene            &scene_;
  std::vector<Vec3> v_prev_;
};

/// Time step (Moreau–Jean, theta-method):
///   M (v+ - v-) = h F_ext + H^T r,   q_{n+1} = q_n + h [(1-theta) v_n + theta v_{n+1}]
/// with, on every contact, Signorini at velocity level with the gap term
///   u_n + g~/(h theta) >= 0  _|_  r_n >= 0,   g~ = g_n + h (1-theta) u_n(v_n),
/// which is the discrete statement g_{n+1} >= 0. With theta < 1 a contact predicted closed
/// (g~ <= 0) takes u_n >= 0 instead (inelastic impact, no restitution), which leaves a
/// penetration of at most h (1 - theta) times the impact speed; theta = 1 has none (docs/design.md).
/// Coulomb's law on (u_t, r_t).
/// Stages: free velocity, detection, relations (H, G, W), warm start, contact solve, position update.
class MoreauJean
{
public:
  MoreauJean(Scene &scene, const TimeSettings &time, std::shared_ptr<const ContactSolver> solver,
             const NewtonSettings &newton = NewtonSettings());
  /// With the NLGS of these settings.
  MoreauJean(Scene &scene, const TimeSettings &time, const NlgsSettings &nlgs,
             const NewtonSettings &newton = NewtonSettings())
    : MoreauJean(scene, time, std::make_shared<NlgsSolver>(nlgs), newton)
  {}

  /// One step of length h (cut into halves if a deformable grain's Newton loop fails).
  SolverReport                  step();
  const std::vector<Contact> &contacts() const { return contacts_; }
  const std::vector<NodeContact> &node_contacts() const { return node_contacts_; }
  /// Newton iterations of the last step (0 without deformable grains) and step cuts so far.
  unsigned                    newton_iterations() const { return newton_its_; }
  /// h theta max|v_{k+1} - v_k| / d of each Newton iteration of the last attempt.
  const std::vector<double>  &newton_history() const { return newton_history_; }
  /// Length of the last completed (sub)step: impulses of contacts() are over this time, so
  /// forces are r / last_step_size() (it is h unless the step was cut).
  double                      last_step_size() const { return last_h_; }
  unsigned long               step_cuts() const { return cuts_; }
  /// Mass boosts so far (NewtonSettings::max_boost).
  unsigned long               mass_boosts() const { return boosts_; }
  /// Gives every boosted grain the scene's mass scale again (the compaction driver calls it at
  /// the start of each level).
  void                        reset_mass_boosts();
  double                      time() const { return t_; }
  unsigned long               steps() const { return n_steps_; }
  const TimeSettings         &settings() const { return time_; }
  const StepTimings          &timings() const { return timings_; }
  const DetectionDiagnostics &detection_diagnostics() const { return detection_diag_; }
  bool                        friction() const { return effects_.friction; }
  /// Re-reads the scene's effects after its friction changed (a protocol that prepares a sample
  /// frictionless and shears it with friction): the step then does tangential work or not.
  void                        refresh_effects() { effects_ = scene_.effects(); }
  /// The contact solver of the next steps (a protocol whose stages need other tolerances). Not
  /// part of a checkpoint: the solver is built from the parameters.
  void set_contact_solver(std::shared_ptr<const ContactSolver> solver)
  {
    if (!solver)
      throw std::logic_error("MoreauJean: no contact solver");
    solver_ = std::move(solver);
  }
  const ContactSolver &contact_solver() const { return *solver_; }
  /// Steps whose NLGS hit the sweep cap so far (reported by the drivers).
  unsigned long               capped_steps() const { return capped_; }
  unsigned long               total_sweeps() const { return total_sweeps_; }
  unsigned long               total_contact_updates() const { return total_updates_; }
  /// Newton iterations over all steps and substeps (each one assembles, factorises and
  /// condenses every deformable grain).
  unsigned long               total_newton_iterations() const { return total_newton_its_; }
  /// Assemblies and factorisations of a grain's iteration matrix, summed over the grains.
  unsigned long               total_factorisations() const { return total_factorisations_; }
  /// Wall time of this process in the MPI exchanges of the FE results (inside StepTimings::fe;
  /// 0 with one process). Not checkpointed: a resumed run counts its own.
  double                      exchange_seconds() const { return exchange_seconds_; }
  /// With the subdomain ordering (ContactSolver::subdomains() > 0): this process's wall time in
  /// the NLGS exchanges (inside StepTimings::nlgs) and in the contact partition (METIS, once per
  /// step), and the mean fraction of contacts on the interface over the steps that were split.
  /// Not checkpointed, like exchange_seconds().
  double                      nlgs_exchange_seconds() const { return nlgs_exchange_seconds_; }
  double                      partition_seconds() const { return partition_seconds_; }
  double                      mean_interface_fraction() const
  {
    return partitioned_steps_ ? interface_sum_ / double(partitioned_steps_) : 0.;
  }
  unsigned long               partitioned_steps() const { return partitioned_steps_; }
  /// Under MPI with the contact solve split: grains whose FE work moved to another process
  /// with their part (follow_parts), summed over the run. Not checkpointed.
  unsigned long               fe_moves() const { return fe_moves_; }
  /// This process's wall time moving them (the kept matrices' gather and refactorisations;
  /// inside StepTimings::fe). Not checkpointed.
  double                      fe_move_seconds() const { return fe_move_seconds_; }

  /// Checkpoint: the scene's state (bodies, deformable grains' u and v), the clock, the step
  /// subdivision, the counters and timings, and the last step's impulses (the next step's warm
  /// start), so that a resumed run repeats the uninterrupted one step for step.
  void save_state(BinaryOut &out) const;
  /// Every deformable grain's kept iteration matrix description (kept_across_steps); under MPI
  /// gathered from the grains' owners (a collective call: every process calls it).
  std::vector<DeformableGrain::KeptMatrix> kept_matrices() const;
  /// Restores what save_state wrote into a stepper built from the same parameters.
  void load_state(BinaryIn &in);

private:
  SolverReport attempt(double h);
  void       build_relations(double h);
  void       build_node_relations(double h, const std::vector<Eigen::VectorXd> &v_n);
  void       warm_start();
  /// Under MPI with the contact solve split (partition_ cut): each grain's FE work to the
  /// process that sweeps its part; a grain that changes process takes its kept matrix along
  /// (rebuilt exactly there). A collective call.
  void       follow_parts();
  /// Whether the FE owners follow the parts: under MPI, with this step's contacts cut.
  bool       fe_follows_parts() const;
  /// Each grain's FE owner: its part's process (part_process) when fe_follows_parts(), else
  /// core/parallel.h's contiguous blocks.
  std::vector<unsigned> fe_owners() const;
  /// Node-to-segment frames (n, t, xi) at the positions u + fraction h v of the grains (before
  /// the relations are built).
  void       update_segment_frames(const std::vector<Eigen::VectorXd> &v, double h, double fraction);

  Scene               &scene_;
  TimeSettings         time_;
  std::shared_ptr<const ContactSolver> solver_;
  NewtonSettings       newton_;
  Effects              effects_;
  RigidBodyGroup       rigid_;
  ContactDetector      detector_;
  std::vector<Contact> contacts_, previous_;
  std::vector<NodeContact>  node_contacts_, node_previous_;
  std::vector<ContactBlock> blocks_;
  unsigned             newton_its_ = 0;
  std::vector<double>  newton_history_;
  double               last_h_     = 0.;
  unsigned             level_      = 0; ///< current step subdivision: 2^level substeps per step
  unsigned             clean_steps_ = 0;
  int                  blocker_     = -1; ///< grain whose K^ made the last cut, -1: none
  unsigned long        cuts_       = 0;
  std::vector<double>  boost_;      ///< per deformable grain: its mass over the scene's scaled mass
  unsigned long        boosts_     = 0;
  /// After a failed attempt: the grain whose K^ was indefinite made heavier (if allowed);
  /// true if the step should be retried at the same size.
  bool                 boost_blocker();
  double               t_ = 0.;
  unsigned long        n_steps_ = 0, capped_ = 0, total_sweeps_ = 0, total_updates_ = 0, total_newton_its_ = 0;
  unsigned long        total_factorisations_ = 0;
  double               exchange_seconds_     = 0.;
  ContactPartition     partition_;
  unsigned long        next_partition_step_ = 0; ///< the step at which the bodies' parts are computed anew
  double               nlgs_exchange_seconds_ = 0., partition_seconds_ = 0., interface_sum_ = 0.;
  unsigned long        partitioned_steps_     = 0;
  /// Each grain's process for the FE work (core/parallel.h's contiguous blocks until the first
  /// split contact solve, then the process of its part: follow_parts).
  std::vector<unsigned> fe_owner_;
  unsigned long        fe_moves_ = 0;
  double               fe_move_seconds_ = 0.;
  StepTimings          timings_;
  DetectionDiagnostics detection_diag_;
};
} // namespace softgrains
