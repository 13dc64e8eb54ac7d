// Regenerates the unit-radius disk mesh templates of this folder (Q1 quadrilaterals, gmsh v2
// format, read by softgrains with deal.II's GridIn):
//   build/make_disk_meshes meshes/
//   build/make_disk_meshes DIR --balanced R   (one finer template, refinement R, e.g. 6 or 7)
// Two families, both with boundary vertices on the circle (the spherical manifold is used while
// refining, so interior vertices are placed by transfinite interpolation):
//   disk_q48, disk_q192, disk_q768, disk_q3072: GridGenerator::hyper_ball_balanced (12 cells)
//     refined 1-4 times; disk_q48 has LMGC90's built-in disk resolution (57 nodes, 48 Q4, 16
//     boundary segments); disk_q3072 (128 segments) resolves a Hertz contact.
//   disk_q20, disk_q80, disk_q320, disk_q1280: GridGenerator::hyper_ball (5 cells) refined 1-4
//     times; disk_q80 is the closest to Cantor et al.'s 92 triangles per grain.
//   disk_t96: disk_q48 with each quadrilateral split along its shorter diagonal into two linear
//     triangles (96 P1 elements on the same 57 nodes and 16 boundary segments): Cantor et al.'s
//     element (92 triangles) on the node set of our Q1 grain, so that the two grains differ by
//     the element only. Written by hand in the same gmsh format (deal.II 9.4's GridOut writes
//     quadrilateral meshes only in this format). disk_t384: disk_q192 split the same way (the
//     single-grain mesh study of the P1 grain).
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_out.h>
#include <deal.II/grid/tria.h>

#include <array>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

using namespace dealii;

namespace
{
void write(const Triangulation<2> &tria, const std::string &dir, const std::string &name)
{
  std::ofstream out(dir + "/" + name + ".msh");
  GridOut().write_msh(tria, out);
  std::cout << name << ": " << tria.n_active_cells() << " cells, " << tria.n_used_vertices() << " vertices\n";
}
/// Each cell of a quadrilateral mesh as two triangles along its shorter diagonal (gmsh element
/// type 2), nodes numbered as GridOut numbers them (vertex index + 1).
void write_split(const Triangulation<2> &tria, const std::string &dir, const std::string &name)
{
  std::vector<std::array<unsigned, 3>> tri;
  for (const auto &cell : tria.active_cell_iterators())
    {
      // deal.II vertex order 0, 1, 2, 3 is counter-clockwise 0, 1, 3, 2: diagonals 0-3 and 1-2.
      unsigned v[4];
      for (unsigned k = 0; k < 4; ++k)
        v[k] = cell->vertex_index(k) + 1;
      if (cell->vertex(0).distance(cell->vertex(3)) <= cell->vertex(1).distance(cell->vertex(2)))
        tri.push_back({{v[0], v[1], v[3]}}), tri.push_back({{v[0], v[3], v[2]}});
      else
        tri.push_back({{v[0], v[1], v[2]}}), tri.push_back({{v[1], v[3], v[2]}});
    }
  std::ofstream out(dir + "/" + name + ".msh");
  out << "$NOD\n" << tria.n_vertices() << "\n";
  for (unsigned k = 0; k < tria.n_vertices(); ++k)
    out << k + 1 << "  " << tria.get_vertices()[k][0] << " " << tria.get_vertices()[k][1] << " 0\n";
  out << "$ENDNOD\n$ELM\n" << tri.size() << "\n";
  for (unsigned c = 0; c < tri.size(); ++c)
    out << c + 1 << " 2 0 0 3 " << tri[c][0] << " " << tri[c][1] << " " << tri[c][2] << "\n";
  out << "$ENDELM\n";
  std::cout << name << ": " << tri.size() << " triangles, " << tria.n_used_vertices() << " vertices\n";
}
} // namespace

int main(int argc, char **argv)
{
  const std::string dir = argc > 1 ? argv[1] : ".";
  if (argc > 3 && std::string(argv[2]) == "--balanced")
    {
      // One finer template of the first family, not kept in the repository (large):
      //   build/make_disk_meshes DIR --balanced 7   -> DIR/disk_q196608.msh (394k DOFs)
      const int r = std::atoi(argv[3]);
      if (r < 1 || r > 9)
        {
          std::cerr << "make_disk_meshes: --balanced takes a refinement level from 1 to 9\n";
          return 1;
        }
      Triangulation<2> tria;
      GridGenerator::hyper_ball_balanced(tria, Point<2>(), 1.);
      tria.refine_global(unsigned(r));
      write(tria, dir, "disk_q" + std::to_string(tria.n_active_cells()));
      return 0;
    }
  for (unsigned r = 1; r <= 4; ++r)
    {
      Triangulation<2> tria;
      GridGenerator::hyper_ball_balanced(tria, Point<2>(), 1.);
      tria.refine_global(r);
      write(tria, dir, "disk_q" + std::to_string(tria.n_active_cells()));
      if (r <= 2)
        write_split(tria, dir, "disk_t" + std::to_string(2 * tria.n_active_cells()));
    }
  for (unsigned r = 1; r <= 4; ++r)
    {
      Triangulation<2> tria;
      GridGenerator::hyper_ball(tria, Point<2>(), 1.);
      tria.refine_global(r);
      write(tria, dir, "disk_q" + std::to_string(tria.n_active_cells()));
    }
  return 0;
}
