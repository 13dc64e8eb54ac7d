#include <softgrains/grains/deformable_settings.h>
#include <softgrains/io/atomic_file.h>
#include <softgrains/io/parameter_helpers.h>
#include <softgrains/io/prm_reader.h>

#include <deal.II/base/parameter_handler.h>

#include <filesystem>

namespace softgrains
{
namespace Patterns = dealii::Patterns;

void DeformableGrainSettings::declare_parameters(dealii::ParameterHandler &prm)
{
  prm.enter_subsection("Deformable grains");
  prm.declare_entry("Mesh", "meshes/disk_q192.msh", Patterns::Anything(),
                    "Mesh template (gmsh file, unit-radius disk): absolute, relative to the .prm file, or relative "
                    "to softgrains' data folder (the source folder, or <prefix>/share/softgrains when installed; "
                    "meshes/README.md lists them).");
  prm.declare_entry("Poisson ratio", "0.4999", Patterns::Double(-0.99, 0.49999),
                    "nu of the neo-Hookean law [-], below 0.5 (nearly incompressible: 0.4999).");
  prm.declare_entry("Dense factorisation up to", "100", Patterns::Integer(0),
                    "Grains with at most this many DOFs factorise M + h^2 theta^2 K_t densely (Eigen LLT), larger "
                    "ones with a sparse LDLT [DOFs].");
  prm.declare_entry("MUMPS from", "20000", Patterns::Integer(0),
                    "Grains with at least this many DOFs are assembled by all MPI processes together and "
                    "factorised by MUMPS through PETSc (one large grain on many processes; also on one process); "
                    "0: never [DOFs]. docs/performance.md, 'One large grain'.");
  prm.leave_subsection();
}

DeformableGrainSettings DeformableGrainSettings::parse_parameters(dealii::ParameterHandler &prm, const std::string &file,
                                                                  bool resolve)
{
  DeformableGrainSettings d;
  prm.enter_subsection("Deformable grains");
  d.mesh_file     = prm.get("Mesh");
  d.poisson_ratio = prm.get_double("Poisson ratio");
  d.dense_up_to   = prm.get_integer("Dense factorisation up to");
  d.mumps_from    = prm.get_integer("MUMPS from");
  prm.leave_subsection();
  if (!resolve)
    return d;
  const char                        *where = "subsection Deformable grains, parameter 'Mesh'";
  const std::filesystem::path        m(d.mesh_file);
  std::vector<std::filesystem::path> tried = {m};
  if (m.is_relative())
    tried = {std::filesystem::path(file).parent_path() / m, std::filesystem::path(data_directory()) / m};
  d.mesh_file.clear();
  for (const auto &t : tried)
    if (exists_or_invalid(file, where, t))
      {
        d.mesh_file = t.string();
        break;
      }
  if (d.mesh_file.empty())
    invalid(file, where,
            quote_value(m.string()) + " not found (relative paths: to the .prm file, then to softgrains' data folder " +
              quote_value(data_directory()) + ")");
  return d;
}

std::vector<std::string> DeformableGrainSettings::deformable_only()
{
  return {"Deformable grains/Poisson ratio", "Deformable grains/Dense factorisation up to", "Deformable grains/MUMPS from"};
}
} // namespace softgrains
