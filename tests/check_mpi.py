#!/usr/bin/python3
"""MPI runs (issue #23) against the serial run of the same case, which is the reference:
  - a deformable compaction (kept iteration matrices, friction, step cuts) at np = 2 and 3 and a
    rigid one at np = 2 write the serial run's compaction.csv field for field (wall times
    excepted) and the same step, Newton and factorisation counts: the finite-element work is
    split by grain ownership and shared exactly, the contact solve is the same on every process
    (docs/design.md, "MPI"); summary.json and the log record the processes;
  - with the contact solve split between the processes (`Ordering = subdomains`), the same
    deformable compaction at np = 2 and 3 and a larger rigid one at np = 2 write the serial run's
    (of the same ordering) compaction.csv field for field: the order of the NLGS updates is
    fixed by the parts of the contact graph, not by the processes (docs/design.md, "MPI: the
    contact solve in subdomains"); the contacts were split (summary.json: partitioned steps,
    the interface fraction below one half); each grain's FE work on its part's process, and
    grains did change process with their kept matrices (summary.json: fe_moves);
  - the dynamics (hopper discharge) and biaxial drivers at np = 2 write the serial run's
    timeseries.csv / biaxial.csv field for field;
  - the np = 2 run's HDF5 snapshots, written collectively, read back and equal the serial run's;
  - SIGTERM to an np = 2 job (subdomain ordering) stops it with exit code 130 and a checkpoint,
    which a serial --resume and one at np = 3 continue to the serial run's results;
  - a process killed with SIGKILL stops the whole job (no hang), and the last checkpoint
    resumes, serially, to the same results;
  - one grain on both processes (PETSc + MUMPS, `MUMPS from`): the single-grain calibration
    on disk_q768 at np = 2 gives the serial Eigen LDLT run's curve to 1e-6 relative (two direct
    factorisations of the same matrices: they differ by round-off, amplified by the Newton and
    contact tolerances of 1e-7 to 1e-6 at most).
usage: check_mpi.py SOFTGRAINS SOURCE_DIR WORK_DIR"""
import csv
import glob
import os
import shutil
import signal
import subprocess
import sys
import time

import h5py

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from mpi_helpers import MPIRUN, rank_pid, summary, rows as shared_rows  # noqa: E402

exe, src, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
mpirun = MPIRUN
deformable = os.path.join(src, "tests", "input", "mpi_deformable.prm")
rigid = os.path.join(src, "cases", "quickstart.prm")
rigid_set = ["--set", "Sample/Number of grains=120", "--set", "Output/Plots=false", "--set", "Output/Progress interval=0"]
subdomains = ["--set", "Contact solver/Ordering=subdomains", "--set", "Contact solver/Subdomains=4"]
rigid_sub_set = ["--set", "Sample/Number of grains=400", "--set", "Output/Plots=false", "--set",
                 "Output/Progress interval=0"] + subdomains
fail = []


def run(case, out, np=1, extra=(), timeout=600):
    cmd = ([] if np == 1 else mpirun + ["-np", str(np)]) + [exe, case, "--set", "Output/Directory=" + out, "--set",
                                                            "Threads=1"] + list(extra)
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)


def rows(folder, name="compaction.csv"):
    return shared_rows(folder, name)


def same(ref, other, what):
    a, b = rows(ref), rows(other)
    if a != b:
        for i, (x, y) in enumerate(zip(a, b)):
            d = [k for k in x if x[k] != y.get(k)]
            if d:
                fail.append("%s: row %d differs from the serial run in %s (%s against %s)" % (what, i + 1, d[:4], x[d[0]], y[d[0]]))
                return
        fail.append("%s: %d rows, the serial run %d" % (what, len(b), len(a)))
        return
    sa, sb = summary(ref), summary(other)
    for k in ("steps", "step_cuts", "newton_iterations", "factorisations", "mass_boosts"):
        if k in sa and sa[k] != sb.get(k):
            fail.append("%s: summary %s %s, the serial run %s" % (what, k, sb.get(k), sa[k]))
    print("%s: %d rows equal to the serial run's" % (what, len(a)))


def split(folder, what):
    """The run's contacts were cut into parts (summary.json)."""
    sb = summary(folder)
    if not sb.get("partitioned_steps") or not 0. < sb.get("contact_interface_fraction", 1.) < 0.5:
        fail.append("%s: the contacts were not split (partitioned steps %s, interface fraction %s)" %
                    (what, sb.get("partitioned_steps"), sb.get("contact_interface_fraction")))
    else:
        print("%s: %d steps split, %.1f %% of the contacts on the interface" %
              (what, sb["partitioned_steps"], 100. * sb["contact_interface_fraction"]))


def ok(r, what):
    if r.returncode != 0:
        fail.append("%s: exit %d: %s" % (what, r.returncode, r.stderr.strip()[-400:]))
        return False
    return True


# Serial references.
ref_d, ref_r = os.path.join(work, "deformable_serial"), os.path.join(work, "rigid_serial")
t0 = time.time()
if not ok(run(deformable, ref_d), "serial deformable") or not ok(run(rigid, ref_r, extra=rigid_set), "serial rigid"):
    sys.exit("\n".join(fail))
print("serial runs: %.1f s" % (time.time() - t0))

for np in (2, 3):
    out = os.path.join(work, "deformable_np%d" % np)
    if ok(run(deformable, out, np), "deformable np %d" % np):
        same(ref_d, out, "deformable np %d" % np)
        if summary(out).get("processes") != np:
            fail.append("deformable np %d: summary.json processes = %s" % (np, summary(out).get("processes")))
        if "MPI: %d processes x 1 thread each" % np not in open(os.path.join(out, "log")).read():
            fail.append("deformable np %d: the log does not record the processes and threads" % np)
out = os.path.join(work, "rigid_np2")
if ok(run(rigid, out, 2, rigid_set), "rigid np 2"):
    same(ref_r, out, "rigid np 2")

# The contact solve split between the processes: the serial run of the same ordering, exactly.
ref_ds = os.path.join(work, "deformable_serial_subdomains")
if ok(run(deformable, ref_ds, 1, subdomains), "serial deformable, subdomains"):
    split(ref_ds, "serial deformable, subdomains")
    for np in (2, 3):
        out = os.path.join(work, "deformable_np%d_subdomains" % np)
        if ok(run(deformable, out, np, subdomains), "deformable np %d, subdomains" % np):
            same(ref_ds, out, "deformable np %d, subdomains" % np)
            # The FE work follows the parts: grains changed process with their kept matrices at
            # repartitions (the equality above then covers the move).
            moves = summary(out).get("fe_moves", 0)
            if not moves:
                fail.append("deformable np %d, subdomains: no grain's FE work changed process (fe_moves %s)" %
                            (np, moves))
            else:
                print("deformable np %d, subdomains: %d grain moves between processes" % (np, moves))
ref_r4, out = os.path.join(work, "rigid400_serial"), os.path.join(work, "rigid400_np2_subdomains")
if ok(run(rigid, ref_r4, 1, rigid_sub_set), "serial rigid, 400 grains, subdomains") and \
        ok(run(rigid, out, 2, rigid_sub_set), "rigid np 2, 400 grains, subdomains"):
    same(ref_r4, out, "rigid np 2 (400 grains), subdomains")
    split(out, "rigid np 2 (400 grains), subdomains")

# The other drivers at np = 2: dynamics (the hopper: gravity, segment walls) and biaxial (a small
# sample, 2 % axial strain) write the serial run's timeseries.csv / biaxial.csv field for field.
hopper = os.path.join(src, "cases", "hopper_discharge.prm")
biaxial = os.path.join(src, "cases", "biaxial_small.prm")
for name, case, extra, csv_name in (
        ("hopper", hopper, ["--set", "Output/Plots=false", "--set", "Dynamics/Duration=0.2"], "timeseries.csv"),
        ("biaxial", biaxial, ["--set", "Sample/Number of grains=120", "--set", "Biaxial/Final axial strain=0.02",
                              "--set", "Output/Plots=false", "--set", "Output/Progress interval=0"], "biaxial.csv")):
    ref, out = os.path.join(work, name + "_serial"), os.path.join(work, name + "_np2")
    if ok(run(case, ref, 1, extra), "serial " + name) and ok(run(case, out, 2, extra), name + " np 2"):
        a, b = rows(ref, csv_name), rows(out, csv_name)
        if not a or a != b:
            fail.append("%s np 2: %s differs from the serial run's (%d rows, serial %d)" % (name, csv_name, len(b), len(a)))
        else:
            print("%s np 2: %s, %d rows equal to the serial run's" % (name, csv_name, len(a)))


# The snapshots of an MPI run (written collectively: each process its block of every dataset's
# rows, through MPI-IO) read back and hold the serial run's, dataset for dataset and attribute
# for attribute; no temporary is left.
def h5_contents(f):
    out = {}
    with h5py.File(f, "r") as h5:
        def visit(name, obj):
            out[name + "@attrs"] = {k: str(v) for k, v in obj.attrs.items()}
            if isinstance(obj, h5py.Dataset):
                out[name] = (obj.shape, obj.dtype.str, obj[()].tobytes())
        h5.visititems(visit)
        out["@attrs"] = {k: str(v) for k, v in h5.attrs.items()}
        if "deformable" not in h5:
            raise ValueError("no deformable group")
    return out


snaps = sorted(glob.glob(os.path.join(work, "deformable_np2", "snapshots", "*.h5")))
serial_snaps = sorted(glob.glob(os.path.join(ref_d, "snapshots", "*.h5")))
if not snaps or len(snaps) != len(serial_snaps):
    fail.append("deformable np 2: %d HDF5 snapshots, the serial run %d" % (len(snaps), len(serial_snaps)))
left = glob.glob(os.path.join(work, "deformable_np2", "snapshots", "*.tmp"))
if left:
    fail.append("deformable np 2: temporaries left: %s" % left)
equal = 0
for f, g in zip(snaps, serial_snaps):
    try:
        a, b = h5_contents(g), h5_contents(f)
        if a != b:
            d = sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k))
            fail.append("%s differs from the serial snapshot in %s" % (f, d[:5]))
        else:
            equal += 1
    except Exception as e:
        fail.append("%s does not read: %s" % (f, e))
print("deformable np 2: %d of %d HDF5 snapshots equal to the serial run's, dataset for dataset" % (equal, len(snaps)))


def start(out, np, extra=()):
    cmd = mpirun + ["-np", str(np), exe, deformable, "--set", "Output/Directory=" + out, "--set", "Threads=1",
                    "--set", "Output/Checkpoint interval=0.01"] + list(extra)
    return subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)


def resume_serially(out, what, ref=None, extra=()):
    if not os.path.exists(os.path.join(out, "checkpoint")):
        fail.append("%s: no checkpoint left" % what)
        return
    if ok(run(deformable, out, 1, ["--resume"] + list(extra)), what + ", resumed at np = 1"):
        same(ref or ref_d, out, what + ", resumed at np = 1")


# SIGTERM to every process, as a batch system's time limit sends it (SLURM signals the tasks),
# in the subdomain ordering: the checkpoint holds the bodies' parts, and the serial resume ends
# with the serial run's results of that ordering.
out = os.path.join(work, "term")
p = start(out, 2, subdomains)
time.sleep(3.)
pids = [rank_pid(p.pid, r) for r in (0, 1)]
if None in pids:
    fail.append("could not find the np = 2 job's processes")
    p.kill()
for pid in pids:
    if pid is not None:
        os.kill(pid, signal.SIGTERM)
_, err = p.communicate(timeout=60)
if p.returncode != 130:
    fail.append("SIGTERM at np = 2: exit %d, not 130: %s" % (p.returncode, err.strip()[-400:]))
elif "softgrains: interrupted" not in err or "process 1" in err:
    fail.append("SIGTERM at np = 2: the root's message once, expected: %s" % err.strip()[-400:])
else:
    # The same checkpoint also at np = 3 (each process's grains from the checkpoint's parts).
    out3 = out + "_np3"
    shutil.copytree(out, out3)
    if ok(run(deformable, out3, 3, ["--resume"] + subdomains), "SIGTERM at np = 2 (subdomains), resumed at np = 3"):
        same(ref_ds, out3, "SIGTERM at np = 2 (subdomains), resumed at np = 3")
    resume_serially(out, "SIGTERM at np = 2 (subdomains)", ref_ds, subdomains)

# A process that dies: the job stops as a whole.
out = os.path.join(work, "killed")
p = start(out, 2)
time.sleep(3.)
pid = rank_pid(p.pid, 1)
if pid is None:
    fail.append("could not find the np = 2 job's process of rank 1")
    p.kill()
    p.communicate()
else:
    os.kill(pid, signal.SIGKILL)
    try:
        _, err = p.communicate(timeout=60)
        if p.returncode == 0:
            fail.append("a killed process: the job exited 0")
        print("a killed process: the job stopped with exit %d" % p.returncode)
        resume_serially(out, "a killed process at np = 2")
    except subprocess.TimeoutExpired:
        p.kill()
        p.communicate()
        fail.append("a killed process: the job did not stop within 60 s")

# One large grain on all processes: MUMPS at np = 2 against Eigen's LDLT serially.
calibration = os.path.join(src, "cases", "single_grain_calibration.prm")
cal_set = ["--set", "Deformable grains/Mesh=meshes/disk_q768.msh", "--set", "Calibration/Packing fractions=0.80, 0.84, 0.88",
           "--set", "Calibration/Ramp steps=10", "--set", "Calibration/Hold window=5", "--set", "Output/Plots=false"]
ref_c, out_c = os.path.join(work, "calibration_eigen"), os.path.join(work, "calibration_mumps_np2")
if ok(run(calibration, ref_c, 1, cal_set), "calibration, Eigen, serial") and \
        ok(run(calibration, out_c, 2, cal_set + ["--set", "Deformable grains/MUMPS from=1000"]), "calibration, MUMPS, np 2"):
    def cal_rows(folder):
        with open(os.path.join(folder, "calibration.csv")) as f:
            return list(csv.DictReader(f))
    a, b = cal_rows(ref_c), cal_rows(out_c)
    worst = 0.
    if len(a) != len(b) or not a:
        fail.append("calibration MUMPS np 2: %d increments, Eigen %d" % (len(b), len(a)))
    for x, y in zip(a, b):
        for k in ("phi_p", "P_p", "eps_v", "K_p_over_E", "J_min", "J_max"):
            ref = float(x[k])
            worst = max(worst, abs(float(y[k]) - ref) / max(abs(ref), 1e-300) if ref != 0. else abs(float(y[k])))
        if x["steps"] != y["steps"]:
            fail.append("calibration MUMPS np 2: increment %s took %s steps, Eigen %s" % (x["increment"], y["steps"], x["steps"]))
    if worst > 1e-6:
        fail.append("calibration MUMPS np 2: largest relative difference from Eigen %.2e > 1e-6" % worst)
    print("calibration, one grain on 2 processes (MUMPS) against serial Eigen: %d increments, largest relative "
          "difference %.1e" % (len(b), worst))
    if "MUMPS" not in open(os.path.join(out_c, "log")).read():
        fail.append("calibration MUMPS np 2: the log does not say the grain is factorised by MUMPS")

print("\n".join(fail) if fail else "all MPI checks passed")
sys.exit(1 if fail else 0)
