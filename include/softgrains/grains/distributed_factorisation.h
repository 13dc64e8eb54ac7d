#pragma once
// One large grain on all processes (issue #23): the iteration matrix K^ = M + h^2 theta^2 K_t
// of a grain above `MUMPS from` DOFs is assembled by all processes (each its share of the
// cells), held as a PETSc matrix distributed by rows (deal.II's PETSc wrappers) and factorised
// by MUMPS (Cholesky, LDL^T). Every call is collective: all processes call it in the same
// order with the same replicated arguments, and get the same replicated results. Without MPI
// it is the same code on one process (PETSc then initialises MPI as a singleton).
// PETSc stays in this class's translation unit: the header holds no PETSc type.
#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <memory>
#include <vector>

namespace softgrains
{
class DistributedFactorisation
{
public:
  /// `pattern`: the template's full (symmetric) 2n x 2n pattern, column-compressed.
  /// `cells_dofs`: each cell's DOFs; a cell is assembled by the process that owns its first
  /// DOF's row (rows are split in contiguous blocks, core/parallel.h's owner()).
  DistributedFactorisation(const Eigen::SparseMatrix<double> &pattern, const std::vector<std::vector<unsigned>> &cells_dofs);
  ~DistributedFactorisation();
  DistributedFactorisation(const DistributedFactorisation &)            = delete;
  DistributedFactorisation &operator=(const DistributedFactorisation &) = delete;

  /// Whether this process assembles cell c.
  bool assembles(unsigned c) const { return cell_mine_[c] != 0; }

  /// K^ from this process's part `values` (on the pattern's value array: its cells' entries,
  /// zero elsewhere) plus `mass_values` (the full mass part, added once by the row owners);
  /// factorises it (the analysis once, on the first call). Returns false when K^ is not
  /// positive definite (MUMPS' inertia: a negative or zero pivot) or the factorisation failed.
  bool factorise(const std::vector<double> &values, const std::vector<double> &mass_values);
  /// K^-1 b (b and the result replicated).
  Eigen::VectorXd solve(const Eigen::VectorXd &b) const;
  /// K^-1 B for many right-hand sides (MUMPS' multiple right-hand sides, one call).
  Eigen::MatrixXd solve_many(const Eigen::MatrixXd &B) const;

  /// The block (K^-1)_DD of the inverse at the DOFs `dofs` (MUMPS' selected entries of the
  /// inverse, ICNTL(30): the elimination tree pruned to them, far fewer operations than
  /// solving for whole columns). What a condensation W = H K^-1 H^T needs.
  Eigen::MatrixXd inverse_block(const std::vector<unsigned> &dofs) const;

private:
  struct Petsc;
  std::unique_ptr<Petsc> p_;
  const Eigen::SparseMatrix<double> &pattern_;
  std::vector<char>                  cell_mine_, row_touched_;
  unsigned                           row_begin_ = 0, row_end_ = 0;
};
} // namespace softgrains
