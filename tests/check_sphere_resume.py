#!/usr/bin/python3
"""Checkpoints of the 3D sphere protocols (issue #25; docs/design.md, "Checkpoints of sphere
runs"): an interrupted run resumed with --resume writes the uninterrupted run's results field for
field, whatever stage it stopped in and whatever the process count.
  - SIGTERM during a stage: exit 130 with <run>/checkpoint and the hint to resume; --resume ends
    with the uninterrupted run's rows (cycle.csv, triaxial.csv, deposition.csv and profile.csv),
    steps, list builds and (the cycle) its last snapshot of spheres and contacts byte for byte,
    and the checkpoint removed. The isotropic cycle, in its compression and in its decompression;
    the triaxial test in its pressure control and in its shear; both in their preparation (the
    box's starting size comes from the scene built, not from the checkpoint's box); a box compression in its
    compression; a pouring of rods (clumps) in its settling.
  - the cycle stopped at np = 2 and resumed by one process (the chunks and histories travel with
    the checkpoint);
  - kill -9 (no time to write anything) with a checkpoint every 0.3 s of wall time: resumed from
    the last periodic checkpoint, the same results;
  - --resume with another friction is refused (exit 1) naming the parameter that differs.
usage: check_sphere_resume.py SOFTGRAINS SOURCE_DIR WORK_DIR"""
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
fail = []
# Progress lines often enough to stop a run in the stage named by the line it is waiting for.
cases = sphere_cases(src, progress_every=2000)


def command(name, out, np=1, extra=(), resume=False):
    case, sets, _ = cases[name]
    cmd = ([] if np == 1 else MPIRUN + ["-np", str(np)]) + [exe, case, "--set", "Output/Directory=" + out]
    for s in list(sets) + list(extra):
        cmd += ["--set", s]
    return cmd + (["--resume"] if resume else [])


def log_has(out, text):
    log = os.path.join(out, "log")
    return os.path.exists(log) and text in open(log).read()


def stopped(name, out, when, np=1, extra=()):
    """Starts the case, sends SIGTERM (to every process) once the log shows `when`; True when it
    stopped as it should: exit 130, a checkpoint, the hint."""
    p = subprocess.Popen(command(name, out, np, extra), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 300
    while time.time() < deadline and p.poll() is None and not log_has(out, when):
        time.sleep(0.02)
    pids = [p.pid] if np == 1 else [rank_pid(p.pid, r) for r in range(np)]
    for pid in pids:
        if pid is not None and p.poll() is None:
            os.kill(pid, signal.SIGTERM)
    _, err = p.communicate(timeout=300)
    what = "%s np %d, SIGTERM at '%s'" % (name, np, when)
    if p.returncode != 130:
        fail.append("%s: exit %s (expected 130; did it end before the signal?): %s" % (what, p.returncode, err.strip()[-300:]))
        return False
    if not os.path.exists(os.path.join(out, "checkpoint")):
        fail.append("%s: no checkpoint" % what)
        return False
    if "--resume" not in err:
        fail.append("%s: no hint to resume: %s" % (what, err.strip()[-300:]))
    return True


def resumed(name, out, np=1, extra=()):
    r = subprocess.run(command(name, out, np, extra, resume=True), capture_output=True, text=True, timeout=600)
    if r.returncode != 0:
        fail.append("%s: --resume exit %d: %s" % (name, r.returncode, r.stderr.strip()[-400:]))
        return False
    # It continued (not started over): the steps before the resume, from its log line.
    line = [ln for ln in open(os.path.join(out, "log")).read().splitlines() if "resumed from" in ln]
    before = int(line[-1].rsplit("(", 1)[1].split()[0]) if line else 0
    if before <= 0:
        fail.append("%s: the log does not say it resumed after some steps: %s" % (name, line[-1:] or "(no line)"))
    if os.path.exists(os.path.join(out, "checkpoint")):
        fail.append("%s: the checkpoint is left after the run ended" % name)
    return True


def same(name, ref, out, what):
    ok = True
    for f in cases[name][2]:
        diff = row_difference(rows(ref, f), rows(out, f), what, f, "uninterrupted run")
        if diff:
            ok = False
            fail.append(diff)
    sa, sb = summary(ref), summary(out)
    for k in ("steps", "neighbour_builds", "packing_fraction", "Z", "v_c_energy", "fit", "peak", "hypoplastic"):
        if k in sa and sa[k] != sb.get(k):
            ok = False
            fail.append("%s: summary %s %s, the uninterrupted run %s" % (what, k, sb.get(k), sa[k]))
    snaps = os.path.join(ref, "snapshots")
    if name == "cycle" and os.path.isdir(snaps):
        last = sorted(f for f in os.listdir(snaps) if f.startswith("spheres_"))[-1:]
        for f in last + [f.replace("spheres_", "contacts_") for f in last]:
            a = os.path.join(snaps, f)
            if os.path.exists(a) and open(a, "rb").read() != open(os.path.join(out, "snapshots", f), "rb").read():
                ok = False
                fail.append("%s: snapshot %s differs from the uninterrupted run's" % (what, f))
    if ok:
        print("%s: the uninterrupted run's %s and summary" % (what, ", ".join(cases[name][2])))


refs = {}
for name in cases:
    out = os.path.join(work, name + "_ref")
    t = time.time()
    r = subprocess.run(command(name, out), capture_output=True, text=True, timeout=600)
    if r.returncode != 0:
        fail.append("%s: the uninterrupted run: exit %d: %s" % (name, r.returncode, r.stderr.strip()[-400:]))
        continue
    refs[name] = out
    print("%s: uninterrupted in %.1f s" % (name, time.time() - t))

stops = [("cycle", "preparation: step"), ("triaxial", "preparation: step"), ("cycle", "compression: step"), ("cycle", "decompression: step"), ("triaxial", "pressure control: step"),
         ("triaxial", "shear: step"), ("box", "compression: step"), ("rods", "settling: step")]
for k, (name, when) in enumerate(stops):
    if name not in refs:
        continue
    out = os.path.join(work, "%s_term%d" % (name, k))
    if stopped(name, out, when) and resumed(name, out):
        same(name, refs[name], out, "%s stopped at '%s', resumed" % (name, when))

# Two processes stop, one resumes.
if "cycle" in refs:
    out = os.path.join(work, "cycle_np2_np1")
    if stopped("cycle", out, "compression: step", np=2) and resumed("cycle", out):
        same("cycle", refs["cycle"], out, "cycle stopped at np 2, resumed at np 1")

# kill -9 after a periodic checkpoint (one every 0.3 s of wall time), twice, then to the end.
if "box" in refs:
    out = os.path.join(work, "box_kill")
    extra = ["Output/Checkpoint interval=0.005"]
    kills = 0
    for attempt in range(2):
        p = subprocess.Popen(command("box", out, extra=extra, resume=attempt > 0), stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL)
        ck = os.path.join(out, "checkpoint")
        t0 = time.time()
        while p.poll() is None and time.time() - t0 < 120 and not (os.path.exists(ck) and os.path.getmtime(ck) > t0 + 0.5):
            time.sleep(0.02)
        if p.poll() is None:
            p.kill()
            kills += 1
        p.wait()
    if kills == 0:
        fail.append("box, kill -9: the run ended before it could be killed")
    elif resumed("box", out, extra=extra):
        same("box", refs["box"], out, "box killed %d times (kill -9), resumed from periodic checkpoints" % kills)

# Another case's checkpoint is refused.
if "cycle" in refs:
    out = os.path.join(work, "cycle_other")
    if stopped("cycle", out, "compression: step"):
        r = subprocess.run(command("cycle", out, extra=["Materials/Grain friction=0.4"], resume=True), capture_output=True,
                           text=True, timeout=300)
        if r.returncode != 1 or "Grain friction" not in r.stderr or "checkpoint" not in r.stderr:
            fail.append("cycle, --resume with another friction: exit %d: %s" % (r.returncode, r.stderr.strip()[-300:]))
        else:
            print("cycle, --resume with another friction: refused: %s" % r.stderr.strip().splitlines()[-1][:200])

if fail:
    print("FAILED:\n  " + "\n  ".join(fail))
    sys.exit(1)
print("sphere resume: all checks passed")
