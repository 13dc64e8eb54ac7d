#!/usr/bin/python3
"""MPI runs of the 3D sphere protocols (issue #25) against the serial run of the same case, which
is the reference. Every process holds every body; the pairs and wall contacts are split by the
bodies' chunks and the forces gathered each step, summed in the serial order (docs/design.md,
"MPI for spheres"), so an MPI run writes the serial run's rows field for field:
  - the isotropic cycle (friction: tangential histories, sliding flags and elastic energies of
    pairs computed by two processes) at np = 2 and 3: cycle.csv, the last snapshot (spheres and
    contact forces) byte for byte,
    the steps and list builds; the pairs were split (summary.json pair_share below 0.75 at np = 2);
  - the triaxial test (brought to an initial pressure, then stress control from the virial of
    every step) at np = 2;
  - a box compression (floor and ceiling, gravity, the box's affine strain) at np = 2;
  - a pouring of rods (clumps) into a cylinder at np = 2: deposition.csv and profile.csv;
  - SIGTERM to an np = 2 cycle stops it with exit 130 and the rows written so far are the
    serial run's first rows (the resume: check_sphere_resume.py).
usage: check_mpi_spheres.py SOFTGRAINS SOURCE_DIR WORK_DIR"""
import os
import shutil
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from mpi_helpers import MPIRUN, rank_pid, row_difference, rows, sphere_cases, summary  # noqa: E402

exe, src, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
mpirun = MPIRUN
fail = []

cases = sphere_cases(src)
# The cycle's progress lines tell the SIGTERM check below when the compression runs.
cases["cycle"][1].append("Output/Progress interval=2000")


def command(name, out, np):
    case, sets, _ = cases[name]
    cmd = ([] if np == 1 else mpirun + ["-np", str(np)]) + [exe, case, "--set", "Output/Directory=" + out]
    for s in sets:
        cmd += ["--set", s]
    return cmd


def run(name, np):
    out = os.path.join(work, "%s_np%d" % (name, np))
    t = time.time()
    r = subprocess.run(command(name, out, np), capture_output=True, text=True, timeout=600)
    if r.returncode != 0:
        fail.append("%s np %d: exit %d: %s" % (name, np, r.returncode, r.stderr.strip()[-400:]))
        return None
    print("%s np %d: %.1f s" % (name, np, time.time() - t))
    return out


def same(name, ref, out, np):
    what = "%s np %d" % (name, np)
    for f in cases[name][2]:
        a = rows(ref, f)
        diff = row_difference(a, rows(out, f), what, f, "serial run")
        if diff:
            fail.append(diff)
            continue
        print("%s: %s, %d rows equal to the serial run's" % (what, f, len(a)))
    sa, sb = summary(ref), summary(out)
    for k in ("steps", "neighbour_builds", "packing_fraction", "Z"):
        if k in sa and sa[k] != sb.get(k):
            fail.append("%s: summary %s %s, the serial run %s" % (what, k, sb.get(k), sa[k]))
    if sb.get("processes") != np:
        fail.append("%s: summary.json processes = %s" % (what, sb.get("processes")))
    if "MPI: %d processes" % np not in open(os.path.join(out, "log")).read():
        fail.append("%s: the log does not record the processes" % what)
    return sb


for name in cases:
    ref = run(name, 1)
    if ref is None:
        continue
    for np in ((2, 3) if name == "cycle" else (2,)):
        out = run(name, np)
        if out is None:
            continue
        sb = same(name, ref, out, np)
        share = sb.get("pair_share", 1.)
        # Two processes each computing their own bodies' pairs: a half and the interface's.
        if np == 2 and not 0.5 <= share < 0.75:
            fail.append("%s np 2: pair_share %s, expected in [0.5, 0.75): the pairs were not split" % (name, share))
        elif np == 2:
            print("%s np 2: each process computes at most %.1f %% of the pairs" % (name, 100. * share))
        if name == "cycle":
            # The last snapshot's spheres and contacts (the pairs' forces from their histories,
            # gathered from the processes that computed them).
            spheres = sorted(f for f in os.listdir(os.path.join(ref, "snapshots")) if f.startswith("spheres_"))
            snaps = [spheres[-1], spheres[-1].replace("spheres_", "contacts_")] if spheres else []
            for last in snaps or [None]:
                if not last or open(os.path.join(ref, "snapshots", last), "rb").read() != \
                        open(os.path.join(out, "snapshots", last), "rb").read():
                    fail.append("cycle np %d: the snapshot %s differs from the serial run's" % (np, last))
                else:
                    print("cycle np %d: snapshot %s byte for byte the serial run's" % (np, last))

# SIGTERM to every process of an np = 2 cycle (as a batch system's time limit: SLURM signals the
# tasks): exit 130, and the rows written are the serial run's first rows.
ref = os.path.join(work, "cycle_np1")
if os.path.isdir(ref):
    out = os.path.join(work, "cycle_np2_term")
    p = subprocess.Popen(command("cycle", out, 2), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    log = os.path.join(out, "log")
    deadline = time.time() + 120
    while time.time() < deadline and p.poll() is None and \
            not (os.path.exists(log) and "compression: step" in open(log).read()):
        time.sleep(0.05)
    pids = [rank_pid(p.pid, r) for r in (0, 1)]
    for pid in pids:
        if pid is not None:
            os.kill(pid, signal.SIGTERM)
    _, err = p.communicate(timeout=120)
    if None in pids:
        fail.append("cycle np 2, SIGTERM: could not find the job's processes")
    elif p.returncode != 130:
        fail.append("cycle np 2, SIGTERM: exit %d (expected 130): %s" % (p.returncode, err.strip()[-300:]))
    else:
        a, b = rows(ref, "cycle.csv"), rows(out, "cycle.csv")
        if not b or b != a[:len(b)] or len(b) == len(a):
            fail.append("cycle np 2, SIGTERM: %d rows, not a prefix of the serial run's %d" % (len(b), len(a)))
        else:
            print("cycle np 2, SIGTERM: exit 130, %d of the serial run's %d rows" % (len(b), len(a)))

if fail:
    sys.exit("FAILED:\n  " + "\n  ".join(fail))
print("all MPI sphere runs equal to the serial runs")
