#pragma once
// A deformable grain's compliance condensed on its contact rows (its Delassus block).
#include <softgrains/core/types.h>

#include <Eigen/Dense>
#include <vector>

namespace softgrains
{
class DeformableGrain;

/// One row pair (normal, tangent) per contact side on the grain: the relative-velocity
/// contribution sum_k w_k v_{node_k} . (n, t), with w = +1 on the node side and
/// -(1 - xi), -xi on the segment side.
/// Invariants after condense(): G = K^-1 H^T (n_dofs x 2k), W = H G (2k x 2k, symmetric
/// positive definite), u = H v_free + W r for the impulses r applied so far.
struct ContactBlock
{
  struct Row
  {
    unsigned n_nodes = 1;
    unsigned node[2] = {0, 0};
    double   weight[2] = {1., 0.};
    Vec2     n, t;
  };
  std::vector<Row> rows;
  Eigen::MatrixXd  G, W;
  Eigen::VectorXd  u, r;
  /// A distributed grain (DeformableGrain::distributed()) keeps no G: condense() gathers only
  /// W, and velocity() solves K^-1 H^T r with the grain's factorisation (collective) instead.
  const DeformableGrain *implicit = nullptr;

  void     clear() { rows.clear(); }
  unsigned add_row(const Row &row)
  {
    rows.push_back(row);
    return rows.size() - 1;
  }
  /// G, W and u = H v_free from the grain's current factorisation (2k triangular solves);
  /// r = 0.
  void condense(const DeformableGrain &grain, const Eigen::VectorXd &v_free);
  /// The same from the grain's boundary compliance (DeformableGrain::keep_iteration_matrix):
  /// G = C_b H_b^T and W = H G are sums of C_b's columns, no solve.
  void condense_boundary(const DeformableGrain &grain, const Eigen::VectorXd &v_free);
  /// Chord iterations: G and W kept (same factorisation, same rows); u = H v_free; r = 0.
  void update_free(const Eigen::VectorXd &v_free)
  {
    r = Eigen::VectorXd::Zero(2 * rows.size());
    u = project(v_free);
  }
  /// H x: the rows' (normal, tangent) components of a nodal field x.
  Eigen::VectorXd project(const Eigen::VectorXd &x) const
  {
    Eigen::VectorXd out(2 * rows.size());
    for (unsigned j = 0; j < rows.size(); ++j)
      {
        Vec2 s = Vec2::Zero();
        for (unsigned m = 0; m < rows[j].n_nodes; ++m)
          s += rows[j].weight[m] * x.segment<2>(2 * rows[j].node[m]);
        out(2 * j)     = rows[j].n.dot(s);
        out(2 * j + 1) = rows[j].t.dot(s);
      }
    return out;
  }
  /// u += W(:, rows of k) dr for a change of impulse (dn, dt) on row k.
  void apply(unsigned k, double dn, double dt)
  {
    u += W.col(2 * k) * dn + W.col(2 * k + 1) * dt;
    r(2 * k) += dn;
    r(2 * k + 1) += dt;
  }
  /// The same for a normal impulse only (frictionless scenes): one column instead of two.
  void apply_normal(unsigned k, double dn)
  {
    u += W.col(2 * k) * dn;
    r(2 * k) += dn;
  }
  /// H^T x: a row field back onto the nodes (n_dofs entries).
  Eigen::VectorXd spread(const Eigen::VectorXd &x, unsigned n_dofs) const
  {
    Eigen::VectorXd out = Eigen::VectorXd::Zero(n_dofs);
    for (unsigned j = 0; j < rows.size(); ++j)
      for (unsigned m = 0; m < rows[j].n_nodes; ++m)
        out.segment<2>(2 * rows[j].node[m]) += rows[j].weight[m] * (rows[j].n * x(2 * j) + rows[j].t * x(2 * j + 1));
    return out;
  }
  /// v_free + G r.
  Eigen::VectorXd velocity(const Eigen::VectorXd &v_free) const;
};
} // namespace softgrains
