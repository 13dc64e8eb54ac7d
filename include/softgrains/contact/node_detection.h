#pragma once
// Detection for deformable grains: node-to-line (walls), node-to-disk (rigid grains) and
// node-to-segment (other deformable grains, both directions).
#include <softgrains/contact/node_contact.h>
#include <softgrains/scene/scene.h>

#include <vector>

namespace softgrains
{
/// Every boundary node of every deformable grain against every wall and every rigid disk
/// within the alert distance. Output sorted by key(). Cost: boundary nodes x (walls + disks
/// near the grain's bounding box).
void detect_node_contacts(const Scene &scene, double alert, std::vector<NodeContact> &out);

/// Links mutual node-to-segment pairs in a list sorted by key(): node a of grain A on a
/// segment of B whose nearer end is B's node b, and b on a segment of A whose nearer end is a.
/// Their normal rows are nearly the same row, which Gauss-Seidel splits between the two only
/// slowly; NodeContact::mate lets the NLGS solve the pair as one problem (docs/design.md,
/// "Mutual node-to-segment pairs"). Called by detect_node_contacts.
void link_mutual_pairs(std::vector<NodeContact> &contacts);
} // namespace softgrains
