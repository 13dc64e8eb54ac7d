#pragma once
// A grain mesh template: triangulation, finite element, quadrature and the shape data
// precomputed once for a unit-radius disk. Every grain of that shape shares it and scales it
// (gradients by 1/s, weights by s^2, s = R * area_scale); a grain holds only its own state.
// The element follows from the mesh's cells (docs/design.md, "Grain elements"):
//  * quadrilaterals: Q1 with 2x2 Gauss points and a mean dilatation per cell (Q1/P0, locking-free);
//  * triangles: linear P1, one point per cell, displacement-based (locks when nearly
//    incompressible; the element of Cantor et al. 2020's 92-triangle grains).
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
  enum class Element
  {
    q1_mean_dilatation, ///< 4-node quadrilateral, 2x2 Gauss, mean dilatation (Q1/P0)
    p1                  ///< 3-node linear triangle, one point
  };
  static constexpr unsigned max_q = 4; ///< quadrature points per cell, at most (2x2 Gauss)
  /// dN_a/dX_j of the (up to) 4 shape functions; a triangle's row 3 is zero.
  using Grad = Eigen::Matrix<double, 4, 2>;

  std::string                          name;
  Element                              element = Element::q1_mean_dilatation;
  std::vector<Vec2>                    X;     ///< reference nodes, unit radius
  /// Node indices: deal.II vertex order for quadrilaterals; counter-clockwise for triangles
  /// (entry 3 unused).
  std::vector<std::array<unsigned, 4>> cells;
  std::vector<std::array<Grad, max_q>>   grad;  ///< per cell and quadrature point, unit radius
  std::vector<std::array<double, max_q>> JxW;   ///< quadrature weights, unit radius
  std::vector<double>                  cell_area; ///< unit radius
  std::vector<unsigned>                boundary;  ///< boundary nodes, counter-clockwise, closed
  std::vector<int> boundary_slot; ///< per node: its index in `boundary`, -1 for interior nodes
  Eigen::SparseMatrix<double>          mass;      ///< scalar consistent mass, n x n, unit rho and R
  double area = 0.; ///< of the boundary polygon (= the sum of the cell areas to round-off), unit radius
  /// Sparsity pattern of the 2n x 2n stiffness (nodes sharing a cell), values zero; the
  /// consistent mass on that pattern (unit rho and R); and for each cell the position in
  /// the pattern's value array of each entry (r, c), r, c = 2a + i of the cell's 8 (or 6) DOFs,
  /// at 8 r + c.
  /// Grains assemble straight into a copy of the pattern: no triplets, no sorting.
  Eigen::SparseMatrix<double>          pattern;
  std::vector<double>                  pattern_mass;
  std::vector<std::array<int, 64>>     cell_entry;
  /// Length factor applied on top of R so that the mesh area is pi R^2.
  double area_scale = 1.;

  unsigned n_nodes() const { return X.size(); }
  unsigned n_dofs() const { return 2 * X.size(); }
  unsigned nodes_per_cell() const { return element == Element::p1 ? 3 : 4; }
  /// Quadrature points per cell: 4 (Q1, 2x2 Gauss) or 1 (P1).
  unsigned n_q() const { return element == Element::p1 ? 1 : 4; }
  /// "Q1/P0" or "P1", for logs and summaries.
  const char *element_name() const { return element == Element::p1 ? "P1" : "Q1/P0"; }

  /// Reads a gmsh file with deal.II and computes the shape data. Throws InputError if the file
  /// is missing, mixes triangles and quadrilaterals, or is not a single closed disk-like mesh.
  static std::shared_ptr<const MeshTemplate> load(const std::string &msh_file);
};
} // namespace softgrains
