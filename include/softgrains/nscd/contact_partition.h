#pragma once
// One step's contact problem cut into parts for the subdomain ordering of the NLGS
// ('Ordering = subdomains'; issue #23; docs/design.md, "MPI: the contact solve in subdomains").
//
// The bodies (rigid bodies and walls, then deformable grains) are the vertices of the contact
// graph, the contacts its edges; METIS cuts the graph into K parts, weighting a vertex by the
// NLGS work of its contacts and an edge by its contact's. A contact whose two bodies lie in the
// same part is interior to it; a contact between parts is on the interface. Interior sets of
// different parts share no body (but walls of imposed velocity, whose contacts a part sweeps
// after its others), so a sweep in the order [part 0, ..., part K-1, interface] can sweep the
// parts on different processes (each its block of parts, on its threads)
// and the interface on all of them alike, once the states of the bodies it touches have been
// exchanged: the same numbers at any process count up to K, a serial NLGS in another order than
// the detection's (it converges to the same tolerance).
//
// Every process computes the same partition from the same replicated contact lists (METIS is
// deterministic for the same input), so no partition is ever sent.
#include <softgrains/contact/contact.h>
#include <softgrains/contact/node_contact.h>
#include <softgrains/nscd/contact_block.h>

#include <cstdint>
#include <vector>

namespace softgrains
{
struct ContactPartition
{
  /// 1: not partitioned (the whole problem in list order, alike on every process).
  unsigned parts = 1;
  /// Part of each rigid body (index into the velocities) and of each deformable grain.
  std::vector<std::uint32_t> body_part, grain_part;
  /// Per part, in list order: its interior rigid contacts and node contacts ...
  std::vector<std::vector<std::uint32_t>> rigid, node;
  /// ... and, swept after them, its contacts with a body no contact moves (a wall of imposed
  /// velocity, shared by the parts: kept apart so that threads sweeping different parts never
  /// write to the same body, not even its unchanged velocity).
  std::vector<std::vector<std::uint32_t>> rigid_passive, node_passive;
  /// Per part: its bodies and grains touched by an interface contact (their states are sent
  /// after each interior sweep) ...
  std::vector<std::vector<std::uint32_t>> boundary_bodies, boundary_grains;
  /// ... and its bodies touched by interior contacts only (their velocities are sent at the end).
  std::vector<std::vector<std::uint32_t>> inner_bodies;
  /// The interface contacts, in list order.
  std::vector<std::uint32_t> rigid_interface, node_interface;
  /// Where the subdomain sweep keeps rigid body b's velocity in its working copy: the bodies
  /// that contacts move, part by part (so that threads sweeping different parts write to
  /// different cache lines), in the slots of such bodies; a wall of imposed velocity keeps its
  /// own index (the node contacts read walls by body index). The identity when a node contact
  /// moves a rigid body (mixed scenes: the node contacts index the bodies directly; the parts
  /// are then swept one after the other, not on threads).
  std::vector<std::uint32_t> velocity_slot;
  /// Whether threads may sweep different parts side by side: false when a node contact moves a
  /// rigid body (velocity_slot is then the identity and the parts share the global velocities).
  bool                       threads_ok = false;

  /// Contacts on the interface over all contacts (0 when not partitioned).
  double interface_fraction() const;
};

/// The process that sweeps part q of K (and, under MPI, does the FE work of its grains):
/// contiguous blocks of parts in rank order (core/parallel.h's owner()).
unsigned part_process(unsigned q, unsigned K);

/// Below this many contacts per part the problem is not cut (parts = 1: swept whole on every
/// process): a sweep's exchange would cost more than the split saves. The rule depends on the
/// problem only, so the result stays the same at any process count.
constexpr std::size_t kMinContactsPerPart = 32;

/// The partition of the contact lists into `parts` parts (parts = 1 when parts < 2 or the
/// problem is small). `n_bodies`: the number of rigid bodies (velocities); blocks: the grains'
/// condensed blocks (their rows weigh the node contacts' work). `grain_fe_work` (one per grain,
/// or empty): the grains' FE work (their DOFs), balanced between the parts as a second METIS
/// constraint. `previous`: the last partition, whose part labels the new one keeps where it can
/// (the same cut, relabelled: fewer grains change process).
ContactPartition partition_contacts(const std::vector<Contact> &contacts, const std::vector<NodeContact> &node_contacts,
                                    std::size_t n_bodies, const std::vector<ContactBlock> &blocks, unsigned parts,
                                    bool friction, const std::vector<std::uint32_t> &grain_fe_work = {},
                                    const ContactPartition *previous = nullptr);

/// The lists of `contacts` and `node_contacts` under the parts of the bodies and grains that P
/// holds (P.body_part, P.grain_part, from partition_contacts at an earlier step): a step's
/// contacts classified without a new METIS partition.
void classify_contacts(ContactPartition &P, const std::vector<Contact> &contacts,
                       const std::vector<NodeContact> &node_contacts);
} // namespace softgrains
