#pragma once
// Observables of one (stable) state: packing, connectivity, granular stress, forces.
#include <softgrains/contact/contact.h>
#include <softgrains/contact/node_contact.h>
#include <softgrains/scene/scene.h>

#include <Eigen/Dense>
#include <vector>

namespace softgrains
{
struct ObservableSettings
{
  /// A contact carries force if f_n > threshold * <f_n> (mean over all closed grain contacts);
  /// below that the NLGS tolerance cannot tell the force from zero.
  double force_threshold = 1e-6;
  /// The bulk window is the box inset by this many mean diameters on every side.
  double bulk_margin = 3.;
  double mean_diameter = 1e-3;
  /// Radical Voronoi cells of the grains (Cantor 2020's Voronoi strain); off unless asked for.
  bool voronoi = false;
  /// b of Eq. 5 from a single-grain calibration: with b > 0 the run's summary fits phi_max of
  /// Eq. 6 and evaluates Eq. 7; 0 = skip.
  double single_grain_b = 0.;
  /// phi_p,max of the same Eq. 5 fit: with b, the summary evaluates Eq. 3 and Eq. 4 (the
  /// single grain at the same volumetric strain); 0 = skip.
  double single_grain_phi_max = 0.;
};

/// Rattlers (documented criterion): a grain is a rattler if it has fewer than
/// c_min force-carrying contacts with non-rattler grains or walls, c_min = 2 if the scene has
/// friction (a frictional disk can balance two forces) and 3 if not (d + 1 in 2D); removed
/// iteratively until no grain is left below c_min.
struct StateObservables
{
  double phi = 0., phi_bulk = 0.;
  double Z = 0.;            ///< 2 N_c / N_p, N_c = force-carrying grain pairs
  double Z_star = 0.;       ///< same without rattlers
  double Z_star_bulk = 0.;  ///< mean non-rattler contacts of non-rattler grains in the bulk window
  double rattler_fraction = 0.;
  unsigned n_force_pairs = 0, n_bulk_grains = 0;
  Eigen::Matrix2d sigma = Eigen::Matrix2d::Zero(); ///< Love–Weber, compression positive, Pa
  double sigma1 = 0., sigma2 = 0., P_sigma = 0.;
  /// Mean stress of the wall contact forces alone, -(1/2V) sum f . (x_c - box centre): P when the
  /// walls are frictionless and at rest; with wall friction the side walls carry part of the load
  /// (a Janssen effect), and P_walls, not P, is what P_sigma equals once the grains are at rest.
  double P_walls = 0.;
  double mean_f = 0., mean_l = 0., sigma_l = 0.; ///< <f> N/m, <l> m, sigma_l = <f><l>/d^2
  double eq1_ratio = 0.;        ///< phi Z sigma_l / (pi P) (Cantor 2020, Eq. 1; 1 if it holds)
  double sliding_fraction = 0.; ///< of force-carrying grain contacts with mu > 0
  double kinetic_energy = 0.;
  /// The translational kinetic energy of the rattlers (cage motion: no force network moves).
  double rattler_translational_kinetic_energy = 0.;
  double max_penetration = 0.;  ///< m, over all contacts, at the current positions
  double max_cone_excess = 0.;  ///< max (|f_t| - mu f_n) / <f_n>, <= 0 when Coulomb holds
  Vec2   box_lo = Vec2::Zero(), box_hi = Vec2::Zero();
  /// With ObservableSettings::voronoi: the radical Voronoi cell area of every grain (rigid
  /// first, then deformable; a deformable grain enters with its centroid and the radius of a
  /// disk of its current area), clipped to the box, and their sum.
  std::vector<double> voronoi_area;
  double              voronoi_total = 0.;
};

/// The normal force the grains exert on each wall [N/m]: the normal impulses of its contacts
/// (rigid and node contacts) over the step length h; zeros when h = 0 (before the first step).
std::vector<double> wall_normal_forces(const Scene &scene, const std::vector<Contact> &contacts,
                                       const std::vector<NodeContact> &node_contacts, double h);

/// The box is the rectangle [lo, hi] (inner faces of the walls); P the applied pressure.
/// Deformable grains (numbered after the rigid ones in the counts) enter through their node
/// contacts: node contacts between the same two bodies form one pair whose force is their sum
/// (a pair counts once however many node contacts it has), the branch vector joins the
/// centroids, and the stress takes every node force at its own point.
StateObservables measure_state(const Scene &scene, const std::vector<Contact> &contacts,
                               const std::vector<NodeContact> &node_contacts, double h, const Vec2 &lo, const Vec2 &hi,
                               double P, const ObservableSettings &s);
} // namespace softgrains
