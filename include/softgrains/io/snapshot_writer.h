#pragma once
// HDF5 snapshots of grains and contacts, indexed by one XDMF file that ParaView opens.
#include <softgrains/contact/contact.h>
#include <softgrains/scene/scene.h>

#include <string>
#include <vector>

namespace softgrains
{
class BinaryOut;
class BinaryIn;
/// snapshots/snapshot_NNNN.h5 in the run folder, plus snapshots.xdmf (a temporal collection of
/// two blocks: grains as points with radius, id, velocity, rotation; contacts as segments
/// between the grain centres, or centre to contact point for walls, with normal and tangential
/// force per unit thickness). Both are written atomically.
class SnapshotWriter
{
public:
  explicit SnapshotWriter(const std::string &run_directory);
  void write(const Scene &scene, const std::vector<Contact> &contacts, double h, double time);
  /// Checkpoint: the list of snapshots written so far (a resumed run continues it).
  void save_state(BinaryOut &out) const;
  void load_state(BinaryIn &in);

private:
  void write_xdmf() const;

  std::string directory_;
  struct Entry
  {
    std::string file;
    double      time;
    unsigned    n_grains, n_contacts, n_walls, n_nodes, n_cells;
  };
  std::vector<Entry> entries_;
};
} // namespace softgrains
