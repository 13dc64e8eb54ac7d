#pragma once
// The deformable grains' own parameters (subsection Deformable grains): the mesh template, the
// neo-Hookean Poisson ratio and the factorisation choice. The Newton loop's parameters in the
// same subsection belong to the time step (NewtonSettings, nscd/moreau_jean.h), which declares
// them itself.
#include <string>
#include <vector>

namespace dealii
{
class ParameterHandler;
}

namespace softgrains
{
struct DeformableGrainSettings
{
  std::string mesh_file;            ///< the mesh template's path (resolved by parse_parameters)
  double      poisson_ratio = 0.4999;
  unsigned    dense_up_to   = 100;  ///< DOFs up to which a grain factorises densely
  unsigned    mumps_from    = 20000;  ///< DOFs from which all processes factorise a grain with MUMPS (0: never)

  static void declare_parameters(dealii::ParameterHandler &prm);
  /// file: the .prm (for messages; a relative Mesh is looked for next to it, then in softgrains'
  /// data folder). resolve: find the mesh file (Grain model = deformable); not found is an
  /// input error naming the file and the parameter.
  static DeformableGrainSettings parse_parameters(dealii::ParameterHandler &prm, const std::string &file, bool resolve);
  /// Its parameters that rigid disks never read ("Subsection/Name"; the rigid preparation's
  /// fingerprint leaves them out).
  static std::vector<std::string> deformable_only();
};
} // namespace softgrains
