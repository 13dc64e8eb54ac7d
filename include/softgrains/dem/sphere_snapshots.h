#pragma once
// Snapshots of a sphere scene for ParaView: one VTU file of points per snapshot (centre, radius,
// velocity, angular velocity, material, body, its contacts' count) in <run>/snapshots/, indexed by
// time in <run>/snapshots.pvd (use ParaView's Glyph filter, sphere, scaled by 'radius'), and beside
// it one of the sphere contacts (contacts_NNNN.vtu, part 1 of the collection: a line between the
// centres of each touching pair with its normal and tangential force: the force chains; ParaView's
// Tube filter, scaled by 'normal_force'). Every file is written atomically.
#include <softgrains/dem/dem_stepper.h>
#include <softgrains/dem/sphere_observables.h>

#include <string>
#include <vector>

namespace softgrains
{
class BinaryOut;
class BinaryIn;

class SphereSnapshots
{
public:
  /// enabled = false: write() does nothing (Output/Snapshots = false).
  SphereSnapshots(const std::string &run_directory, bool enabled);
  void write(const Particles &p, const Domain &d, const DemStepper &stepper);
  unsigned count() const { return static_cast<unsigned>(times_.size()); }
  /// Checkpoints: the snapshots written so far (the next one's number, the collection's list).
  void save_state(BinaryOut &out) const;
  void load_state(BinaryIn &in);

private:
  void write_contacts(const Particles &p, const Domain &d, const std::vector<PairContactForce> &forces);

  std::string         dir_;
  bool                enabled_;
  std::vector<double> times_;
};
} // namespace softgrains
