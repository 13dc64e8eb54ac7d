#!/usr/bin/python3
"""Disk-full test (issue #22): a run whose output disk fills up stops with exit code 3 and a
message, leaves no temporary file and nothing corrupt under a final name (every HDF5, VTU, CSV
and JSON file that exists reads back), and its checkpoint, if one was written, resumes to the
end on a disk with room; the same at np = 2 (MPI, the snapshots written collectively), resumed
serially. A read-only mount as the output folder is an input error (exit 1).

The disk is a small tmpfs, mounted for the test; where mounting is not allowed (not root, a
container without CAP_SYS_ADMIN) the test is skipped with exit code 77 and a message.
usage: check_disk_full.py SOFTGRAINS CASE.prm WORK_DIR"""
import glob
import json
import os
import shutil
import subprocess
import sys

exe, case, work = sys.argv[1], sys.argv[2], sys.argv[3]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
small = os.path.join(work, "small")
os.makedirs(small)
# A small rigid case: its outputs at every stable state are ~200 kB (snapshot, VTU blocks,
# checkpoint), so these sizes fill the disk at different writes.
common = ["--set", "Sample/Number of grains=300", "--set", "Output/Plots=false", "--set", "Output/Progress interval=0"]
failures = []
ran = 0
# Under MPI (np = 2) the HDF5 snapshot is written collectively: 140k fills the disk at the first
# snapshot's HDF5 file (its space is reserved before the collective write, so every process
# stops alike; a collective write failing on one process only hung the job), 420k at the second.
mpirun = ["mpirun", "--allow-run-as-root", "--oversubscribe", "--bind-to", "none", "-np", "2"]
for size, np in (("160k", 1), ("260k", 1), ("420k", 1), ("700k", 1), ("140k", 2), ("420k", 2)):
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=" + size, "tmpfs", small],
                      stderr=subprocess.DEVNULL).returncode != 0:
        print("SKIPPED: cannot mount a tmpfs here (needs root and CAP_SYS_ADMIN)")
        sys.exit(77)
    if np > 1:
        size += " np %d" % np
    try:
        run = os.path.join(small, "run")
        try:
            p = subprocess.run((mpirun if np > 1 else []) + [exe, case, "--set", "Output/Directory=" + run] + common,
                               capture_output=True, text=True, timeout=300)
        except subprocess.TimeoutExpired:
            failures.append("disk %s: the run did not stop within 300 s (a hang)" % size)
            continue
        ran += 1
        last = [l for l in p.stderr.strip().splitlines() if "stopped" in l]
        print("disk %s: exit %d: %s" % (size, p.returncode, last[0] if last else ""))
        if p.returncode != 3 or "cannot write" not in p.stderr:
            failures.append("disk %s: expected exit 3 with 'cannot write', got %d: %s" % (size, p.returncode, p.stderr[-400:]))
        tmp = [f for f in glob.glob(run + "/**", recursive=True) if f.endswith(".tmp")]
        if tmp:
            failures.append("disk %s: temporaries left: %s" % (size, tmp))
        import h5py
        for f in glob.glob(run + "/snapshots/*.h5"):
            try:
                with h5py.File(f, "r") as h5:
                    n = h5["grains/centres"].shape[0]
                    if n != 300:
                        failures.append("%s: %d grains" % (f, n))
            except Exception as e:  # a corrupt file under its final name
                failures.append("disk %s: %s does not read: %s" % (size, f, e))
        import meshio
        for f in glob.glob(run + "/snapshots/*.vtu"):
            try:
                meshio.read(f)
            except Exception as e:
                failures.append("disk %s: %s does not read: %s" % (size, f, e))
        for f in glob.glob(run + "/summary.json"):
            try:
                json.load(open(f))
            except Exception as e:
                failures.append("disk %s: %s does not read: %s" % (size, f, e))
        for f in glob.glob(run + "/compaction.csv"):
            rows = open(f).read().splitlines()
            if any(len(r.split(",")) != len(rows[0].split(",")) for r in rows):
                failures.append("disk %s: %s has a short row" % (size, f))
        # The checkpoint left behind resumes to the end on a disk with room.
        if os.path.exists(os.path.join(run, "checkpoint")):
            big = os.path.join(work, "resumed_" + size.replace(" ", "_"))
            shutil.copytree(run, big)
            r = subprocess.run([exe, case, "--resume", "--set", "Output/Directory=" + big] + common, capture_output=True,
                               text=True, timeout=600)
            print("  resumed from its checkpoint: exit %d" % r.returncode)
            if r.returncode != 0 or "resumed at level" not in r.stdout:
                failures.append("disk %s: the checkpoint did not resume to the end: %d %s" % (size, r.returncode, r.stderr[-400:]))
    finally:
        subprocess.run(["umount", small])
# A read-only mount as the output folder: an input error naming the parameter, exit 1.
if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k,ro", "tmpfs", small], stderr=subprocess.DEVNULL).returncode == 0:
    try:
        p = subprocess.run([exe, case, "--set", "Output/Directory=" + small] + common, capture_output=True, text=True,
                           timeout=120)
        print("read-only mount: exit %d: %s" % (p.returncode, p.stderr.strip()[:160]))
        if p.returncode != 1 or "parameter 'Directory'" not in p.stderr or "Read-only file system" not in p.stderr:
            failures.append("read-only mount: expected exit 1 naming Output/Directory, got %d: %s" % (p.returncode, p.stderr))
    finally:
        subprocess.run(["umount", small])
if failures:
    print("\n".join(failures))
    sys.exit(1)
print("disk-full test passed on %d disk sizes" % ran)
