#include <softgrains/core/parallel.h>
#include <softgrains/core/types.h>
#include <softgrains/grains/distributed_factorisation.h>

#include <deal.II/base/index_set.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/petsc_sparse_matrix.h>
#include <deal.II/lac/petsc_vector.h>

#include <petscmat.h>

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace softgrains
{
namespace
{
void check(PetscErrorCode e, const char *what)
{
  if (e != 0)
    throw std::runtime_error(std::string("PETSc/MUMPS: ") + what + " failed (PETSc error " + std::to_string(int(e)) + ")");
}

void finalize_petsc()
{
  PetscBool done = PETSC_FALSE;
  PetscFinalized(&done);
  if (!done)
    PetscFinalize();
}

/// PETSc, initialised once, on first use. Its signal handlers are off: SIGINT/SIGTERM belong to
/// the run's own handler (core/interrupt.h), and a crash should end as the program's would.
/// Without a launcher MPI is not initialised yet and PETSc starts it (one process).
void ensure_petsc()
{
  PetscBool on = PETSC_FALSE;
  PetscInitialized(&on);
  if (on)
    return;
  check(PetscOptionsSetValue(nullptr, "-no_signal_handler", nullptr), "options");
  check(PetscInitializeNoArguments(), "PetscInitialize");
  parallel::before_finalize(finalize_petsc);
  static bool registered = false; // the tests and library users do not run the program's exit path
  if (!registered)
    std::atexit(parallel::run_before_finalize), registered = true;
}

MPI_Comm communicator() { return parallel::size() > 1 ? MPI_COMM_WORLD : MPI_COMM_SELF; }
} // namespace

struct DistributedFactorisation::Petsc
{
  dealii::PETScWrappers::MPI::SparseMatrix A;
  Mat                                      F       = nullptr; // MUMPS' factor
  bool                                     analysed = false;
  dealii::IndexSet                         rows;
  ~Petsc()
  {
    if (F)
      MatDestroy(&F);
  }
};

DistributedFactorisation::DistributedFactorisation(const Eigen::SparseMatrix<double>       &pattern,
                                                   const std::vector<std::vector<unsigned>> &cells_dofs)
  : pattern_(pattern)
{
  ensure_petsc();
  p_                = std::make_unique<Petsc>();
  const unsigned n  = unsigned(pattern.rows()), P = parallel::size(), me = parallel::rank();
  // Row owners in the blocks of parallel::owner(): row i belongs to owner(i, n).
  row_begin_ = 0, row_end_ = n;
  if (P > 1)
    {
      unsigned b = 0;
      while (b < n && parallel::owner(b, n) < me)
        ++b;
      unsigned e = b;
      while (e < n && parallel::owner(e, n) == me)
        ++e;
      row_begin_ = b, row_end_ = e;
    }
  cell_mine_.assign(cells_dofs.size(), 0);
  row_touched_.assign(n, 0);
  for (std::size_t c = 0; c < cells_dofs.size(); ++c)
    if (cells_dofs[c][0] >= row_begin_ && cells_dofs[c][0] < row_end_)
      {
        cell_mine_[c] = 1;
        for (unsigned d : cells_dofs[c])
          row_touched_[d] = 1;
      }
  p_->rows = dealii::IndexSet(n);
  p_->rows.add_range(row_begin_, row_end_);
  dealii::DynamicSparsityPattern dsp(n, n, p_->rows);
  for (int j = 0; j < pattern.outerSize(); ++j)
    if (unsigned(j) >= row_begin_ && unsigned(j) < row_end_)
      for (Eigen::SparseMatrix<double>::InnerIterator it(pattern, j); it; ++it)
        dsp.add(j, it.row()); // symmetric: column j is row j
  p_->A.reinit(p_->rows, p_->rows, dsp, communicator());
}

DistributedFactorisation::~DistributedFactorisation() = default;

bool DistributedFactorisation::factorise(const std::vector<double> &values, const std::vector<double> &mass_values)
{
  Petsc     &p = *p_;
  const int *outer = pattern_.outerIndexPtr(), *inner = pattern_.innerIndexPtr();
  p.A = 0.;
  std::vector<dealii::types::global_dof_index> cols;
  std::vector<PetscScalar>                     vals;
  for (int j = 0; j < pattern_.outerSize(); ++j)
    {
      const bool own = unsigned(j) >= row_begin_ && unsigned(j) < row_end_;
      if (!own && !row_touched_[j])
        continue;
      cols.assign(inner + outer[j], inner + outer[j + 1]);
      vals.resize(cols.size());
      for (int k = outer[j]; k < outer[j + 1]; ++k)
        vals[k - outer[j]] = values[k] + (own ? mass_values[k] : 0.);
      p.A.add(dealii::types::global_dof_index(j), cols.size(), cols.data(), vals.data(), false, true);
    }
  p.A.compress(dealii::VectorOperation::add);

  const Mat A = p.A.petsc_matrix();
  if (!p.analysed)
    {
      check(MatGetFactor(A, MATSOLVERMUMPS, MAT_FACTOR_CHOLESKY, &p.F), "MatGetFactor (MUMPS Cholesky)");
      check(MatMumpsSetIcntl(p.F, 4, 0), "ICNTL(4)");   // MUMPS quiet
      check(MatMumpsSetIcntl(p.F, 13, 1), "ICNTL(13)"); // the root front without ScaLAPACK: the inertia is exact in parallel
      check(MatMumpsSetIcntl(p.F, 24, 1), "ICNTL(24)"); // null pivots detected (a singular K^ is not positive definite)
      MatFactorInfo info;
      check(MatFactorInfoInitialize(&info), "MatFactorInfoInitialize");
      IS row_perm = nullptr, col_perm = nullptr;
      check(MatGetOrdering(A, MATORDERINGNATURAL, &row_perm, &col_perm), "MatGetOrdering");
      check(MatCholeskyFactorSymbolic(p.F, A, row_perm, &info), "analysis (MatCholeskyFactorSymbolic)");
      ISDestroy(&row_perm);
      ISDestroy(&col_perm);
      p.analysed = true;
    }
  MatFactorInfo info;
  check(MatFactorInfoInitialize(&info), "MatFactorInfoInitialize");
  check(MatCholeskyFactorNumeric(p.F, A, &info), "factorisation (MatCholeskyFactorNumeric)");
  MatFactorError err = MAT_FACTOR_NOERROR;
  check(MatFactorGetError(p.F, &err), "MatFactorGetError");
  if (err != MAT_FACTOR_NOERROR)
    {
      if (std::getenv("SOFTGRAINS_DEBUG_MUMPS"))
        std::fprintf(stderr, "MUMPS factorisation error %d\n", int(err));
      MatFactorClearError(p.F);
      return false;
    }
  PetscInt neg = 0, zero = 0, pos = 0;
  check(MatGetInertia(p.F, &neg, &zero, &pos), "MatGetInertia");
  if (std::getenv("SOFTGRAINS_DEBUG_MUMPS"))
    std::fprintf(stderr, "MUMPS inertia: %ld negative, %ld zero, %ld positive\n", long(neg), long(zero), long(pos));
  return neg == 0 && zero == 0;
}

namespace
{
/// The replicated vector of a distributed one's local parts (rank order = row order).
Eigen::VectorXd gather(const PetscScalar *local, unsigned count, unsigned n)
{
  const std::vector<double> all = parallel::all_gather(std::vector<double>(local, local + count));
  if (all.size() != n)
    throw std::logic_error("DistributedFactorisation: gathered " + std::to_string(all.size()) + " of " + std::to_string(n));
  return Eigen::Map<const Eigen::VectorXd>(all.data(), n);
}
} // namespace

Eigen::VectorXd DistributedFactorisation::solve(const Eigen::VectorXd &b) const
{
  const unsigned n = unsigned(pattern_.rows()), m = row_end_ - row_begin_;
  Vec            bv = nullptr, xv = nullptr;
  check(MatCreateVecs(p_->A.petsc_matrix(), &xv, &bv), "MatCreateVecs");
  PetscScalar *a = nullptr;
  check(VecGetArray(bv, &a), "VecGetArray");
  for (unsigned i = 0; i < m; ++i)
    a[i] = b[row_begin_ + i];
  check(VecRestoreArray(bv, &a), "VecRestoreArray");
  check(MatSolve(p_->F, bv, xv), "MatSolve");
  const PetscScalar *x = nullptr;
  check(VecGetArrayRead(xv, &x), "VecGetArrayRead");
  Eigen::VectorXd out = gather(x, m, n);
  VecRestoreArrayRead(xv, &x);
  VecDestroy(&bv);
  VecDestroy(&xv);
  return out;
}

Eigen::MatrixXd DistributedFactorisation::solve_many(const Eigen::MatrixXd &B) const
{
  const unsigned n = unsigned(pattern_.rows()), m = row_end_ - row_begin_, k = unsigned(B.cols());
  if (k == 0)
    return Eigen::MatrixXd(n, 0);
  Mat Bm = nullptr, Xm = nullptr;
  check(MatCreateDense(communicator(), m, PETSC_DECIDE, n, k, nullptr, &Bm), "MatCreateDense");
  check(MatCreateDense(communicator(), m, PETSC_DECIDE, n, k, nullptr, &Xm), "MatCreateDense");
  PetscScalar *a = nullptr;
  check(MatDenseGetArray(Bm, &a), "MatDenseGetArray"); // column-major, leading dimension m
  for (unsigned c = 0; c < k; ++c)
    for (unsigned i = 0; i < m; ++i)
      a[std::size_t(c) * m + i] = B(row_begin_ + i, c);
  check(MatDenseRestoreArray(Bm, &a), "MatDenseRestoreArray");
  check(MatMatSolve(p_->F, Bm, Xm), "MatMatSolve");
  const PetscScalar *x = nullptr;
  check(MatDenseGetArrayRead(Xm, &x), "MatDenseGetArrayRead");
  const std::vector<double> all = parallel::all_gather(std::vector<double>(x, x + std::size_t(m) * k));
  MatDenseRestoreArrayRead(Xm, &x);
  MatDestroy(&Bm);
  MatDestroy(&Xm);
  // Process r's block: its rows [b_r, e_r) for all k columns, column-major.
  Eigen::MatrixXd out(n, k);
  const unsigned  P = parallel::size();
  std::size_t     at = 0;
  for (unsigned r = 0, b = 0; r < P; ++r)
    {
      unsigned e = b;
      while (e < n && parallel::owner(e, n) == r)
        ++e;
      const unsigned rows = e - b;
      for (unsigned c = 0; c < k; ++c)
        for (unsigned i = 0; i < rows; ++i)
          out(b + i, c) = all[at + std::size_t(c) * rows + i];
      at += std::size_t(rows) * k;
      b = e;
    }
  return out;
}

double DistributedFactorisation::factor_memory_mb() const
{
  if (!p_->F)
    return 0.;
  PetscInt mb = 0;
  MatMumpsGetInfog(p_->F, 22, &mb); // total memory of the factorisation over the processes [MB]
  return double(mb);
}
} // namespace softgrains
