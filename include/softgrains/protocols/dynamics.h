#pragma once
// Protocol "dynamics": free dynamics of the scene (its grains, walls and gravity) for a given
// duration, with a time series of energies, momenta and wall forces at a chosen interval and
// snapshots at another (subsection Dynamics).
#include <softgrains/protocols/protocol.h>

#include <string>
#include <vector>

namespace softgrains
{
class Scene;
class MoreauJean;

struct DynamicsSettings
{
  double duration          = 0.1; ///< s of simulated time
  double series_interval   = 1e-3; ///< s between two rows of timeseries.csv (0: every step)
  double snapshot_interval = 0.;   ///< s between two snapshots (0: at the start and the end only)
};

/// One row of timeseries.csv: the scene's energies and momenta at one instant.
struct DynamicsRow
{
  double        time = 0.;
  unsigned long step = 0;
  double        kinetic = 0., translational = 0.; ///< J/m; translational: of the centres of mass
  double        elastic = 0.;   ///< strain energy of the deformable grains, J/m
  double        potential = 0.; ///< of gravity, -sum m g.x_c, J/m
  Vec2          momentum = Vec2::Zero();    ///< sum of m v, kg m/s per m
  double        angular_momentum = 0.;      ///< about the origin (z), kg m^2/s per m
  unsigned      contacts = 0;               ///< carrying force (r_n > 0)
  unsigned      sweeps   = 0;               ///< of the contact solve of the last step
  std::vector<Vec2>   wall_position;        ///< the point of each wall's line
  std::vector<double> wall_force;           ///< normal force the grains exert on each wall, N/m
  double total() const { return kinetic + elastic + potential; }
};

/// The row of the scene's current state (the impulses of the stepper's last step).
DynamicsRow measure_dynamics(const Scene &scene, const MoreauJean &stepper);

class DynamicsProtocol : public Protocol
{
public:
  /// Subsection "Dynamics".
  static void declare_parameters(dealii::ParameterHandler &prm);
  static void parse_parameters(dealii::ParameterHandler &prm, RunParameters &p, bool selected);

  std::string name() const override { return "dynamics"; }
  bool        resumable() const override { return false; }
  int         run(const RunParameters &p, bool resume) const override;
};
} // namespace softgrains
