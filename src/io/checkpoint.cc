#include <softgrains/io/atomic_file.h>
#include <softgrains/io/binary_stream.h>
#include <softgrains/io/checkpoint.h>
#include <softgrains/core/parallel.h>
#include <softgrains/io/parameters.h>
#include <softgrains/scene/sample_generation.h>

#include <csignal>
#include <fstream>
#include <optional>
#include <sstream>

namespace softgrains
{
namespace
{
volatile std::sig_atomic_t interrupt_flag = 0;

extern "C" void on_signal(int sig)
{
  interrupt_flag = 1;
  std::signal(sig, SIG_DFL); // a second signal kills as usual
}

constexpr char     magic[8] = {'S', 'G', 'C', 'K', 'P', 'T', '\0', '\0'};
constexpr unsigned version  = 10; // 2: total Newton iterations; 3: total factorisations; 4: last step size; 5: mass scale;
                                  // 6: the reason of a state that is not stable; 7: detection diagnostics;
                                  // 8: the hold window's kinetic energy sum; 9: the grains' mass boosts;
                                  // 10: the subdomain ordering's parts of the bodies
constexpr char     prep_magic[8] = {'S', 'G', 'P', 'R', 'E', 'P', '\0', '\0'};
constexpr char     sphere_magic[8]   = {'S', 'G', 'S', 'P', 'H', 'C', 'K', '\0'};
constexpr unsigned sphere_version    = 1;

void put_stamp(BinaryOut &out, const char (&stamp)[8])
{
  for (char c : stamp)
    out.put(c);
}

/// The file's bytes after its 8-byte stamp (checked), or nothing when it cannot be opened.
std::optional<BinaryIn> open_stamped(const std::string &path, const char (&stamp)[8], const std::string &what)
{
  std::ifstream file(path, std::ios::binary);
  if (!file)
    return std::nullopt;
  std::ostringstream bytes;
  bytes << file.rdbuf();
  BinaryIn in(bytes.str(), what + " '" + path + "'");
  for (char c : stamp)
    if (in.get<char>() != c)
      throw InputError(in.source() + ": not a softgrains " + what);
  return in;
}

/// Every field of a StableState, once, for both directions (f is put or get).
template <class State, class F>
void visit(State &s, F &&f)
{
  f(s.level), f(s.P_over_E), f(s.P), f(s.step), f(s.level_steps), f(s.time), f(s.stable);
  auto &o = s.obs;
  f(o.phi), f(o.phi_bulk), f(o.Z), f(o.Z_star), f(o.Z_star_bulk), f(o.rattler_fraction), f(o.n_force_pairs),
    f(o.n_bulk_grains);
  f(o.sigma(0, 0)), f(o.sigma(0, 1)), f(o.sigma(1, 0)), f(o.sigma(1, 1)), f(o.sigma1), f(o.sigma2), f(o.P_sigma);
  f(o.mean_f), f(o.mean_l), f(o.sigma_l), f(o.eq1_ratio), f(o.sliding_fraction), f(o.kinetic_energy),
    f(o.max_penetration), f(o.max_cone_excess);
  f(o.box_lo.x()), f(o.box_lo.y()), f(o.box_hi.x()), f(o.box_hi.y()), f(o.voronoi_area), f(o.voronoi_total);
  f(s.nlgs), f(s.mean_sweeps), f(s.wall_time), f(s.analysis_time), f(s.eps_v), f(s.voronoi_strain), f(s.voronoi_strain_weighted), f(s.voronoi_strain_sd), f(s.K_over_E);
}

/// "set Name   = value" with single spaces.
std::string squeeze(const std::string &line)
{
  std::string out;
  for (char c : line)
    if (c != ' ' || (!out.empty() && out.back() != ' '))
      out += c;
  while (!out.empty() && out.back() == ' ')
    out.pop_back();
  return out;
}

std::string first_difference(const std::string &a, const std::string &b)
{
  std::istringstream ia(a), ib(b);
  std::string        la, lb;
  while (true)
    {
      const bool ga = bool(std::getline(ia, la)), gb = bool(std::getline(ib, lb));
      if (!ga && !gb)
        return "";
      if (la != lb || ga != gb)
        return "checkpoint '" + (ga ? squeeze(la) : std::string("(nothing)")) + "', case '" +
               (gb ? squeeze(lb) : std::string("(nothing)")) + "'";
    }
}
} // namespace

void install_interrupt_handlers()
{
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  // The launcher (app/launcher.cc) starts the program with both blocked: one that arrived while
  // the libraries loaded is pending, and reaches the handler now.
  sigset_t s;
  sigemptyset(&s);
  sigaddset(&s, SIGINT);
  sigaddset(&s, SIGTERM);
  sigprocmask(SIG_UNBLOCK, &s, nullptr);
}
bool interrupt_requested()
{
  // Under MPI the processes agree: the signal may reach them at different steps, and one that
  // stopped alone would leave the others waiting in the next step's exchange. Every caller
  // (the drivers after each step, the contact solver per sweep) runs in step on all processes.
  const bool here = interrupt_flag != 0;
  return parallel::size() > 1 ? parallel::max(here ? 1. : 0.) > 0. : here;
}
void set_interrupt_requested(bool on) { interrupt_flag = on ? 1 : 0; }

std::string checkpoint_path(const std::string &run_directory) { return run_directory + "/checkpoint"; }
std::string preparation_checkpoint_path(const std::string &run_directory)
{
  return run_directory + "/preparation.checkpoint";
}

void write_checkpoint(const std::string &path, const std::string &fingerprint, const MoreauJean &stepper,
                      const CompactionProgress &progress, const std::function<void(BinaryOut &)> &output_state)
{
  BinaryOut out;
  put_stamp(out, magic);
  out.put(version);
  out.put(fingerprint);
  stepper.save_state(out);
  out.put(progress.level), out.put(progress.level_steps), out.put(progress.sweeps), out.put(progress.phi_ref),
    out.put(progress.P_prev), out.put(progress.rep), out.put(progress.wall_time), out.put(progress.reason),
    out.put(progress.ke_window_sum);
  out.put(std::uint64_t(progress.states.size()));
  for (const StableState &s : progress.states)
    visit(s, [&](const auto &x) { out.put(x); }), out.put(s.reason);
  BinaryOut tail;
  if (output_state)
    output_state(tail);
  out.put(tail.bytes());
  write_file_atomically(path, out.bytes());
}

CompactionProgress read_checkpoint(const std::string &path, const std::string &fingerprint, MoreauJean &stepper,
                                   const std::function<void(BinaryIn &)> &output_state)
{
  std::optional<BinaryIn> opened = open_stamped(path, magic, "checkpoint");
  if (!opened)
    throw InputError("checkpoint '" + path + "' cannot be read");
  BinaryIn &in = *opened;
  in.version = in.get<unsigned>();
  // Version 6 changed the snapshot list (VTU blocks); older checkpoints are not resumed.
  if (in.version < version || in.version > version)
    throw InputError(in.source() + ": format version " + std::to_string(in.version) + ", this build resumes version " +
                     std::to_string(version) + " only: run without --resume to start over");
  const auto stored = canonical_fingerprint(in.get<std::string>()); // older ones list every parameter
  if (stored != fingerprint)
    throw InputError(in.source() + " was written for other parameters (first difference: " +
                     first_difference(stored, fingerprint) +
                     "); run without --resume to start over, or restore the parameters");
  stepper.load_state(in);
  CompactionProgress p;
  in.get(p.level), in.get(p.level_steps), in.get(p.sweeps), in.get(p.phi_ref), in.get(p.P_prev), in.get(p.rep),
    in.get(p.wall_time), in.get(p.reason), in.get(p.ke_window_sum);
  p.states.resize(in.count(8));
  for (StableState &s : p.states)
    visit(s, [&](auto &x) { in.get(x); }), in.get(s.reason);
  BinaryIn tail(in.get<std::string>(), in.source());
  if (output_state)
    output_state(tail);
  if (!in.at_end())
    throw InputError(in.source() + ": unexpected bytes after the end");
  return p;
}

void write_sphere_checkpoint(const std::string &path, const std::string &fingerprint,
                             const std::function<void(BinaryOut &)> &body)
{
  BinaryOut out;
  put_stamp(out, sphere_magic);
  out.put(sphere_version);
  out.put(fingerprint);
  body(out);
  write_file_atomically(path, out.bytes());
}

bool read_sphere_checkpoint(const std::string &path, const std::string &fingerprint, const std::function<void(BinaryIn &)> &body)
{
  std::optional<BinaryIn> opened = open_stamped(path, sphere_magic, "sphere checkpoint");
  if (!opened)
    return false;
  BinaryIn &in = *opened;
  in.version   = in.get<unsigned>();
  if (in.version != sphere_version)
    throw InputError(in.source() + ": format version " + std::to_string(in.version) + ", this build resumes version " +
                     std::to_string(sphere_version) + " only: run without --resume to start over");
  const std::string stored = canonical_fingerprint(in.get<std::string>());
  if (stored != fingerprint)
    throw InputError(in.source() + " was written for other parameters (first difference: " +
                     first_difference(stored, fingerprint) +
                     "); run without --resume to start over, or restore the parameters");
  body(in);
  if (!in.at_end())
    throw InputError(in.source() + ": unexpected bytes after the end");
  return true;
}

std::string preparation_path(const std::string &run_directory) { return run_directory + "/preparation"; }

void write_preparation(const std::string &path, const std::string &fingerprint, const DiskSample &prepared)
{
  BinaryOut out;
  put_stamp(out, prep_magic);
  out.put(fingerprint);
  out.put(prepared.centres), out.put(prepared.radii), out.put(prepared.width), out.put(prepared.height);
  write_file_atomically(path, out.bytes());
}

bool read_preparation(const std::string &path, const std::string &fingerprint, DiskSample &prepared)
{
  std::optional<BinaryIn> opened = open_stamped(path, prep_magic, "preparation file");
  if (!opened)
    return false;
  BinaryIn &in = *opened;
  if (in.get<std::string>() != fingerprint)
    return false;
  DiskSample s;
  in.get(s.centres), in.get(s.radii), in.get(s.width), in.get(s.height);
  if (!in.at_end() || s.centres.size() != s.radii.size() || s.centres.size() != prepared.centres.size())
    throw InputError(in.source() + ": corrupt (not the case's number of grains, or bytes after the end)");
  prepared = s;
  return true;
}
} // namespace softgrains
