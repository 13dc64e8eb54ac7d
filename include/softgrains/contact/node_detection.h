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
} // namespace softgrains
