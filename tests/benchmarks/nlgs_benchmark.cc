// Benchmark (not a test): NLGS cost per contact update, sweeps per step and wall time per
// step for packings of 250, 1000 and 4000 rigid disks, frictional and frictionless on the same
// packing. Each figure is the median of 5 repetitions. Writes a markdown table to argv[1].
//
// Protocol: deposit, compact to a stable state at P/E = 1e-4 with mu = 0.4 (the packing), then
// from that state (a) run 20 steps with the production tolerance (sweeps per step as it
// happens) and (b) 20 steps with exactly 100 sweeps (tolerance 0) to compare cost per step at
// fixed sweeps across N. The frictionless rows rerun (a) and (b) on the same packing with
// mu = 0, which selects the kernel without tangential arithmetic.
#include <softgrains/drivers/compaction_driver.h>
#include <softgrains/io/atomic_file.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

using namespace softgrains;

namespace
{
Scene packed_sample(unsigned n)
{
  SampleSpec spec;
  spec.n_grains   = n;
  spec.dispersion = 0.2;
  spec.seed       = 5;
  const DiskSample sample = deposit(spec);
  Scene            s;
  s.materials = MaterialTable({Material{1000., 0.4}}, FrictionRule::geometric, 0.);
  double m    = 0.;
  for (unsigned i = 0; i < n; ++i)
    {
      s.add_grain(i, sample.centres[i], sample.radii[i], 0);
      m += 1000. * M_PI * sample.radii[i] * sample.radii[i];
    }
  add_box_walls(s, sample.width, sample.height, WallMode::force, m / std::sqrt(double(n)));
  s.finalize();
  MoreauJean         mj(s, TimeSettings{2e-5, 1., 5e-5}, NlgsSettings{1e-4, 1e-3, 3000});
  CompactionSettings cs;
  cs.levels         = {1e-4};
  cs.progress_every = 0;
  cs.hold_window    = 300;
  cs.ramp_steps     = 300;
  cs.stability_tol  = 1e-3;
  std::ostringstream quiet;
  CompactionDriver(s, mj, cs, ObservableSettings{}, quiet).run();
  return s;
}

struct Measure
{
  double ns_per_update, sweeps_per_step, ms_per_step, contacts;
};

Measure measure(const Scene &packed, double mu, bool fixed_sweeps)
{
  std::vector<Measure> reps;
  for (int r = 0; r < 5; ++r)
    {
      Scene s     = packed; // same packing every repetition
      s.materials = MaterialTable({Material{1000., mu}}, FrictionRule::geometric, 0.);
      // The box keeps its last wall forces (P/E = 1e-4): a static, loaded packing.
      NlgsSettings ns{1e-4, 1e-3, 3000};
      if (fixed_sweeps)
        ns = NlgsSettings{0., 0., 100};
      MoreauJean mj(s, TimeSettings{2e-5, 1., 5e-5}, ns);
      mj.step(); // warm-up: contacts and impulses of the packing
      const StepTimings t0 = mj.timings();
      const auto        u0 = mj.total_contact_updates(), s0 = mj.total_sweeps();
      const int         steps = 20;
      for (int k = 0; k < steps; ++k)
        mj.step();
      const StepTimings &t = mj.timings();
      Measure            m;
      m.ns_per_update   = 1e9 * (t.nlgs - t0.nlgs) / double(mj.total_contact_updates() - u0);
      m.sweeps_per_step = double(mj.total_sweeps() - s0) / steps;
      m.ms_per_step     = 1e3 * (t.total - t0.total) / steps;
      m.contacts        = mj.contacts().size();
      reps.push_back(m);
    }
  auto med = [&](double Measure::*f) {
    std::vector<double> v;
    for (const Measure &m : reps)
      v.push_back(m.*f);
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  return {med(&Measure::ns_per_update), med(&Measure::sweeps_per_step), med(&Measure::ms_per_step), med(&Measure::contacts)};
}
} // namespace

int main(int argc, char **argv)
{
  std::ostringstream t;
  t << "Machine: " << machine_description() << ". Release build, medians of 5 repetitions of 20 steps.\n\n"
    << "| N grains | contacts | law | sweeps/step (tol 1e-4) | ms/step (tol 1e-4) | ns per contact update | ms/step at 100 sweeps | "
       "us/step/grain at 100 sweeps |\n|---|---|---|---|---|---|---|---|\n";
  for (unsigned n : {250u, 1000u, 4000u})
    {
      const auto  t0     = std::chrono::steady_clock::now();
      const Scene packed = packed_sample(n);
      std::cerr << "packed " << n << " grains in "
                << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s\n";
      for (double mu : {0.4, 0.})
        {
          const Measure a = measure(packed, mu, false), b = measure(packed, mu, true);
          char          row[400];
          std::snprintf(row, sizeof row, "| %u | %.0f | %s | %.1f | %.3f | %.1f | %.3f | %.3f |\n", n, a.contacts,
                        mu > 0. ? "Coulomb mu=0.4" : "frictionless", a.sweeps_per_step, a.ms_per_step, b.ns_per_update,
                        b.ms_per_step, 1e3 * b.ms_per_step / n);
          t << row;
          std::cerr << row;
        }
    }
  std::cout << t.str();
  if (argc > 1)
    write_file_atomically(argv[1], t.str());
  return 0;
}
