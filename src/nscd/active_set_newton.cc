#include <softgrains/nscd/active_set_newton.h>

#include <Eigen/CholmodSupport>
#include <Eigen/OrderingMethods>
#include <Eigen/Sparse>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <numeric>

namespace softgrains
{
struct NewtonCorrection::Impl
{
  // Simplicial: CHOLMOD 3 (SuiteSparse 5.12) runs parts of its supernodal factorisation on a
  // fixed 4 OpenMP threads whatever OMP_NUM_THREADS says; on 2 cores that was 2.3x slower here.
  Eigen::CholmodSimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower> llt;
  Eigen::SparseMatrix<double>         W;
  std::vector<Eigen::Triplet<double>> triplets;
  std::vector<std::uint32_t>          rank;      ///< contact -> position in the fill-reducing order
  std::vector<int>                    index;     ///< contact -> row of W_AA, -1 if inactive
  std::vector<std::uint32_t>          rows;      ///< row -> contact, in the order of `rank`
  std::vector<std::uint32_t>          analysed;  ///< the rows llt's symbolic factorisation is for
  std::vector<std::uint32_t>          body_start, body_side; ///< CSR: contact sides (2 c + side) by body
  std::vector<double>                 w0, r0, r_full;
  std::vector<Vec3>                   v0;

  Impl()
  {
    llt.cholmod().print = 0; // a singular W_AA is a rejected correction, not a message on stdout
    // The rows come in a fill-reducing order computed once per contact list (order()), so
    // CHOLMOD's own ordering, which dominated the analysis, is not run for every active set.
    llt.cholmod().nmethods           = 1;
    llt.cholmod().method[0].ordering = CHOLMOD_NATURAL;
    llt.cholmod().postorder          = 0;
  }

  /// Contact sides by body for the contacts of `rows`; bodies that cannot move (fixed walls,
  /// G = 0) get none, so they couple nothing.
  void sides(const std::vector<Contact> &contacts, std::size_t n_bodies)
  {
    body_start.assign(n_bodies + 1, 0);
    for (const std::uint32_t c : rows)
      {
        ++body_start[contacts[c].a + 1];
        if (!contacts[c].gn_b.isZero(0.))
          ++body_start[contacts[c].b + 1];
      }
    std::partial_sum(body_start.begin(), body_start.end(), body_start.begin());
    body_side.resize(body_start.back());
    std::vector<std::uint32_t> fill(body_start.begin(), body_start.end() - 1);
    for (const std::uint32_t c : rows)
      {
        body_side[fill[contacts[c].a]++] = 2 * c;
        if (!contacts[c].gn_b.isZero(0.))
          body_side[fill[contacts[c].b]++] = 2 * c + 1;
      }
  }

  /// W restricted to `rows` (lower triangle): sum over bodies k of H_i(k) M_k^-1 H_j(k)^T,
  /// plus eps W_ii on the diagonal. index must map the rows' contacts to their rows.
  void assemble(const std::vector<Contact> &contacts, std::size_t n_bodies, double eps)
  {
    sides(contacts, n_bodies);
    triplets.clear();
    for (std::size_t i = 0; i < rows.size(); ++i)
      triplets.emplace_back(int(i), int(i), eps * contacts[rows[i]].w_nn);
    for (std::size_t b = 0; b < n_bodies; ++b)
      for (std::uint32_t p = body_start[b]; p < body_start[b + 1]; ++p)
        {
          const std::uint32_t si = body_side[p];
          const Contact      &ci = contacts[si / 2];
          const Vec3         &hi = (si & 1) ? ci.hn_b : ci.hn_a;
          const int           ri = index[si / 2];
          for (std::uint32_t q = body_start[b]; q < body_start[b + 1]; ++q)
            {
              const std::uint32_t sj = body_side[q];
              const int           rj = index[sj / 2];
              if (rj <= ri)
                {
                  const Contact &cj = contacts[sj / 2];
                  triplets.emplace_back(ri, rj, hi.dot((sj & 1) ? cj.gn_b : cj.gn_a));
                }
            }
        }
    W.resize(int(rows.size()), int(rows.size()));
    W.setFromTriplets(triplets.begin(), triplets.end());
  }

  /// A fill-reducing order (AMD) of every contact of the list: the active sets of later
  /// corrections are subsets, taken in this order.
  void order(const std::vector<Contact> &contacts, std::size_t n_bodies)
  {
    const std::size_t n = contacts.size();
    rows.clear();
    index.assign(n, -1);
    for (std::size_t c = 0; c < n; ++c)
      if (contacts[c].w_nn > 0.)
        index[c] = int(rows.size()), rows.push_back(std::uint32_t(c));
    assemble(contacts, n_bodies, 1.);
    Eigen::SparseMatrix<double> full = W.selfadjointView<Eigen::Lower>();
    Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> perm;
    Eigen::AMDOrdering<int>{}(full, perm);
    rank.assign(n, 0);
    for (std::size_t k = 0; k < rows.size(); ++k) // perm.indices()(k): the row placed k-th
      rank[rows[perm.indices()(long(k))]] = std::uint32_t(k);
  }
};

NewtonCorrection::NewtonCorrection(const NewtonCorrectionSettings &s) : settings_(s), impl_(std::make_unique<Impl>()) {}
NewtonCorrection::~NewtonCorrection() = default;

namespace
{
/// w_c = H_c v + g~_c: the normal velocity of contact c with every impulse applied.
inline double normal_velocity(const Contact &c, const std::vector<Vec3> &v)
{
  return c.hn_a.dot(v[c.a]) + c.hn_b.dot(v[c.b]) + c.gap_term;
}
/// v += G_c d: the velocities after a change d of contact c's normal impulse.
inline void apply_normal(const Contact &c, double d, std::vector<Vec3> &v)
{
  v[c.a] += c.gn_a * d;
  v[c.b] += c.gn_b * d;
}
} // namespace

bool NewtonCorrection::correct(std::vector<Contact> &contacts, std::vector<Vec3> &v)
{
  const auto   start = std::chrono::steady_clock::now();
  Impl        &m     = *impl_;
  const size_t n     = contacts.size();
  ++stats_.tried;
  auto done = [&](bool accepted) {
    stats_.accepted += accepted;
    stats_.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return accepted;
  };
  if (m.rank.size() != n)
    m.order(contacts, v.size());

  // The active set: contacts the exact local solve would leave closed, r - w / W_cc > 0.
  m.w0.resize(n);
  m.r0.resize(n);
  m.rows.clear();
  for (size_t c = 0; c < n; ++c)
    {
      const Contact &k = contacts[c];
      m.w0[c]          = normal_velocity(k, v);
      m.r0[c]          = k.rn;
      if (k.w_nn > 0. && k.rn - m.w0[c] / k.w_nn > 0.)
        m.rows.push_back(std::uint32_t(c));
    }
  const size_t na = m.rows.size();
  if (na == 0)
    return done(false);
  std::sort(m.rows.begin(), m.rows.end(), [&](std::uint32_t a, std::uint32_t b) { return m.rank[a] < m.rank[b]; });
  m.index.assign(n, -1);
  for (size_t i = 0; i < na; ++i)
    m.index[m.rows[i]] = int(i);
  m.v0 = v;

  // r_I = 0, then -w_A is the right-hand side.
  for (size_t c = 0; c < n; ++c)
    if (m.index[c] < 0 && contacts[c].rn != 0.)
      {
        apply_normal(contacts[c], -contacts[c].rn, v);
        contacts[c].rn = 0.;
      }
  Eigen::VectorXd rhs(na);
  for (size_t i = 0; i < na; ++i)
    rhs(long(i)) = -normal_velocity(contacts[m.rows[i]], v);
  m.assemble(contacts, v.size(), settings_.regularisation);

  auto restore = [&]() {
    v = m.v0;
    for (size_t c = 0; c < n; ++c)
      contacts[c].rn = m.r0[c];
  };
  if (m.rows != m.analysed)
    {
      m.llt.analyzePattern(m.W);
      m.analysed = m.rows;
    }
  m.llt.factorize(m.W);
  if (m.llt.info() != Eigen::Success)
    {
      m.analysed.clear();
      restore();
      return done(false);
    }
  const Eigen::VectorXd dr = m.llt.solve(rhs);
  if (!dr.allFinite())
    {
      restore();
      return done(false);
    }
  m.r_full.assign(n, 0.);
  for (size_t i = 0; i < na; ++i)
    m.r_full[m.rows[i]] = contacts[m.rows[i]].rn + dr(long(i));

  // Projected line search on E from the state before the correction:
  // E(r1) - E(r0) = 1/2 (r1 - r0)^T (w(r0) + w(r1)), exact for the quadratic E.
  static const bool debug = std::getenv("SOFTGRAINS_DEBUG_CORRECTION") != nullptr;
  for (double alpha = 1.; alpha > 0.1; alpha *= 0.5)
    {
      v = m.v0;
      for (size_t c = 0; c < n; ++c)
        {
          const double r = std::max(0., m.r0[c] + alpha * (m.r_full[c] - m.r0[c]));
          if (r != m.r0[c])
            apply_normal(contacts[c], r - m.r0[c], v);
          contacts[c].rn = r;
        }
      double dE = 0.;
      for (size_t c = 0; c < n; ++c)
        dE += (contacts[c].rn - m.r0[c]) * (m.w0[c] + normal_velocity(contacts[c], v));
      if (debug)
        std::fprintf(stderr, "correction: %zu contacts, %zu active, alpha %g, dE %.3e\n", n, na, alpha, dE);
      if (dE < 0.)
        return done(true);
    }
  restore();
  return done(false);
}
} // namespace softgrains
