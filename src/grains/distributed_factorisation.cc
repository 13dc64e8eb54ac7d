#include <softgrains/core/parallel.h>
#include <softgrains/core/types.h>
#include <softgrains/grains/distributed_factorisation.h>

#include <deal.II/base/index_set.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/petsc_sparse_matrix.h>
#include <deal.II/lac/petsc_vector.h>

#include <petscmat.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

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

/// Process r's rows [first, second) of n: the contiguous blocks of parallel::owner().
std::pair<unsigned, unsigned> row_block(unsigned r, unsigned n)
{
  unsigned b = 0;
  while (b < n && parallel::owner(b, n) < r)
    ++b;
  unsigned e = b;
  while (e < n && parallel::owner(e, n) == r)
    ++e;
  return {b, e};
}
} // namespace

struct DistributedFactorisation::Petsc
{
  mutable double t_assembly = 0., t_numeric = 0., t_solve = 0., t_matsolve = 0.; // SOFTGRAINS_DEBUG_MUMPS
  mutable unsigned long n_solve = 0, n_matsolve = 0, n_columns = 0;
  dealii::PETScWrappers::MPI::SparseMatrix A;
  Mat                                      F       = nullptr; // MUMPS' factor
  bool                                     analysed = false;
  dealii::IndexSet                         rows;
  ~Petsc()
  {
    if (std::getenv("SOFTGRAINS_DEBUG_MUMPS"))
      std::fprintf(stderr, "MUMPS times [s]: assembly %.2f, factorisation %.2f, %lu solves %.2f, %lu multiple solves (%lu columns) %.2f\n",
                   t_assembly, t_numeric, n_solve, t_solve, n_matsolve, n_columns, t_matsolve);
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
  const unsigned n = unsigned(pattern.rows());
  std::tie(row_begin_, row_end_) = row_block(parallel::rank(), n);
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
  using Clock  = std::chrono::steady_clock;
  const auto t0 = Clock::now();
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
  const auto t1 = Clock::now();
  p.t_assembly += std::chrono::duration<double>(t1 - t0).count();
  struct AddTime
  {
    double &to;
    Clock::time_point t;
    ~AddTime() { to += std::chrono::duration<double>(Clock::now() - t).count(); }
  } numeric{p.t_numeric, t1};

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
  const auto     t0 = std::chrono::steady_clock::now();
  ++p_->n_solve;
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
  p_->t_solve += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

Eigen::MatrixXd DistributedFactorisation::solve_many(const Eigen::MatrixXd &B) const
{
  const unsigned n = unsigned(pattern_.rows()), m = row_end_ - row_begin_, k = unsigned(B.cols());
  if (k == 0)
    return Eigen::MatrixXd(n, 0);
  const auto t0 = std::chrono::steady_clock::now();
  ++p_->n_matsolve, p_->n_columns += k;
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
  // Process r's block: its rows for all k columns, column-major.
  Eigen::MatrixXd out(n, k);
  std::size_t     at = 0;
  for (unsigned r = 0; r < parallel::size(); ++r)
    {
      const auto [b, e] = row_block(r, n);
      for (unsigned c = 0; c < k; ++c)
        for (unsigned i = b; i < e; ++i)
          out(i, c) = all[at + std::size_t(c) * (e - b) + (i - b)];
      at += std::size_t(e - b) * k;
    }
  p_->t_matsolve += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

Eigen::MatrixXd DistributedFactorisation::inverse_block(const std::vector<unsigned> &dofs) const
{
  const unsigned n = unsigned(pattern_.rows()), d = unsigned(dofs.size());
  if (d == 0)
    return Eigen::MatrixXd(0, 0);
  const auto t0 = std::chrono::steady_clock::now();
  ++p_->n_matsolve, p_->n_columns += d;
  // The requested entries as the pattern of an n x n AIJ matrix held whole by the root (MUMPS
  // takes the sparse right-hand side on its host); its values come back in place. Entry (i, j)
  // of the result is (K^-1)^T(i, j) = K^-1(i, j): K^ is symmetric.
  Mat S = nullptr, St = nullptr;
  const bool root = parallel::is_root();
  check(MatCreate(communicator(), &S), "MatCreate");
  check(MatSetSizes(S, root ? n : 0, root ? n : 0, n, n), "MatSetSizes");
  check(MatSetType(S, MATAIJ), "MatSetType");
  check(MatSeqAIJSetPreallocation(S, d, nullptr), "MatSeqAIJSetPreallocation");
  check(MatMPIAIJSetPreallocation(S, d, nullptr, 0, nullptr), "MatMPIAIJSetPreallocation");
  std::vector<PetscInt>    cols(dofs.begin(), dofs.end());
  std::vector<PetscScalar> ones(d, 1.);
  if (root)
    for (unsigned i : dofs)
      {
        const PetscInt row = PetscInt(i);
        check(MatSetValues(S, 1, &row, PetscInt(d), cols.data(), ones.data(), INSERT_VALUES), "MatSetValues");
      }
  check(MatAssemblyBegin(S, MAT_FINAL_ASSEMBLY), "MatAssemblyBegin");
  check(MatAssemblyEnd(S, MAT_FINAL_ASSEMBLY), "MatAssemblyEnd");
  check(MatCreateTranspose(S, &St), "MatCreateTranspose");
  // PETSc leaves MUMPS' right-hand-side and solution controls as the inverse needs them
  // (ICNTL(20) sparse right-hand sides, ICNTL(21) centralised solution, ICNTL(30) entries of the
  // inverse): the next MatSolve would fail (INFOG(1) = -47, -22). They are put back.
  PetscInt saved[3] = {0, 0, 0};
  const PetscInt controls[3] = {20, 21, 30};
  for (int i = 0; i < 3; ++i)
    check(MatMumpsGetIcntl(p_->F, controls[i], &saved[i]), "MatMumpsGetIcntl");
  check(MatMumpsGetInverse(p_->F, St), "MatMumpsGetInverse (selected entries of the inverse)");
  for (int i = 0; i < 3; ++i)
    check(MatMumpsSetIcntl(p_->F, controls[i], saved[i]), "MatMumpsSetIcntl");
  std::vector<double> values(std::size_t(d) * d, 0.);
  if (root)
    for (unsigned a = 0; a < d; ++a)
      {
        PetscInt           nc = 0;
        const PetscInt    *c  = nullptr;
        const PetscScalar *v  = nullptr;
        check(MatGetRow(S, PetscInt(dofs[a]), &nc, &c, &v), "MatGetRow");
        if (nc != PetscInt(d))
          throw std::logic_error("DistributedFactorisation::inverse_block: a row of the inverse lost entries");
        std::copy(v, v + nc, values.begin() + std::size_t(a) * d); // the columns come sorted, as dofs
        check(MatRestoreRow(S, PetscInt(dofs[a]), &nc, &c, &v), "MatRestoreRow");
      }
  MatDestroy(&St);
  MatDestroy(&S);
  std::string bytes;
  if (parallel::size() > 1)
    {
      bytes.assign(reinterpret_cast<const char *>(values.data()), values.size() * sizeof(double));
      parallel::broadcast(bytes, 0);
      std::memcpy(values.data(), bytes.data(), bytes.size());
    }
  p_->t_matsolve += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(values.data(), d, d);
}

} // namespace softgrains
