#pragma once
// A contact between a boundary node of a deformable grain (side a) and a rigid body (wall or
// disk) or a boundary segment of another deformable grain (side b): node-to-segment /
// node-to-line / node-to-disk, one relation plus the Signorini–Coulomb law, solved by the
// same NLGS as rigid contacts.
#include <softgrains/contact/contact.h>

namespace softgrains
{
struct NodeContact
{
  enum class Target : std::uint8_t
  {
    rigid,  ///< b is a rigid body of the Scene (wall or rigid disk)
    segment ///< b is a deformable grain; the segment (node0, node1) at parameter xi
  };
  std::uint32_t ga = 0, node = 0; ///< deformable grain and its boundary node
  Target        target = Target::rigid;
  std::uint32_t b = 0;            ///< rigid body index, or deformable grain index
  std::uint32_t node0 = 0, node1 = 0;
  double        xi = 0.;          ///< point on the segment: (1 - xi) x_node0 + xi x_node1
  Vec2          n, t, point;      ///< n from b into a
  double        gap = 0., mu = 0.;

  // Solver data. row_a / row_b: this contact's rows in the grains' condensed blocks.
  std::uint32_t row_a = 0, row_b = 0;
  Vec3          hn_b = Vec3::Zero(), ht_b = Vec3::Zero(), gn_b = Vec3::Zero(), gt_b = Vec3::Zero(); ///< rigid b
  double        w_nn = 0., w_nt = 0., w_tt = 0., gap_term = 0.;
  double        rn = 0., rt = 0.;
  ContactStatus status = ContactStatus::open;
  /// 1 + index in the detection list of this contact's mutual partner (link_mutual_pairs), 0 if
  /// none; w_pair: the normal-normal Delassus coupling of the two, set on the first of the pair
  /// only (the NLGS solves a frictionless pair as one 2x2 problem there).
  std::uint32_t mate   = 0;
  double        w_pair = 0.;

  /// Identifies the contact across steps for the warm start.
  std::uint64_t key() const
  {
    return (std::uint64_t(ga) << 44) ^ (std::uint64_t(node) << 30) ^ (std::uint64_t(target == Target::segment) << 29) ^
           std::uint64_t(b);
  }
};
} // namespace softgrains
