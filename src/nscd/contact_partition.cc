#include <softgrains/nscd/contact_partition.h>
#include <softgrains/core/parallel.h>

#include <metis.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace softgrains
{
unsigned part_process(unsigned q, unsigned K) { return parallel::owner(q, K); }

double ContactPartition::interface_fraction() const
{
  if (parts < 2)
    return 0.;
  std::size_t interior = 0;
  for (unsigned p = 0; p < parts; ++p)
    interior += rigid[p].size() + node[p].size() + rigid_passive[p].size() + node_passive[p].size();
  const std::size_t iface = rigid_interface.size() + node_interface.size();
  return iface + interior > 0 ? double(iface) / double(iface + interior) : 0.;
}

namespace
{
/// The NLGS work of one contact update, in units of about ten flops: the local law and, for a
/// node contact, the column updates of the grains' blocks (2k entries per grain of k rows, two
/// columns with friction). Only the ratios matter (METIS weights).
idx_t node_cost(const NodeContact &c, const std::vector<ContactBlock> &blocks, bool friction)
{
  std::size_t rows = blocks[c.ga].rows.size();
  if (c.target == NodeContact::Target::segment)
    rows += blocks[c.b].rows.size();
  return idx_t(4 + (friction ? 0.8 : 0.4) * double(rows));
}
constexpr idx_t kRigidCost = 4;
} // namespace

namespace
{
/// Whether a contact can move each rigid body: a body no contact moves (a wall of imposed
/// velocity: its G rows are zero) is no vertex of the graph.
std::vector<char> moved_bodies(const std::vector<Contact> &contacts, const std::vector<NodeContact> &node_contacts,
                               std::size_t n_bodies)
{
  std::vector<char> moved(n_bodies, 0);
  for (const Contact &c : contacts)
    {
      moved[c.a] |= !(c.gn_a.isZero(0.) && c.gt_a.isZero(0.));
      moved[c.b] |= !(c.gn_b.isZero(0.) && c.gt_b.isZero(0.));
    }
  for (const NodeContact &c : node_contacts)
    if (c.target == NodeContact::Target::rigid)
      moved[c.b] |= !(c.gn_b.isZero(0.) && c.gt_b.isZero(0.));
  return moved;
}
} // namespace

namespace
{
/// New part labels for `part` (METIS's) that keep as much as they can of `previous` (the last
/// partition's labels of the same vertices; empty: none), weighting each vertex by `weight`:
/// the K x K overlaps matched greedily, largest first (ties: lower new, then lower old label).
/// Only the labels change, not the cut: the FE work of a grain stays on its process (MoreauJean
/// follows the parts) unless its part really moved. Depends on the two partitions only, so it is
/// the same on every process.
void keep_labels(std::vector<idx_t> &part, const std::vector<idx_t> &previous, const std::vector<idx_t> &weight,
                 unsigned K)
{
  if (previous.size() != part.size())
    return;
  std::vector<std::uint64_t> overlap(std::size_t(K) * K, 0);
  for (std::size_t v = 0; v < part.size(); ++v)
    if (previous[v] >= 0 && previous[v] < idx_t(K))
      overlap[std::size_t(part[v]) * K + std::size_t(previous[v])] += std::uint64_t(weight[v]);
  std::vector<idx_t> label(K, -1);
  std::vector<char>  taken(K, 0);
  for (unsigned n = 0; n < K; ++n)
    {
      std::uint64_t best = 0;
      int           bn = -1, bo = -1;
      for (unsigned a = 0; a < K; ++a)
        if (label[a] < 0)
          for (unsigned o = 0; o < K; ++o)
            if (!taken[o] && (bn < 0 || overlap[std::size_t(a) * K + o] > best))
              best = overlap[std::size_t(a) * K + o], bn = int(a), bo = int(o);
      label[bn] = idx_t(bo), taken[bo] = 1;
    }
  for (idx_t &p : part)
    p = label[p];
}
} // namespace

ContactPartition partition_contacts(const std::vector<Contact> &contacts, const std::vector<NodeContact> &node_contacts,
                                    std::size_t n_bodies, const std::vector<ContactBlock> &blocks, unsigned parts,
                                    bool friction, const std::vector<std::uint32_t> &grain_fe_work,
                                    const ContactPartition *previous)
{
  ContactPartition out;
  const std::size_t n_contacts = contacts.size() + node_contacts.size();
  const std::size_t n_vertices = n_bodies + blocks.size();
  if (parts < 2 || n_contacts < kMinContactsPerPart * parts || n_vertices < 2 * parts)
    return out;

  // A rigid body that no contact moves (a wall of imposed velocity) is no vertex: a contact
  // with it belongs to the other body's part.
  const std::vector<char> moved = moved_bodies(contacts, node_contacts, n_bodies);

  // The graph: vertex b < n_bodies a rigid body, n_bodies + g grain g; one edge per pair of
  // bodies in contact (contacts between the same two bodies summed), no self loops.
  struct Edge
  {
    idx_t u, v, w;
  };
  std::vector<Edge>  edges;
  std::vector<idx_t> vwgt(n_vertices, 1); // a body without contacts weighs 1: METIS wants > 0
  edges.reserve(2 * n_contacts);
  auto add = [&](idx_t u, idx_t v, idx_t w) {
    const bool mu = u >= idx_t(n_bodies) || moved[u], mv = v >= idx_t(n_bodies) || moved[v];
    if (!mu || !mv) // with a passive body: all the work on the other
      {
        vwgt[mu ? u : v] += w;
        return;
      }
    vwgt[u] += (w + 1) / 2, vwgt[v] += (w + 1) / 2;
    if (u != v)
      edges.push_back({u, v, w}), edges.push_back({v, u, w});
  };
  for (const Contact &c : contacts)
    add(idx_t(c.a), idx_t(c.b), kRigidCost);
  for (const NodeContact &c : node_contacts)
    add(idx_t(n_bodies + c.ga), idx_t(c.target == NodeContact::Target::segment ? n_bodies + c.b : c.b),
        node_cost(c, blocks, friction));
  std::sort(edges.begin(), edges.end(), [](const Edge &x, const Edge &y) { return x.u != y.u ? x.u < y.u : x.v < y.v; });
  std::vector<idx_t> xadj(n_vertices + 1, 0), adjncy, adjwgt;
  adjncy.reserve(edges.size()), adjwgt.reserve(edges.size());
  for (std::size_t i = 0; i < edges.size(); ++i)
    {
      if (i > 0 && edges[i].u == edges[i - 1].u && edges[i].v == edges[i - 1].v)
        {
          adjwgt.back() += edges[i].w;
          continue;
        }
      adjncy.push_back(edges[i].v), adjwgt.push_back(edges[i].w);
      ++xadj[edges[i].u + 1];
    }
  for (std::size_t v = 0; v < n_vertices; ++v)
    xadj[v + 1] += xadj[v];

  // A second balance constraint, the grains' FE work (grain_fe_work: under MPI the FE work of a
  // grain is done by its part's process): METIS then balances both (METIS manual 5.1, Sec. 3.1.1).
  const bool fe = !grain_fe_work.empty();
  if (fe && grain_fe_work.size() != blocks.size())
    throw std::logic_error("partition_contacts: one FE weight per grain expected");
  const auto fe_weight = [&](std::size_t g) { return idx_t(std::max<std::uint32_t>(1, grain_fe_work[g])); };
  idx_t              ncon = fe ? 2 : 1;
  std::vector<idx_t> weights; // [NLGS, FE] per vertex
  if (fe)
    {
      weights.assign(2 * n_vertices, 0);
      for (std::size_t v = 0; v < n_vertices; ++v)
        weights[2 * v] = vwgt[v];
      for (std::size_t g = 0; g < blocks.size(); ++g)
        weights[2 * (n_bodies + g) + 1] = fe_weight(g);
    }
  std::vector<idx_t> part(n_vertices, 0);
  if (!adjncy.empty())
    {
      idx_t options[METIS_NOPTIONS];
      METIS_SetDefaultOptions(options);
      options[METIS_OPTION_NUMBERING] = 0;
      idx_t nv = idx_t(n_vertices), np = idx_t(parts), cut = 0;
      idx_t *vw = fe ? weights.data() : vwgt.data();
      // Recursive bisection for a few parts, k-way beyond (METIS manual 5.1, Sec. 5.5).
      const int status = parts <= 8 ? METIS_PartGraphRecursive(&nv, &ncon, xadj.data(), adjncy.data(), vw,
                                                               nullptr, adjwgt.data(), &np, nullptr, nullptr, options,
                                                               &cut, part.data())
                                    : METIS_PartGraphKway(&nv, &ncon, xadj.data(), adjncy.data(), vw, nullptr,
                                                          adjwgt.data(), &np, nullptr, nullptr, options, &cut, part.data());
      if (status != METIS_OK)
        throw std::runtime_error("METIS could not partition the contact graph (" + std::to_string(n_vertices) +
                                 " bodies, " + std::to_string(n_contacts) + " contacts), status " +
                                 std::to_string(status));
    }

  if (previous != nullptr && previous->parts == parts && previous->body_part.size() == n_bodies &&
      previous->grain_part.size() == blocks.size())
    {
      // Grains weigh their FE work (what a relabelled part would move between processes), rigid bodies 1.
      std::vector<idx_t> before(n_vertices), weight(n_vertices, 1);
      std::copy(previous->body_part.begin(), previous->body_part.end(), before.begin());
      std::copy(previous->grain_part.begin(), previous->grain_part.end(), before.begin() + n_bodies);
      for (std::size_t g = 0; g < blocks.size(); ++g)
        weight[n_bodies + g] = fe ? fe_weight(g) : 1;
      keep_labels(part, before, weight, parts);
    }
  out.parts = parts;
  out.body_part.assign(part.begin(), part.begin() + n_bodies);
  out.grain_part.assign(part.begin() + n_bodies, part.end());
  classify_contacts(out, contacts, node_contacts);
  return out;
}

void classify_contacts(ContactPartition &out, const std::vector<Contact> &contacts,
                       const std::vector<NodeContact> &node_contacts)
{
  const unsigned parts = out.parts;
  if (parts < 2)
    return;
  const std::size_t       n_bodies = out.body_part.size(), n_grains = out.grain_part.size();
  const std::vector<char> moved    = moved_bodies(contacts, node_contacts, n_bodies);
  for (auto *lists : {&out.rigid, &out.node, &out.rigid_passive, &out.node_passive, &out.boundary_bodies,
                      &out.boundary_grains, &out.inner_bodies})
    lists->assign(parts, {});
  out.rigid_interface.clear(), out.node_interface.clear();
  // 0: untouched, 1: interior contacts only, 2: an interface contact.
  std::vector<char> body_mark(n_bodies, 0), grain_mark(n_grains, 0);
  auto mark = [](char &m, bool iface) { m = std::max<char>(m, iface ? 2 : 1); };
  for (std::size_t i = 0; i < contacts.size(); ++i)
    {
      const Contact &c  = contacts[i];
      unsigned pa = out.body_part[c.a], pb = out.body_part[c.b];
      if (!moved[c.a])
        pa = pb;
      else if (!moved[c.b])
        pb = pa;
      if (!moved[c.a] || !moved[c.b])
        out.rigid_passive[pa].push_back(std::uint32_t(i));
      else if (pa == pb)
        out.rigid[pa].push_back(std::uint32_t(i));
      else
        out.rigid_interface.push_back(std::uint32_t(i));
      if (moved[c.a])
        mark(body_mark[c.a], pa != pb);
      if (moved[c.b])
        mark(body_mark[c.b], pa != pb);
    }
  for (std::size_t i = 0; i < node_contacts.size(); ++i)
    {
      const NodeContact &c   = node_contacts[i];
      const bool         seg = c.target == NodeContact::Target::segment;
      const unsigned     pa = out.grain_part[c.ga];
      const unsigned     pb = seg ? out.grain_part[c.b] : moved[c.b] ? out.body_part[c.b] : pa;
      if (!seg && !moved[c.b])
        out.node_passive[pa].push_back(std::uint32_t(i));
      else if (pa == pb)
        out.node[pa].push_back(std::uint32_t(i));
      else
        out.node_interface.push_back(std::uint32_t(i));
      mark(grain_mark[c.ga], pa != pb);
      if (seg)
        mark(grain_mark[c.b], pa != pb);
      else if (moved[c.b])
        mark(body_mark[c.b], pa != pb);
    }
  for (std::size_t b = 0; b < n_bodies; ++b)
    if (body_mark[b] == 2)
      out.boundary_bodies[out.body_part[b]].push_back(std::uint32_t(b));
    else if (body_mark[b] == 1)
      out.inner_bodies[out.body_part[b]].push_back(std::uint32_t(b));
  for (std::size_t g = 0; g < n_grains; ++g)
    if (grain_mark[g] == 2)
      out.boundary_grains[out.grain_part[g]].push_back(std::uint32_t(g));

  // The working copy's layout: moved (or untouched) bodies sorted by part into their slots,
  // walls in place; the identity when node contacts index moved rigid bodies.
  out.velocity_slot.resize(n_bodies);
  std::iota(out.velocity_slot.begin(), out.velocity_slot.end(), 0u);
  out.threads_ok = std::none_of(node_contacts.begin(), node_contacts.end(), [&](const NodeContact &c) {
    return c.target == NodeContact::Target::rigid && moved[c.b];
  });
  if (out.threads_ok)
    {
      std::vector<char> wall(n_bodies, 0); // read by a contact, moved by none
      for (const Contact &c : contacts)
        wall[c.a] |= !moved[c.a], wall[c.b] |= !moved[c.b];
      for (const NodeContact &c : node_contacts)
        if (c.target == NodeContact::Target::rigid)
          wall[c.b] = 1;
      std::vector<std::uint32_t> slots, bodies;
      for (std::uint32_t b = 0; b < n_bodies; ++b)
        if (!wall[b])
          slots.push_back(b);
      bodies = slots;
      std::stable_sort(bodies.begin(), bodies.end(),
                       [&](std::uint32_t x, std::uint32_t y) { return out.body_part[x] < out.body_part[y]; });
      for (std::size_t i = 0; i < slots.size(); ++i)
        out.velocity_slot[bodies[i]] = slots[i];
    }
}
} // namespace softgrains
