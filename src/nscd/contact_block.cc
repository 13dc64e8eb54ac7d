#include <softgrains/grains/deformable_grain.h>
#include <softgrains/nscd/contact_block.h>

namespace softgrains
{
void ContactBlock::condense(const DeformableGrain &grain, const Eigen::VectorXd &v_free)
{
  const unsigned k = rows.size(), n = grain.n_dofs();
  r = Eigen::VectorXd::Zero(2 * k);
  u = Eigen::VectorXd::Zero(2 * k);
  if (k == 0)
    return;
  Ht = Eigen::MatrixXd::Zero(n, 2 * k);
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
  u = Ht.transpose() * v_free;
}
} // namespace softgrains
