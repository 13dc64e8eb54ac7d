// Regenerates the unit-radius disk mesh templates of this folder (Q1 quadrilaterals, gmsh v2
// format, read by softgrains with deal.II's GridIn):
//   build/make_disk_meshes meshes/
// Two families, both with boundary vertices on the circle (the spherical manifold is used while
// refining, so interior vertices are placed by transfinite interpolation):
//   disk_q48, disk_q192, disk_q768, disk_q3072: GridGenerator::hyper_ball_balanced (12 cells)
//     refined 1-4 times; disk_q48 has LMGC90's built-in disk resolution (57 nodes, 48 Q4, 16
//     boundary segments); disk_q3072 (128 segments) resolves a Hertz contact.
//   disk_q20, disk_q80, disk_q320, disk_q1280: GridGenerator::hyper_ball (5 cells) refined 1-4
//     times; disk_q80 is the closest to Cantor et al.'s 92 triangles per grain.
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_out.h>
#include <deal.II/grid/tria.h>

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
} // namespace

int main(int argc, char **argv)
{
  const std::string dir = argc > 1 ? argv[1] : ".";
  for (unsigned r = 1; r <= 4; ++r)
    {
      Triangulation<2> tria;
      GridGenerator::hyper_ball_balanced(tria, Point<2>(), 1.);
      tria.refine_global(r);
      write(tria, dir, "disk_q" + std::to_string(tria.n_active_cells()));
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
