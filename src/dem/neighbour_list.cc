#include <softgrains/dem/neighbour_list.h>
#include <softgrains/core/types.h>
#include <softgrains/io/binary_stream.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace softgrains
{
std::size_t NeighbourList::n_pairs() const
{
  std::size_t n = 0;
  for (const auto &l : by_law)
    n += l.size();
  return n;
}

void NeighbourList::save_state(BinaryOut &out) const
{
  out.put(skin_), out.put(range_), out.put(x_at_build_), out.put(L_at_build_), out.put(std::uint64_t(builds_));
  out.put(std::uint64_t(by_law.size()));
  for (const auto &list : by_law)
    {
      out.put(std::uint64_t(list.size()));
      for (const PairEntry &e : list)
        {
          out.put(e.i), out.put(e.j), out.put(e.sliding), out.put(e.xi);
          for (int k = 0; k < 3; ++k)
            out.put(e.shift[k]);
        }
    }
}

void NeighbourList::load_state(BinaryIn &in)
{
  in.get(skin_), in.get(range_), in.get(x_at_build_), in.get(L_at_build_);
  builds_ = static_cast<unsigned long>(in.get<std::uint64_t>());
  by_law.resize(in.count(8));
  for (auto &list : by_law)
    {
      list.resize(in.count(36));
      for (PairEntry &e : list)
        {
          in.get(e.i), in.get(e.j), in.get(e.sliding), in.get(e.xi);
          for (int k = 0; k < 3; ++k)
            in.get(e.shift[k]);
        }
    }
}

void NeighbourList::build(const Particles &p, const Domain &dom, double skin, const std::vector<std::uint8_t> &law_of_pair,
                          unsigned n_materials, unsigned n_laws)
{
  const unsigned n = p.n_spheres();
  skin_            = skin;
  double rmax      = 0.;
  for (double R : p.radius)
    rmax = std::max(rmax, R);
  range_             = 2. * rmax + skin;
  const double range = range_;

  // The cell grid: along a periodic axis the box (its side must hold two ranges: one image per
  // pair), along a bounded one the spheres' extent.
  wrapped_.resize(n);
  Vec3 lo = dom.lo, ext = dom.L;
  Vec3 bmin = Vec3::Constant(1e300), bmax = Vec3::Constant(-1e300);
  for (unsigned s = 0; s < n; ++s)
    {
      wrapped_[s] = dom.wrap(p.sphere_x[s]);
      if (!wrapped_[s].allFinite())
        throw NumericalError("DEM: sphere " + std::to_string(s) + " has a position that is not finite");
      bmin = bmin.cwiseMin(wrapped_[s]);
      bmax = bmax.cwiseMax(wrapped_[s]);
    }
  int nc[3];
  for (int k = 0; k < 3; ++k)
    {
      if (dom.periodic[k])
        {
          if (dom.L[k] < 2. * range)
            throw NumericalError("DEM: the periodic box side " + std::to_string(k) + " (" + std::to_string(dom.L[k]) +
                                 " m) is less than twice the neighbour range 2 R_max + skin (" +
                                 std::to_string(range) + " m): more spheres are needed for this box");
        }
      else
        {
          lo[k]  = n ? bmin[k] : 0.;
          ext[k] = n ? std::max(bmax[k] - bmin[k], 1e-300) : 1.;
        }
      nc[k] = std::max(1, std::min(static_cast<int>(ext[k] / range), 1 << 10)); // cells >= range
    }
  const long ncells = static_cast<long>(nc[0]) * nc[1] * nc[2];
  if (ncells > 64L * std::max(n, 1u) + 64)
    for (int k = 0; k < 3; ++k) // a sparse scene in a huge extent: fewer, larger cells
      nc[k] = std::max(1, static_cast<int>(nc[k] / std::cbrt(double(ncells) / (64. * std::max(n, 1u)))));
  const long nct = static_cast<long>(nc[0]) * nc[1] * nc[2];
  auto       cell_index = [&](const Vec3 &x, int c[3]) {
    for (int k = 0; k < 3; ++k)
      c[k] = std::clamp(static_cast<int>((x[k] - lo[k]) / ext[k] * nc[k]), 0, nc[k] - 1);
    return (static_cast<long>(c[2]) * nc[1] + c[1]) * nc[0] + c[0];
  };
  cell_of_.resize(n);
  cell_start_.assign(nct + 1, 0);
  for (unsigned s = 0; s < n; ++s)
    {
      int c[3];
      cell_of_[s] = static_cast<int>(cell_index(wrapped_[s], c));
      ++cell_start_[cell_of_[s] + 1];
    }
  for (long c = 0; c < nct; ++c)
    cell_start_[c + 1] += cell_start_[c];
  sorted_.resize(n);
  {
    std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (unsigned s = 0; s < n; ++s)
      sorted_[fill[cell_of_[s]]++] = static_cast<int>(s);
  }

  // The new lists, each pair's history taken from the old list (same order: a merge).
  std::vector<std::vector<PairEntry>> old = std::move(by_law);
  by_law.assign(n_laws, {});
  std::vector<std::size_t> cursor(n_laws, 0);
  std::vector<long>        neighbour_cells;
  std::vector<unsigned>    js;
  for (unsigned i = 0; i < n; ++i)
    {
      int c[3];
      cell_index(wrapped_[i], c);
      neighbour_cells.clear();
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx)
            {
              int  cc[3] = {c[0] + dx, c[1] + dy, c[2] + dz};
              bool skip  = false;
              for (int k = 0; k < 3; ++k)
                if (cc[k] < 0 || cc[k] >= nc[k])
                  {
                    if (!dom.periodic[k])
                      skip = true;
                    else
                      cc[k] = (cc[k] + nc[k]) % nc[k];
                  }
              if (skip)
                continue;
              const long id = (static_cast<long>(cc[2]) * nc[1] + cc[1]) * nc[0] + cc[0];
              if (std::find(neighbour_cells.begin(), neighbour_cells.end(), id) == neighbour_cells.end())
                neighbour_cells.push_back(id);
            }
      js.clear();
      for (long id : neighbour_cells)
        for (int k = cell_start_[id]; k < cell_start_[id + 1]; ++k)
          {
            const unsigned j = static_cast<unsigned>(sorted_[k]);
            if (j <= i || p.body[j] == p.body[i])
              continue;
            const Vec3   d   = dom.minimum_image(wrapped_[j] - wrapped_[i]);
            const double cut = p.radius[i] + p.radius[j] + skin;
            if (d.squaredNorm() < cut * cut)
              js.push_back(j);
          }
      std::sort(js.begin(), js.end());
      for (unsigned j : js)
        {
          PairEntry e;
          e.i = i;
          e.j = j;
          // The image of j seen by i, against the unwrapped positions the steps use.
          const Vec3 raw = p.sphere_x[j] - p.sphere_x[i];
          const Vec3 d   = dom.minimum_image(raw);
          for (int k = 0; k < 3; ++k)
            e.shift[k] = dom.periodic[k] ? static_cast<std::int8_t>(std::lround((d[k] - raw[k]) / dom.L[k])) : 0;
          const unsigned law = law_of_pair[p.material[i] * (n_materials + 1) + p.material[j]];
          auto          &o   = old.size() > law ? old[law] : old.emplace_back();
          std::size_t   &q   = cursor[law];
          while (q < o.size() && (o[q].i < i || (o[q].i == i && o[q].j < j)))
            ++q;
          if (q < o.size() && o[q].i == i && o[q].j == j)
            {
              e.xi      = o[q].xi;
              e.sliding = o[q].sliding;
            }
          by_law[law].push_back(e);
        }
    }
  x_at_build_ = p.sphere_x;
  L_at_build_ = dom.L;
  ++builds_;
}

bool NeighbourList::needs_rebuild(const Particles &p, const Domain &dom) const
{
  if (x_at_build_.size() != p.n_spheres())
    return true;
  // The displacement in the box's current frame: the build position mapped affinely by the box's
  // strain since the build (which moves a pair's image with it), against the current one.
  Vec3   scale  = Vec3::Ones();
  double strain = 0.;
  for (int k = 0; k < 3; ++k)
    if (dom.periodic[k])
      {
        scale[k] = dom.L[k] / L_at_build_[k];
        strain   = std::max(strain, std::abs(scale[k] - 1.));
      }
  const double allowed = 0.5 * (skin_ - strain * range_);
  if (allowed <= 0.)
    return true;
  const double   a2 = allowed * allowed;
  const unsigned n  = p.n_spheres();
  const Vec3     lo = dom.lo;
  if (strain == 0.)
    {
      for (unsigned s = 0; s < n; ++s)
        if ((p.sphere_x[s] - x_at_build_[s]).squaredNorm() > a2)
          return true;
      return false;
    }
  for (unsigned s = 0; s < n; ++s)
    {
      const Vec3 x0 = lo + (x_at_build_[s] - lo).cwiseProduct(scale);
      if ((p.sphere_x[s] - x0).squaredNorm() > a2)
        return true;
    }
  return false;
}
} // namespace softgrains
