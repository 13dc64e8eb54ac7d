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

  // Compact node numbering over the used vertices.
  std::vector<int> node_of(tria.n_vertices(), -1);
  const auto      &vertices = tria.get_vertices();
  for (const auto &cell : tria.active_cell_iterators())
    for (unsigned v = 0; v < 4; ++v)
      {
        const unsigned g = cell->vertex_index(v);
        if (node_of[g] < 0)
          {
            node_of[g] = t->X.size();
            t->X.emplace_back(vertices[g][0], vertices[g][1]);
          }
      }

  // Shape data from deal.II's Q1 element on the straight-sided (bilinear) cells.
  const FE_Q<2>     fe(1);
  const QGauss<2>   quad(2);
  const MappingQ1<2> mapping;
  FEValues<2>       fev(mapping, fe, quad, update_gradients | update_values | update_JxW_values);
  std::vector<Eigen::Triplet<double>> m;
  for (const auto &cell : tria.active_cell_iterators())
    {
      fev.reinit(cell);
      std::array<unsigned, 4> nodes;
      for (unsigned v = 0; v < 4; ++v)
        nodes[v] = node_of[cell->vertex_index(v)]; // FE_Q(1) dof v sits on vertex v
      std::array<Grad, n_q>            g;
      std::array<double, n_q>          w;
      std::array<Eigen::Vector4d, n_q> N;
      double                           a = 0.;
      for (unsigned q = 0; q < n_q; ++q)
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
      t->cells.push_back(nodes);
      t->grad.push_back(g);
      t->JxW.push_back(w);
      t->cell_area.push_back(a);
      t->area += a;
    }
  t->mass.resize(t->n_nodes(), t->n_nodes());
  t->mass.setFromTriplets(m.begin(), m.end());

  // Stiffness pattern and the map from cell entries to its value array.
  {
    std::vector<Eigen::Triplet<double>> p;
    for (const auto &nodes : t->cells)
      for (unsigned a = 0; a < 4; ++a)
        for (unsigned b = 0; b < 4; ++b)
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
        for (unsigned r = 0; r < 8; ++r)
          for (unsigned c = 0; c < 8; ++c)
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
    for (unsigned f = 0; f < 4; ++f)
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
  t->area_scale = std::sqrt(M_PI / t->area);
  return t;
}
} // namespace softgrains
