#pragma once
// A deformable grain: total-Lagrangian plane-strain neo-Hookean body on a shared mesh template.
#include <softgrains/grains/mesh_template.h>
#include <softgrains/grains/neo_hookean.h>

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <memory>
#include <string>

namespace softgrains
{
/// Holds a factorisation object that cannot be copied: a copy starts empty (the copied grain
/// refactorises at its next Newton iteration, as any grain does).
template <class T>
class FreshOnCopy
{
public:
  FreshOnCopy() : p_(std::make_unique<T>()) {}
  FreshOnCopy(const FreshOnCopy &) : p_(std::make_unique<T>()) {}
  FreshOnCopy(FreshOnCopy &&) noexcept = default;
  FreshOnCopy &operator=(const FreshOnCopy &)
  {
    p_ = std::make_unique<T>();
    return *this;
  }
  FreshOnCopy &operator=(FreshOnCopy &&) noexcept = default;
  T       &operator*() { return *p_; }
  const T &operator*() const { return *p_; }
  T       *operator->() { return p_.get(); }
  const T *operator->() const { return p_.get(); }

private:
  std::unique_ptr<T> p_;
};

/// How the Moreau–Jean iteration matrix K^ = M + h^2 theta^2 K_t is factorised.
enum class Factorisation
{
  dense, ///< Eigen LLT: small templates
  sparse, ///< Eigen SimplicialLDLT, pattern analysed once per grain: large templates
  mumps   ///< PETSc + MUMPS on all processes together (DistributedFactorisation): one large grain
};

/// Dense up to `dense_up_to` DOFs, sparse above, MUMPS from `mumps_from` DOFs (0: never)
/// (measured crossovers: docs/performance.md).
inline Factorisation choose_factorisation(unsigned n_dofs, unsigned dense_up_to = 100, unsigned mumps_from = 0)
{
  if (mumps_from > 0 && n_dofs >= mumps_from)
    return Factorisation::mumps;
  return n_dofs <= dense_up_to ? Factorisation::dense : Factorisation::sparse;
}

/// For the log: how K^ is factorised.
inline const char *factorisation_name(Factorisation f)
{
  return f == Factorisation::dense ? "dense LLT (Eigen)" : f == Factorisation::sparse ? "sparse LDLT (Eigen)" :
                                                                                          "MUMPS (PETSc), on all processes";
}

class DistributedFactorisation;

/// State: displacement u and velocity v of every node (2 per node, x then y), relative to the
/// reference configuration X = centre + s X_template, s = R * area_scale.
/// Invariants: J > 0 at every quadrature point of an accepted state (checked by evaluate()).
class DeformableGrain
{
public:
  /// `orientation`: angle [rad] by which the template is turned in the reference
  /// configuration.
  DeformableGrain(std::shared_ptr<const MeshTemplate> mesh, std::uint64_t id, const Vec2 &centre, double radius,
                  unsigned material, const NeoHookean &law, double density, Factorisation factorisation,
                  double orientation = 0.);

  const MeshTemplate &mesh() const { return *mesh_; }
  std::uint64_t       id() const { return id_; }
  unsigned            material() const { return material_; }
  double              radius() const { return radius_; }
  unsigned            n_dofs() const { return mesh_->n_dofs(); }
  Factorisation       factorisation() const { return factorisation_; }
  /// Whether all processes work on this grain together (its factorisation is distributed):
  /// then every call that factorises or solves is collective, made by all in the same order.
  bool                distributed() const { return factorisation_ == Factorisation::mumps; }
  double              mass() const { return mass_total_; }
  /// The density times s (Scene::set_mass_scale); a kept iteration matrix is dropped, since
  /// K^ = M + h^2 theta^2 K_t changes with M.
  void                set_mass_scale(double s);
  Vec2                reference(unsigned a) const { return centre0_ + scale_ * (Q_ * mesh_->X[a]); }
  Vec2                position(unsigned a) const { return reference(a) + u.segment<2>(2 * a); }
  Vec2                velocity(unsigned a) const { return v.segment<2>(2 * a); }

  Eigen::VectorXd u, v;

  struct Evaluation
  {
    double energy = 0.;
    double J_min = 0., J_max = 0.; ///< pointwise, over the quadrature points
    double area = 0.;              ///< current area = sum of cell areas
    bool   inverted = false;       ///< some J <= 0 (nothing else is then valid)
  };
  /// Energy, internal force f = dE/du and (optionally) the tangent K = d2E/du2 at displacement
  /// uu, dense or as values on the template's pattern (MeshTemplate::pattern). Pass nullptr for
  /// what is not needed.
  Evaluation evaluate(const Eigen::VectorXd &uu, Eigen::VectorXd *f_int, Eigen::MatrixXd *K_dense,
                      std::vector<double> *K_pattern = nullptr) const;
  /// Mean J and area of the current state, volumetric strain -ln(A/A0) for the snapshots.
  Evaluation state() const { return evaluate(u, nullptr, nullptr, nullptr); }
  /// Centroid of the current configuration (area-weighted).
  Vec2 centroid() const;
  /// Per-cell mean dilatation J_tilde of the current state.
  std::vector<double> cell_dilatation() const;

  /// M v for a velocity field (consistent mass).
  Eigen::VectorXd mass_times(const Eigen::VectorXd &x) const;

  // Moreau–Jean with Newton (DESIGN.md "Time stepping"); called by the time stepper.
  /// Stores u_n, v_n and the theta-weighted explicit force part of the step: start_step, then
  /// step_forces.
  void begin_step(double h, double theta, const Vec2 &gravity)
  {
    start_step(h, theta);
    step_forces(gravity);
  }
  /// The step's start (u_n, v_n, h, theta): all end_step needs (under MPI every process's grains).
  void start_step(double h, double theta);
  /// The step's body force and the explicit part of its right-hand side, M v_n + h (1 - theta)
  /// F_n (the free velocities' input: under MPI the grain's FE owner only).
  void step_forces(const Vec2 &gravity);
  /// At velocity iterate vk: assembles R (without contact) and K^ = M + h^2 theta^2 K_t,
  /// factorises K^ and returns v_free = vk - K^-1 R. Throws NumericalError if an element is
  /// inverted at u(vk).
  Eigen::VectorXd newton_free_velocity(const Eigen::VectorXd &vk);
  /// The same with the iteration matrix of the last newton_free_velocity() (chord
  /// iteration): assembles the internal force only, no tangent, no factorisation.
  Eigen::VectorXd chord_free_velocity(const Eigen::VectorXd &vk) const;
  /// Iteration matrix kept across steps (modified Newton, `Iteration matrix = kept across
  /// steps`): after newton_free_velocity(), stores the boundary compliance
  /// C_b = K^-1 E_b (n_dofs x 2 n_b; column 2s + i is the response to a unit force on component
  /// i of boundary node s, mesh().boundary[s]) and marks the factorisation as one for the
  /// current step size. Contact rows act on boundary nodes only, so C_b condenses any contact
  /// set of a later step without a triangular solve (ContactBlock::condense_boundary).
  void                   keep_iteration_matrix();
  const Eigen::MatrixXd &boundary_compliance() const { return Cb_; }
  /// True when keep_iteration_matrix() was called for step size h and no factorisation
  /// happened since (false after a copy of the grain).
  bool                   has_iteration_matrix(double h) const { return *matrix_h_ == h; }
  void                   drop_iteration_matrix() { *matrix_h_ = 0.; }
  /// What a checkpoint needs to rebuild the kept matrix exactly: the step size (0: none),
  /// theta and the displacement it was assembled at.
  struct KeptMatrix
  {
    double          h = 0., theta = 1.;
    Eigen::VectorXd u;
  };
  KeptMatrix kept_matrix() const;
  /// Reassembles and refactorises the kept matrix of a checkpoint or of the grain's previous
  /// process (bit for bit the same); the step under way keeps its h and theta.
  void       restore_kept_matrix(const KeptMatrix &k);
  /// Turns the kept matrix with the grain. The iteration matrix of a configuration turned
  /// rigidly by Q is Q~ K^ Q~^T (Q~: Q on every node; M does not change), so the kept
  /// factorisation serves the grain at displacement uu as K^ of the kept configuration turned
  /// by the grain's rotation since (solve(), solve_many() and kept_orientation() apply it).
  /// Without it a kept K^ fails on a turning grain: near incompressibility, a rigid rotation
  /// seen from a frame turned by 5e-4 rad has a dilatational part, and the bulk stiffness
  /// (1667 E) makes the chord iterates stall (docs/accuracy_vs_cost.md).
  void                   orient_kept_matrix(const Eigen::VectorXd &uu);
  const Mat2            &kept_orientation() const { return Qk_; }
  /// Mean rotation [rad] of the grain from its reference configuration at displacement uu
  /// (least-squares rotation of the boundary nodes about their centroid).
  double                 rotation(const Eigen::VectorXd &uu) const;
  /// K^-1 x with the current factorisation.
  Eigen::VectorXd solve(const Eigen::VectorXd &x) const;
  /// K^-1 X for many right-hand sides at once (blocked triangular solves).
  Eigen::MatrixXd solve_many(const Eigen::MatrixXd &X) const;
  /// (K^-1)_DD at the DOFs `dofs` (increasing, both DOFs of each node): a distributed grain's
  /// selected entries of the inverse (DistributedFactorisation::inverse_block); the others
  /// solve for the unit columns.
  Eigen::MatrixXd inverse_block(const std::vector<unsigned> &dofs) const;
  /// Displacement of the step for an end-of-step velocity: u_n + h ((1-theta) v_n + theta v).
  Eigen::VectorXd displacement_for(const Eigen::VectorXd &vel) const;
  /// Accept vel as v_{n+1} (and u accordingly).
  void end_step(const Eigen::VectorXd &vel);
  /// Restores u_n, v_n (step cut).
  void restore_step();
  /// When K^ is not positive definite, Newton iterates with K^ + alpha M, alpha = 1, 4, 16, ...
  /// up to this bound (0: never; the step is cut instead). docs/design.md.
  void          set_max_shift(double alpha) { max_shift_ = alpha; }
  /// Whether K^ for a step of length h from the current state, at the first iterate
  /// u_n + h v_n, is positive definite (with the allowed mass shift); leaves the grain as it is.
  /// The stepper asks this of the grain that made it cut the step before it returns to the
  /// longer step.
  bool          iteration_matrix_positive_definite(double h, double theta) const;
  /// Factorisations that needed the shift so far.
  unsigned long shifted_factorisations() const { return shifted_; }

private:
  std::shared_ptr<const MeshTemplate> mesh_;
  std::uint64_t                       id_;
  unsigned                            material_;
  double                              radius_, scale_, density_, mass_total_;
  double                              base_density_; ///< the material's, before mass scaling
  Vec2                                centre0_;
  Mat2                                Q_; ///< reference orientation of the template
  NeoHookean                          law_;
  Factorisation                       factorisation_;
  double                              max_shift_ = 0.;
  unsigned long                       shifted_   = 0;

  // Step data.
  double          h_ = 0., theta_ = 1.;
  Eigen::VectorXd u_n_, v_n_, f_ext_, rhs_n_;
  Eigen::MatrixXd K_dense_;
  Eigen::LLT<Eigen::MatrixXd>  llt_;
  Eigen::SparseMatrix<double>                    K_sparse_;
  FreshOnCopy<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>> sparse_ldlt_;
  FreshOnCopy<bool>                                               pattern_done_; ///< false until analysed
  FreshOnCopy<std::shared_ptr<DistributedFactorisation>>          mumps_;        ///< Factorisation::mumps
  Eigen::MatrixXd                                                 Cb_;           ///< boundary compliance
  FreshOnCopy<double> matrix_h_; ///< step size of the kept iteration matrix, 0: none
  double              kept_rotation_ = 0.; ///< rotation() where the kept matrix was assembled
  Mat2                Qk_ = Mat2::Identity(); ///< orientation of the kept matrix (orient_kept_matrix)
  bool                turned_ = false;         ///< Qk_ is not the identity
  Eigen::VectorXd     last_u_;             ///< displacement of the last newton_free_velocity()
  /// Assembles K^ at displacement uk, factorises it (with the mass shift if allowed) and
  /// returns the internal force there; throws NumericalError if an element is inverted or K^
  /// is not positive definite.
  Eigen::VectorXd factorise(const Eigen::VectorXd &uk);
  /// Throws IndefiniteIterationMatrix for K^ at uk (with describe_indefinite() under
  /// SOFTGRAINS_DEBUG_CUTS).
  [[noreturn]] void throw_indefinite(const Eigen::VectorXd &uk) const;
  /// Debug aid: the most negative mode of K_t against M at uk and the cells it lives in.
  std::string       describe_indefinite(const Eigen::VectorXd &uk) const;
  /// evaluate() for cells of NV nodes and NQ points (Q1/P0: 4, 4; P1: 3, 1). With `part`, the
  /// tangent of only the cells this process assembles (the force and J of all cells: every
  /// process checks the whole grain, and its force is the serial one bit for bit).
  template <unsigned NV, unsigned NQ>
  Evaluation evaluate_cells(const Eigen::VectorXd &uu, Eigen::VectorXd *f_int, Eigen::MatrixXd *K_dense,
                            std::vector<double> *K_pattern, const DistributedFactorisation *part = nullptr) const;
  /// K^-1 X with the factorisation as it was computed (without Qk_).
  Eigen::MatrixXd raw_solve(const Eigen::MatrixXd &X) const;
  /// x with every node's pair multiplied by A.
  static Eigen::MatrixXd turn(const Eigen::MatrixXd &x, const Mat2 &A);
};
} // namespace softgrains
