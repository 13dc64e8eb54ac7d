#!/usr/bin/python3
"""One large grain: Eigen's sparse LDLT (one process) against PETSc + MUMPS on 1 and 2 processes
(issue #23). The single-grain calibration case on a fine template (built here with
make_disk_meshes --balanced R: R = 7 gives 196608 cells, 394242 DOFs), its first increment with a
short ramp, timed end to end (summary.json wall_time.total), peak memory per process
(/usr/bin/time %M), and the increment's P_p against the Eigen run's.
Each configuration `--repeats` times, back to back; medians. Writes OUT/large_grain.md and .csv.
usage: large_grain.py --softgrains EXE --make-meshes EXE --out DIR [--refinement 7] [--repeats 3]"""
import argparse
import csv
import json
import os
import statistics
import subprocess
import sys

ap = argparse.ArgumentParser()
ap.add_argument("--softgrains", required=True)
ap.add_argument("--make-meshes", required=True)
ap.add_argument("--out", required=True)
ap.add_argument("--refinement", type=int, default=7)
ap.add_argument("--repeats", type=int, default=3)
ap.add_argument("--ramp-steps", type=int, default=3)
ap.add_argument("--configs", default="0,1,2,3", help="which of: 0 Eigen, 1 MUMPS 1x1, 2 MUMPS 1x2, 3 MUMPS 2x1")
a = ap.parse_args()
os.makedirs(a.out, exist_ok=True)
src = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
made = subprocess.run([a.make_meshes, a.out, "--balanced", str(a.refinement)], capture_output=True, text=True, check=True)
mesh = os.path.join(a.out, made.stdout.split(":")[0] + ".msh")
case = os.path.join(src, "cases", "single_grain_calibration.prm")
common = ["--set", "Deformable grains/Mesh=" + mesh, "--set", "Calibration/Packing fractions=0.80", "--set",
          "Calibration/Ramp steps=%d" % a.ramp_steps, "--set", "Calibration/Hold window=2", "--set", "Output/Plots=false",
          "--set", "Output/Snapshots=false"]
mpirun = ["mpirun", "--allow-run-as-root", "--oversubscribe", "--bind-to", "none"]
configs = [  # name, processes, threads per process, MUMPS from
    ("Eigen sparse LDLT", 1, 1, 0),
    ("MUMPS, 1 process x 1 thread", 1, 1, 1),
    ("MUMPS, 1 process x 2 threads", 1, 2, 1),
    ("MUMPS, 2 processes x 1 thread", 2, 1, 1),
]


def run(name, np, threads, mumps, k):
    out = os.path.join(a.out, "%s_%d" % (name.split(",")[0].split()[0] + "%dx%d" % (np, threads), k))
    env = dict(os.environ, OMP_NUM_THREADS=str(threads), OPENBLAS_NUM_THREADS=str(threads))
    cmd = (mpirun + ["-np", str(np), "-x", "OMP_NUM_THREADS", "-x", "OPENBLAS_NUM_THREADS"] if np > 1 else []) + \
        ["/usr/bin/time", "-f", "maxrss_kb %M", a.softgrains, case, "--set", "Output/Directory=" + out, "--set",
         "Threads=%d" % threads, "--set", "Deformable grains/MUMPS from=%d" % mumps] + common
    r = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if r.returncode != 0:
        sys.exit("%s failed (%d): %s" % (name, r.returncode, r.stderr[-1000:]))
    rss = [int(l.split()[1]) / 1024. for l in r.stderr.splitlines() if l.startswith("maxrss_kb")]
    s = json.load(open(os.path.join(out, "summary.json")))
    with open(os.path.join(out, "calibration.csv")) as f:
        row = list(csv.DictReader(f))[-1]
    return s["wall_time"]["total"], s["steps"], max(rss), sum(rss), float(row["P_p"]), s["dofs"]


configs = [configs[int(i)] for i in a.configs.split(",")]
results = {}
for k in range(a.repeats):  # rounds: each configuration once per round, back to back
    for c in configs:
        results.setdefault(c[0], []).append(run(*c, k))
        print("%s, round %d: %.1f s" % (c[0], k + 1, results[c[0]][-1][0]), flush=True)

# The reference: Eigen when it ran, else the first configuration (the table says which).
ref = next((c[0] for c in configs if c[3] == 0), configs[0][0])
ref_P = results[ref][0][4]
dofs = results[ref][0][5]
t_ref = statistics.median(r[0] for r in results[ref])
lines = ["| factorisation | processes x threads | steps | wall time, s (median of %d) | s/step | speed-up over the reference | "
         "peak memory per process, MB | all processes, MB | P_p relative to the reference |" % a.repeats,
         "|---|---|---|---|---|---|---|---|---|"]
rows = []
for name, np, threads, _ in configs:
    r = results[name]
    t = statistics.median(x[0] for x in r)
    steps, rss, total, P = r[0][1], max(x[2] for x in r), max(x[3] for x in r), r[0][4]
    dP = abs(P - ref_P) / abs(ref_P)
    lines.append("| %s | %d x %d | %d | %.1f | %.2f | %.2f | %.0f | %.0f | %.1e |" %
                 (name.split(",")[0], np, threads, steps, t, t / steps, t_ref / t, rss, total, dP))
    rows.append([name, np, threads, steps, t, rss, total, P])
first = [d for d in sorted(os.listdir(a.out)) if os.path.isfile(os.path.join(a.out, d, "summary.json"))][0]
head = "One grain, %s (%d DOFs), single-grain calibration's first increment (ramp %d steps), reference %s, machine: %s\n\n" % (
    os.path.basename(mesh), dofs, a.ramp_steps, ref.split(",")[0], json.load(open(os.path.join(a.out, first, "summary.json"))).get("machine", "?"))
open(os.path.join(a.out, "large_grain.md"), "w").write(head + "\n".join(lines) + "\n")
with open(os.path.join(a.out, "large_grain.csv"), "w") as f:
    w = csv.writer(f)
    w.writerow(["configuration", "processes", "threads", "steps", "wall_time_s", "peak_mb_per_process", "peak_mb_all", "P_p"])
    w.writerows(rows)
print(head + "\n".join(lines))
