#include <softgrains/grains/deformable_grain.h>
#include <softgrains/nscd/contact_block.h>

#include <algorithm>
#include <stdexcept>

namespace softgrains
{
void ContactBlock::condense(const DeformableGrain &grain, const Eigen::VectorXd &v_free)
{
  const unsigned k = rows.size(), n = grain.n_dofs();
  r = Eigen::VectorXd::Zero(2 * k);
  u = project(v_free);
  implicit = nullptr;
  if (k == 0)
    return;
  if (grain.distributed())
    {
      // W = H K^-1 H^T needs K^-1 only at the rows' nodes: MUMPS computes that block of the
      // inverse alone; neither H^T nor G is formed as an n_dofs x 2k matrix (at 394242 DOFs and
      // 400 contact nodes each would take 2.5 GB on every process).
      std::vector<unsigned> dofs;
      for (const Row &row : rows)
        for (unsigned m = 0; m < row.n_nodes; ++m)
          dofs.push_back(2 * row.node[m]), dofs.push_back(2 * row.node[m] + 1);
      std::sort(dofs.begin(), dofs.end());
      dofs.erase(std::unique(dofs.begin(), dofs.end()), dofs.end());
      Eigen::MatrixXd Hs = Eigen::MatrixXd::Zero(Eigen::Index(dofs.size()), 2 * k); // H^T at those DOFs
      for (unsigned j = 0; j < k; ++j)
        for (unsigned m = 0; m < rows[j].n_nodes; ++m)
          {
            const auto at = Eigen::Index(std::lower_bound(dofs.begin(), dofs.end(), 2 * rows[j].node[m]) - dofs.begin());
            Hs.block<2, 1>(at, 2 * j) += rows[j].weight[m] * rows[j].n;
            Hs.block<2, 1>(at, 2 * j + 1) += rows[j].weight[m] * rows[j].t;
          }
      W = Hs.transpose() * (grain.inverse_block(dofs) * Hs);
      W = 0.5 * (W + W.transpose()).eval();
      G.resize(0, 0);
      implicit = &grain;
      return;
    }
  Eigen::MatrixXd Ht = Eigen::MatrixXd::Zero(n, 2 * k);
  for (unsigned j = 0; j < k; ++j)
    for (unsigned m = 0; m < rows[j].n_nodes; ++m)
      {
        const unsigned d = 2 * rows[j].node[m];
        Ht.block<2, 1>(d, 2 * j) += rows[j].weight[m] * rows[j].n;
        Ht.block<2, 1>(d, 2 * j + 1) += rows[j].weight[m] * rows[j].t;
      }
  G = grain.solve_many(Ht); // all 2k columns in one blocked solve
  W = Ht.transpose() * G;
  W = 0.5 * (W + W.transpose()).eval(); // symmetric up to the solver's round-off
}

Eigen::VectorXd ContactBlock::velocity(const Eigen::VectorXd &v_free) const
{
  if (rows.empty())
    return v_free;
  if (implicit)
    return v_free + implicit->solve(spread(r, unsigned(v_free.size())));
  return v_free + G * r;
}

void ContactBlock::condense_boundary(const DeformableGrain &grain, const Eigen::VectorXd &v_free)
{
  const unsigned k = rows.size(), n = grain.n_dofs();
  r        = Eigen::VectorXd::Zero(2 * k);
  u        = project(v_free);
  implicit = nullptr;
  if (k == 0)
    return;
  const Eigen::MatrixXd  &C    = grain.boundary_compliance();
  const std::vector<int> &slot = grain.mesh().boundary_slot;
  // Column j of G = K^-1 H^T is K^-1 applied to row j of H, which has a (weighted) unit
  // direction at one or two boundary nodes: a combination of 2 or 4 columns of C_b. With the
  // kept matrix turned by Q, K^-1 = Q~ C Q~^T: the directions turn by Q^T, the result by Q.
  const Mat2 &Q      = grain.kept_orientation();
  const bool  turned = Q != Mat2::Identity();
  G.setZero(n, 2 * k);
  for (unsigned j = 0; j < k; ++j)
    {
      const Vec2 nj = Q.transpose() * rows[j].n, tj = Q.transpose() * rows[j].t;
      for (unsigned m = 0; m < rows[j].n_nodes; ++m)
        {
          const int s = slot[rows[j].node[m]];
          if (s < 0)
            throw std::logic_error("ContactBlock::condense_boundary: a contact row on an interior node");
          const double w = rows[j].weight[m];
          G.col(2 * j) += (w * nj.x()) * C.col(2 * s) + (w * nj.y()) * C.col(2 * s + 1);
          G.col(2 * j + 1) += (w * tj.x()) * C.col(2 * s) + (w * tj.y()) * C.col(2 * s + 1);
        }
    }
  if (turned)
    for (unsigned a = 0; a < n; a += 2)
      G.middleRows<2>(a) = (Q * G.middleRows<2>(a)).eval();
  // W = H G: row pair j of H picks the rows of G at its nodes.
  W.resize(2 * k, 2 * k);
  for (unsigned j = 0; j < k; ++j)
    {
      W.row(2 * j).setZero();
      W.row(2 * j + 1).setZero();
      for (unsigned m = 0; m < rows[j].n_nodes; ++m)
        {
          const unsigned d = 2 * rows[j].node[m];
          const double   w = rows[j].weight[m];
          W.row(2 * j) += (w * rows[j].n.x()) * G.row(d) + (w * rows[j].n.y()) * G.row(d + 1);
          W.row(2 * j + 1) += (w * rows[j].t.x()) * G.row(d) + (w * rows[j].t.y()) * G.row(d + 1);
        }
    }
  W = 0.5 * (W + W.transpose()).eval();
}
} // namespace softgrains
