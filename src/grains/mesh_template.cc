#include <softgrains/grains/mesh_template.h>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/tria.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>

namespace softgrains
{
std::shared_ptr<const MeshTemplate> MeshTemplate::load(const std::string &msh_file)
{
  using namespace dealii;
  if (!std::filesystem::exists(msh_file))
    throw InputError("mesh template '" + msh_file + "' does not exist");
  Triangulation<2> tria;
  {
    GridIn<2> in;
    in.attach_triangulation(tria);
    std::ifstream f(msh_file);
    try
      {
        in.read_msh(f);
      }
    catch (const ExceptionBase &e)
      {
        throw InputError("mesh template '" + msh_file + "' cannot be read as a gmsh file");
      }
  }
  auto t  = std::make_shared<MeshTemplate>();
  t->name = std::filesystem::path(msh_file).stem().string();
  unsigned nv = 0;
  for (const auto &cell : tria.active_cell_iterators())
    {
      if (nv != 0 && cell->n_vertices() != nv)
        throw InputError("mesh template '" + msh_file + "' mixes triangles and quadrilaterals (one kind per mesh)");
      nv = cell->n_vertices();
    }
  if (nv != 3 && nv != 4)
    throw InputError("mesh template '" + msh_file + "' has no triangles or quadrilaterals");
  t->element = nv == 3 ? Element::p1 : Element::q1_mean_dilatation;

  // Compact node numbering over the used vertices.
  std::vector<int> node_of(tria.n_vertices(), -1);
  const auto      &vertices = tria.get_vertices();
  for (const auto &cell : tria.active_cell_iterators())
    for (unsigned v = 0; v < nv; ++v)
      {
        const unsigned g = cell->vertex_index(v);
        if (node_of[g] < 0)
          {
            node_of[g] = t->X.size();
            t->X.emplace_back(vertices[g][0], vertices[g][1]);
          }
      }

  std::vector<Eigen::Triplet<double>> m;
  auto add_cell = [&](const std::array<unsigned, 4> &nodes, const std::array<Grad, max_q> &g,
                      const std::array<double, max_q> &w, double a) {
    t->cells.push_back(nodes);
    t->grad.push_back(g);
    t->JxW.push_back(w);
    t->cell_area.push_back(a);
    t->area += a;
  };
  if (nv == 4)
    {
      // Shape data from deal.II's Q1 element on the straight-sided (bilinear) cells.
      const FE_Q<2>      fe(1);
      const QGauss<2>    quad(2);
      const MappingQ1<2> mapping;
      FEValues<2>        fev(mapping, fe, quad, update_gradients | update_values | update_JxW_values);
      for (const auto &cell : tria.active_cell_iterators())
        {
          fev.reinit(cell);
          std::array<unsigned, 4> nodes;
          for (unsigned v = 0; v < 4; ++v)
            nodes[v] = node_of[cell->vertex_index(v)]; // FE_Q(1) dof v sits on vertex v
          std::array<Grad, max_q>            g;
          std::array<double, max_q>          w;
          std::array<Eigen::Vector4d, max_q> N;
          double                             a = 0.;
          for (unsigned q = 0; q < max_q; ++q)
            {
              w[q] = fev.JxW(q);
              if (!(w[q] > 0.))
                throw InputError("mesh template '" + msh_file + "': a cell has a non-positive Jacobian");
              a += w[q];
              for (unsigned i = 0; i < 4; ++i)
                {
                  g[q](i, 0) = fev.shape_grad(i, q)[0];
                  g[q](i, 1) = fev.shape_grad(i, q)[1];
                  N[q](i)    = fev.shape_value(i, q);
                }
              for (unsigned i = 0; i < 4; ++i)
                for (unsigned j = 0; j < 4; ++j)
                  m.emplace_back(nodes[i], nodes[j], N[q](i) * N[q](j) * w[q]);
            }
          add_cell(nodes, g, w, a);
        }
    }
  else
    {
      // Linear triangle: constant gradients, exact one-point rule for the stiffness (F is
      // constant in the cell) and the exact consistent mass A/12 (1 + delta_ab).
      for (const auto &cell : tria.active_cell_iterators())
        {
          std::array<unsigned, 4> nodes{{unsigned(node_of[cell->vertex_index(0)]), unsigned(node_of[cell->vertex_index(1)]),
                                         unsigned(node_of[cell->vertex_index(2)]), 0u}};
          Eigen::Matrix2d D; // columns x1 - x0, x2 - x0
          D.col(0) = t->X[nodes[1]] - t->X[nodes[0]];
          D.col(1) = t->X[nodes[2]] - t->X[nodes[0]];
          if (D.determinant() < 0.) // deal.II does not fix the orientation of triangles
            {
              std::swap(nodes[1], nodes[2]);
              D.col(0).swap(D.col(1));
            }
          const double a = 0.5 * D.determinant();
          if (!(a > 1e-14))
            throw InputError("mesh template '" + msh_file + "': a triangle has zero area");
          // X = X_0 + D xi with N_1 = xi_1, N_2 = xi_2: dN_1/dX, dN_2/dX are the rows of D^-1.
          const Eigen::Matrix2d Di = D.inverse();
          Grad       g  = Grad::Zero();
          g.row(1)      = Di.row(0);
          g.row(2)      = Di.row(1);
          g.row(0)      = -(g.row(1) + g.row(2));
          std::array<Grad, max_q>   gq;
          std::array<double, max_q> w{{a, 0., 0., 0.}};
          gq.fill(Grad::Zero());
          gq[0] = g;
          for (unsigned i = 0; i < 3; ++i)
            for (unsigned j = 0; j < 3; ++j)
              m.emplace_back(nodes[i], nodes[j], a / 12. * (i == j ? 2. : 1.));
          add_cell(nodes, gq, w, a);
        }
    }
  t->mass.resize(t->n_nodes(), t->n_nodes());
  t->mass.setFromTriplets(m.begin(), m.end());

  // Stiffness pattern and the map from cell entries to its value array.
  {
    std::vector<Eigen::Triplet<double>> p;
    for (const auto &nodes : t->cells)
      for (unsigned a = 0; a < nv; ++a)
        for (unsigned b = 0; b < nv; ++b)
          for (unsigned i = 0; i < 2; ++i)
            for (unsigned k = 0; k < 2; ++k)
              p.emplace_back(2 * nodes[a] + i, 2 * nodes[b] + k, 0.);
    t->pattern.resize(t->n_dofs(), t->n_dofs());
    t->pattern.setFromTriplets(p.begin(), p.end());
    t->pattern.makeCompressed();
    auto position = [&](unsigned row, unsigned col) {
      const int *inner = t->pattern.innerIndexPtr();
      const int *b = inner + t->pattern.outerIndexPtr()[col], *e = inner + t->pattern.outerIndexPtr()[col + 1];
      return int(std::lower_bound(b, e, int(row)) - inner);
    };
    for (const auto &nodes : t->cells)
      {
        std::array<int, 64> entry;
        entry.fill(-1);
        for (unsigned r = 0; r < 2 * nv; ++r)
          for (unsigned c = 0; c < 2 * nv; ++c)
            entry[8 * r + c] = position(2 * nodes[r / 2] + r % 2, 2 * nodes[c / 2] + c % 2);
        t->cell_entry.push_back(entry);
      }
    t->pattern_mass.assign(t->pattern.nonZeros(), 0.);
    for (int k = 0; k < t->mass.outerSize(); ++k)
      for (Eigen::SparseMatrix<double>::InnerIterator it(t->mass, k); it; ++it)
        for (unsigned i = 0; i < 2; ++i)
          t->pattern_mass[position(2 * it.row() + i, 2 * it.col() + i)] += it.value();
  }

  // Boundary polyline: each boundary edge oriented with its cell on the left, then chained.
  std::map<unsigned, unsigned> next;
  for (const auto &cell : tria.active_cell_iterators())
    for (unsigned f = 0; f < cell->n_faces(); ++f)
      if (cell->face(f)->at_boundary())
        {
          unsigned   a = node_of[cell->face(f)->vertex_index(0)], b = node_of[cell->face(f)->vertex_index(1)];
          const Vec2 c(cell->center()[0], cell->center()[1]);
          if (cross(t->X[b] - t->X[a], c - t->X[a]) < 0.)
            std::swap(a, b);
          next[a] = b;
        }
  if (next.empty())
    throw InputError("mesh template '" + msh_file + "' has no boundary");
  unsigned start = next.begin()->first, p = start;
  do
    {
      t->boundary.push_back(p);
      const auto it = next.find(p);
      if (it == next.end() || t->boundary.size() > next.size())
        throw InputError("mesh template '" + msh_file + "': the boundary is not one closed curve");
      p = it->second;
    }
  while (p != start);
  if (t->boundary.size() != next.size())
    throw InputError("mesh template '" + msh_file + "': the boundary is not one closed curve (holes?)");
  t->boundary_slot.assign(t->n_nodes(), -1);
  for (unsigned s = 0; s < t->boundary.size(); ++s)
    t->boundary_slot[t->boundary[s]] = s;
  // The area that sizes the grain is the boundary polygon's (shoelace), its terms summed in
  // sorted order: bit for bit the same for any cells on the same boundary, so a triangle and a
  // quadrilateral grain of one polygon get the same scale and the same rigid preparation (the
  // jammed packing is chaotic: a round-off difference in the radii gives another packing).
  std::vector<double> terms;
  for (unsigned k = 0; k < t->boundary.size(); ++k)
    terms.push_back(0.5 * cross(t->X[t->boundary[k]], t->X[t->boundary[(k + 1) % t->boundary.size()]]));
  std::sort(terms.begin(), terms.end());
  double polygon = 0.;
  for (double a : terms)
    polygon += a;
  if (!(std::abs(polygon - t->area) <= 1e-10 * polygon))
    throw InputError("mesh template '" + msh_file + "': the cells do not tile the boundary polygon (overlapping cells?)");
  t->area       = polygon;
  t->area_scale = std::sqrt(M_PI / t->area);
  return t;
}
} // namespace softgrains
