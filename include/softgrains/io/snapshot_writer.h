#pragma once
// Snapshots of grains, walls and contacts: one HDF5 file per state (the data, with units as
// attributes, for h5py and the report scripts) and the same blocks as VTK XML unstructured grids
// (.vtu, one per block) indexed by snapshots.pvd, which ParaView opens with its default reader and
// meshio reads file by file (docs/outputs.md lists every dataset, field and unit).
#include <softgrains/contact/contact.h>
#include <softgrains/contact/node_contact.h>
#include <softgrains/scene/scene.h>

#include <string>
#include <vector>

namespace softgrains
{
class BinaryOut;
class BinaryIn;

/// One block of a snapshot: points, cells of one kind, fields on points or cells.
struct SnapshotBlock
{
  std::string name;           ///< grains, contacts, walls, deformable
  std::string geometry_name;  ///< HDF5 dataset of the points ("centres" or "points")
  std::string topology_name;  ///< HDF5 dataset of the connectivity ("" = implicit: one vertex a point)
  unsigned    nodes_per_cell = 1;
  unsigned    vtk_type       = 1; ///< VTK_VERTEX 1, VTK_LINE 3, VTK_TRIANGLE 5, VTK_QUAD 9
  std::vector<double>    points;  ///< x y z per point
  std::vector<long long> cells;   ///< nodes_per_cell point indices per cell
  struct Field
  {
    std::string            name, units;
    bool                   on_cells   = false;
    unsigned               components = 1;
    std::vector<double>    real;    ///< either real ...
    std::vector<long long> integer; ///< ... or integer values
    bool                   is_integer = false;
  };
  std::vector<Field> fields;
  unsigned n_points() const { return points.size() / 3; }
  unsigned n_cells() const { return topology_name.empty() ? n_points() : cells.size() / nodes_per_cell; }
  void add(const std::string &name, const std::string &units, bool on_cells, unsigned components, std::vector<double> v)
  {
    fields.push_back({name, units, on_cells, components, std::move(v), {}, false});
  }
  void add(const std::string &name, const std::string &units, bool on_cells, unsigned components, std::vector<long long> v)
  {
    fields.push_back({name, units, on_cells, components, {}, std::move(v), true});
  }
};

/// The blocks of the scene's current state: rigid grains (vertices with radius, velocity, ...),
/// contacts (segments centre to centre, or centre to wall point; node contacts of deformable grains
/// from the node to its contact point), walls (segments between their intersections), deformable
/// meshes (quadrilaterals with J and -ln J). h: the step of the impulses (force = impulse / h).
std::vector<SnapshotBlock> snapshot_blocks(const Scene &scene, const std::vector<Contact> &contacts,
                                           const std::vector<NodeContact> &node_contacts, double h);

/// snapshots/snapshot_NNNN.h5 and snapshots/snapshot_NNNN_<block>.vtu in the run folder, and
/// snapshots.pvd listing them by time. Every file is written under a temporary name and renamed;
/// a failed write (disk full) removes its temporaries and throws OutputError, so no file under
/// a final name is ever partial.
class SnapshotWriter
{
public:
  explicit SnapshotWriter(const std::string &run_directory);
  void write(const Scene &scene, const std::vector<Contact> &contacts, const std::vector<NodeContact> &node_contacts,
             double h, double time);
  /// Checkpoint: the list of snapshots written so far (a resumed run continues it).
  void save_state(BinaryOut &out) const;
  void load_state(BinaryIn &in);

private:
  void write_index() const;

  std::string directory_;
  struct Entry
  {
    std::string              file; ///< snapshots/snapshot_NNNN (without extension)
    double                   time;
    std::vector<std::string> blocks;
  };
  std::vector<Entry> entries_;
};
} // namespace softgrains
