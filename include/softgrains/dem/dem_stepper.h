#pragma once
// Explicit DEM time stepping of rigid spheres and clumps (velocity Verlet, as LAMMPS' fix
// nve/sphere): half kick, drift (and the box's affine strain), forces, half kick. The forces are
// the ones the scene asks for only: contacts by their laws, walls if there are any, gravity if it
// is not zero, background damping if its coefficients are not zero (Göncü & Luding, Table 1:
// gamma_r, gamma_rot).
//
// Invariant checked at every list build and every 1000 steps, sphere pairs and wall contacts
// alike: the time step resolves the stiffest contact (omega dt <= 0.5 with
// omega^2 = k_n(delta)/m_eff) and no overlap exceeds the smaller sphere's radius (its centre would
// be inside the other; Göncü & Luding's softest packings reach 0.3 R in force chains); otherwise it stops
// with NumericalError naming the parameter to change, rather than integrating an unstable step.
//
// Under MPI (core/parallel.h) every process holds every body and integrates all of them; the forces
// are split: the bodies are grouped, once, into chunks of neighbours in space (Morton order of
// their positions at construction), each process owns a contiguous run of chunks and computes the
// pairs and wall contacts that touch its bodies, and the forces and torques of its bodies are
// gathered by all (one MPI_Allgatherv per step). A body's force is summed in the serial pair order
// and the sums over bodies (the virial, the wall forces) are summed chunk by chunk, so a run is the
// same bit for bit whatever the process count (docs/design.md, "MPI for spheres").
#include <softgrains/dem/contact_law.h>
#include <softgrains/dem/domain.h>
#include <softgrains/dem/neighbour_list.h>
#include <softgrains/dem/particles.h>
#include <softgrains/dem/walls.h>

namespace softgrains
{
class BinaryOut;
class BinaryIn;

struct DemSettings
{
  double dt                  = 0.;  ///< s, > 0
  double skin                = 0.;  ///< Verlet-list skin [m], > 0
  Vec3   gravity             = Vec3::Zero();
  double translational_damping = 0.; ///< gamma_r: F = -gamma_r v [kg/s]
  double rotational_damping    = 0.; ///< gamma_rot: T = -gamma_rot r^2 omega, r the first sphere's radius [kg/s]
};

class DemStepper
{
public:
  DemStepper(Particles &particles, Domain &domain, Walls &walls, const ContactLaws &laws, const DemSettings &s);

  /// The time step that resolves a binary collision of the scene's lightest, smallest pair (and of
  /// that sphere with a wall) with steps_per_contact steps: min t_c / steps_per_contact.
  static double time_step(const Particles &p, const ContactLaws &laws, double steps_per_contact, bool walls);

  /// One step of length settings().dt. With the virial asked for, virial() is that of this step.
  void step(bool want_virial = false);

  double time() const { return time_; }
  unsigned long steps() const { return steps_; }
  const DemSettings &settings() const { return s_; }
  /// Sum over contacts of f_j ⊗ (x_j - x_i) (sphere pairs; walls not included) [N m]: the
  /// contact stress is virial() / V, compressive positive.
  const Mat3 &virial() const { return virial_; }
  /// The pairs with their histories and sliding flags as of the last step. Collective under MPI:
  /// the first call after a step gathers the pairs of the other processes' bodies (every process
  /// runs the same protocol, so all call it at the same points).
  const NeighbourList &pairs() const;
  const ContactLaws   &laws() const { return *laws_; }
  /// The largest share of the pair list one process computes (1 with one process; the pairs
  /// between two processes' bodies are computed by both). Collective under MPI.
  double pair_share() const;
  /// Other laws from the next step on (the same pairs: e.g. other friction); the histories stay.
  void set_laws(const ContactLaws &laws) { laws_ = &laws; }

  /// Checkpoints: what the steps change, of the stepper and of the bodies, box and walls it
  /// moves (positions, velocities, orientations, the box's sides and rate, the walls' places;
  /// the list with its histories, the forces of the last step, the clock, the chunks), so that a
  /// stepper built on the same scene and loaded continues the saved run bit for bit, with any
  /// process count. The laws are the caller's (set_laws). save_state is collective under MPI
  /// (it gathers the pairs); every process loads.
  void save_state(BinaryOut &out) const;
  void load_state(BinaryIn &in);

private:
  void kick(double half_dt);
  void drift();
  void compute_forces(bool want_virial);
  void wall_forces();
  /// The contact of sphere s with wall w: false when they do not touch; else c's overlap, normal
  /// and radius, and the wall's velocity.
  bool wall_contact_point(unsigned w, unsigned s, ContactPoint &c, Vec3 &wall_v) const;
  void check_contacts() const;
  void rebuild();
  /// The sphere-wall pairs that may touch before the next candidate update, per chunk of this
  /// process, in the loop order of wall_forces (see wall_candidates_).
  void find_wall_candidates();
  /// The chunks of the bodies in `order` (chunk_bodies_), or in the Morton order of their
  /// positions when it is empty; then this process's share.
  void partition(std::vector<unsigned> order = {});
  void select_local_pairs();
  void save_local_pairs() const;
  void share_forces(bool want_virial);

  Particles         &p_;
  Domain            &d_;
  Walls             &w_;
  const ContactLaws *laws_;
  DemSettings        s_;
  mutable NeighbourList list_;
  // The force split (see above). Bodies of chunk c: chunk_bodies_[chunk_start_[c] .. chunk_start_[c + 1]);
  // this process's chunks [my_begin_, my_end_); the chunks of process r [rank_begin_[r], rank_begin_[r + 1]).
  std::vector<unsigned>       chunk_of_, chunk_bodies_, chunk_start_, rank_begin_, chunk_owner_;
  unsigned                    my_begin_ = 0, my_end_ = 0;
  std::vector<char>           mine_;        ///< per body: of this process's chunks
  // With several processes: the pairs touching this process's bodies (copies, the list's order)
  // and their places in the list; one process computes on the list itself.
  mutable std::vector<std::vector<PairEntry>> local_;
  std::vector<std::vector<std::size_t>> local_index_;
  mutable bool                pairs_shared_ = true;
  std::vector<Mat3>           chunk_virial_;
  std::vector<Vec3>           chunk_wall_;  ///< [chunk * walls + wall]
  mutable std::vector<double> send_, receive_;
  std::vector<int>            counts_;
  std::vector<Vec3>  force_, torque_;
  std::vector<std::vector<Vec3>> wall_xi_; ///< per wall, per sphere
  // Wall contact candidates: (sphere, wall) with a gap below 2 skins when found (at each list
  // build, and when a moving wall has travelled half a skin since): a sphere moves less than a
  // skin between two builds (the list's rebuild criterion), so the others cannot touch. Every
  // pair is a candidate when a periodic axis is not normal to every wall.
  std::vector<std::vector<std::pair<unsigned, unsigned>>> wall_candidates_; ///< per chunk
  std::vector<double> wall_travel_; ///< per plane, since the candidates were found
  std::vector<Vec3>  L_world_; ///< clumps: angular momentum about the centre of mass, world frame
  double             wall_w2max_ = 0., wall_overlap_ = 0.; ///< of the wall contacts at the last force evaluation
  Mat3               virial_ = Mat3::Zero();
  double             time_   = 0.;
  unsigned long      steps_  = 0;
};
} // namespace softgrains
