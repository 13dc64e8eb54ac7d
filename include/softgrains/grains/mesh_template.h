#pragma once
// A grain mesh template: triangulation, Q1 finite element, 2x2 Gauss quadrature and the shape
// data precomputed once for a unit-radius disk. Every grain of that shape shares it and scales
// it (gradients by 1/s, weights by s^2, s = R * area_scale); a grain holds only its own state.
#include <softgrains/core/types.h>

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <array>
#include <memory>
#include <string>
#include <vector>

namespace softgrains
{
struct MeshTemplate
{
  static constexpr unsigned n_q = 4; ///< quadrature points per cell (2x2 Gauss)
  using Grad = Eigen::Matrix<double, 4, 2>; ///< dN_a/dX_j of the 4 shape functions

  std::string                          name;
  std::vector<Vec2>                    X;     ///< reference nodes, unit radius
  std::vector<std::array<unsigned, 4>> cells; ///< node indices in deal.II vertex order
  std::vector<std::array<Grad, n_q>>   grad;  ///< per cell and quadrature point, unit radius
  std::vector<std::array<double, n_q>> JxW;   ///< quadrature weights, unit radius
  std::vector<double>                  cell_area; ///< unit radius
  std::vector<unsigned>                boundary;  ///< boundary nodes, counter-clockwise, closed
  std::vector<int> boundary_slot; ///< per node: its index in `boundary`, -1 for interior nodes
  Eigen::SparseMatrix<double>          mass;      ///< scalar consistent mass, n x n, unit rho and R
  double                               area = 0.; ///< of the polygonal mesh, unit radius
  /// Sparsity pattern of the 2n x 2n stiffness (nodes sharing a cell), values zero; the
  /// consistent mass on that pattern (unit rho and R); and for each cell the position in
  /// the pattern's value array of each entry (r, c), r, c = 2a + i of the cell's 8 DOFs.
  /// Grains assemble straight into a copy of the pattern: no triplets, no sorting.
  Eigen::SparseMatrix<double>          pattern;
  std::vector<double>                  pattern_mass;
  std::vector<std::array<int, 64>>     cell_entry;
  /// Length factor applied on top of R so that the mesh area is pi R^2.
  double area_scale = 1.;

  unsigned n_nodes() const { return X.size(); }
  unsigned n_dofs() const { return 2 * X.size(); }

  /// Reads a gmsh file with deal.II and computes the shape data. Throws InputError if the file
  /// is missing or is not a single closed disk-like mesh.
  static std::shared_ptr<const MeshTemplate> load(const std::string &msh_file);
};
} // namespace softgrains
