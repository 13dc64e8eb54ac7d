#pragma once
// The processes of a run (issue #23). `mpirun -np N softgrains case.prm` starts N copies; the
// program initialises MPI (app/main.cc) and they share MPI_COMM_WORLD. Without MPI initialised
// (the tests, the library used on its own) there is one process and every call below is the
// identity. The scene is replicated: every process holds every body and computes the same
// contact solve; the finite-element work of the deformable grains is split by ownership
// (owner(g)) and its results are shared with the calls below, so that every process ends each
// step with the same state, bit for bit, whatever N (docs/design.md, "MPI").
#include <cstdint>
#include <string>
#include <vector>

namespace softgrains
{
namespace parallel
{
/// This process's rank and the number of processes (0 and 1 without MPI).
unsigned rank();
unsigned size();
inline bool is_root() { return rank() == 0; }

/// Every process's `mine` concatenated in rank order (MPI_Allgatherv).
std::vector<double>        all_gather(const std::vector<double> &mine);
std::vector<std::uint64_t> all_gather(const std::vector<std::uint64_t> &mine);
/// The same into `all` when every process's count is known (counts[r] values from process r):
/// one collective instead of two, and no allocation once `all` is large enough.
void all_gather(const std::vector<double> &mine, const std::vector<int> &counts, std::vector<double> &all);
/// The processes on this machine (sharing its memory; 1 without MPI).
unsigned node_size();
/// Sums, minima and maxima over the processes.
std::uint64_t sum(std::uint64_t x);
std::uint64_t min(std::uint64_t x);
double        max(double x);
/// Process `root`'s bytes on every process (MPI_Bcast).
void broadcast(std::string &bytes, unsigned root = 0);

/// Stops every process of the job (MPI_Abort) with `code` after a failure that only some of
/// them may have seen; returns (does nothing) with one process.
void abort_all(int code);

/// Runs `f` before MPI is finalised (libraries that must close first: PETSc); the program
/// calls run_before_finalize() on its way out, once (later calls do nothing).
void before_finalize(void (*f)());
void run_before_finalize();
/// The owner of grain g of n: contiguous blocks of about n / size() grains, in index order.
unsigned owner(unsigned g, unsigned n);
} // namespace parallel
} // namespace softgrains
