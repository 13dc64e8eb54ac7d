#include <softgrains/core/parallel.h>

#include <mpi.h>

#include <algorithm>

namespace softgrains
{
namespace parallel
{
namespace
{
bool active()
{
  int on = 0, off = 0;
  MPI_Initialized(&on);
  if (on)
    MPI_Finalized(&off);
  return on && !off;
}

template <class T>
std::vector<T> gather(const std::vector<T> &mine, MPI_Datatype type)
{
  if (size() == 1)
    return mine;
  const int        n = int(size());
  std::vector<int> counts(n), offsets(n + 1, 0);
  const int        count = int(mine.size());
  MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
  for (int r = 0; r < n; ++r)
    offsets[r + 1] = offsets[r] + counts[r];
  std::vector<T> all(offsets[n]);
  MPI_Allgatherv(mine.data(), count, type, all.data(), counts.data(), offsets.data(), type, MPI_COMM_WORLD);
  return all;
}
template <class T>
T reduce(T x, MPI_Datatype type, MPI_Op op)
{
  if (size() == 1)
    return x;
  T out{};
  MPI_Allreduce(&x, &out, 1, type, op, MPI_COMM_WORLD);
  return out;
}
} // namespace

unsigned rank()
{
  if (!active())
    return 0;
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return unsigned(r);
}

unsigned size()
{
  if (!active())
    return 1;
  int n = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  return unsigned(n);
}

unsigned node_size()
{
  if (!active())
    return 1;
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
  int n = 1;
  MPI_Comm_size(node, &n);
  MPI_Comm_free(&node);
  return unsigned(n);
}

std::vector<double> all_gather(const std::vector<double> &mine) { return gather(mine, MPI_DOUBLE); }
std::vector<std::uint64_t> all_gather(const std::vector<std::uint64_t> &mine) { return gather(mine, MPI_UINT64_T); }

void all_gather(const std::vector<double> &mine, const std::vector<int> &counts, std::vector<double> &all)
{
  if (size() == 1)
    {
      all = mine;
      return;
    }
  const int        n = int(size());
  std::vector<int> offsets(n + 1, 0);
  for (int r = 0; r < n; ++r)
    offsets[r + 1] = offsets[r] + counts[r];
  all.resize(offsets[n]);
  MPI_Allgatherv(mine.data(), int(mine.size()), MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE,
                 MPI_COMM_WORLD);
}

std::uint64_t sum(std::uint64_t x) { return reduce(x, MPI_UINT64_T, MPI_SUM); }
std::uint64_t min(std::uint64_t x) { return reduce(x, MPI_UINT64_T, MPI_MIN); }
double        max(double x) { return reduce(x, MPI_DOUBLE, MPI_MAX); }

namespace
{
std::vector<void (*)()> &finalizers()
{
  static std::vector<void (*)()> f;
  return f;
}
} // namespace

void before_finalize(void (*f)()) { finalizers().push_back(f); }

void run_before_finalize()
{
  std::vector<void (*)()> f;
  f.swap(finalizers());
  for (auto it = f.rbegin(); it != f.rend(); ++it)
    (*it)();
}

void broadcast(std::string &bytes, unsigned root)
{
  if (size() == 1)
    return;
  unsigned long n = bytes.size();
  MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG, int(root), MPI_COMM_WORLD);
  bytes.resize(n);
  MPI_Bcast(bytes.data(), int(n), MPI_CHAR, int(root), MPI_COMM_WORLD);
}

void abort_all(int code)
{
  if (size() > 1)
    MPI_Abort(MPI_COMM_WORLD, code);
}

unsigned owner(unsigned g, unsigned n)
{
  const unsigned p = size();
  if (p == 1 || n == 0)
    return 0;
  // Block b holds grains [floor(b n / p), floor((b + 1) n / p)): g's block is the last b with
  // floor(b n / p) <= g.
  return std::min<std::uint64_t>(p - 1, ((std::uint64_t(g) + 1) * p - 1) / n);
}
} // namespace parallel
} // namespace softgrains
