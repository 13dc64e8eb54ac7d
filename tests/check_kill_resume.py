#!/usr/bin/python3
"""kill -9 at random times, then --resume (issue #22: keep what worked): after every kill each
file under its final name reads (summary.json parses, every CSV row is whole, every HDF5 snapshot
opens), and the run resumed again and again ends with the uninterrupted run's compaction.csv,
field for field (the wall times excepted). A checkpoint every 1.2 s of wall time, so that the
kills fall inside levels as well as between them.
usage: check_kill_resume.py SOFTGRAINS CASE.prm WORK_DIR"""
import csv
import glob
import json
import os
import random
import shutil
import signal
import subprocess
import sys

import h5py

exe, case, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
common = ["--set", "Sample/Number of grains=300", "--set", "Output/Plots=false", "--set", "Output/Progress interval=0",
          "--set", "Output/Checkpoint interval=0.02"]
ref, run = os.path.join(work, "uninterrupted"), os.path.join(work, "killed")
if subprocess.run([exe, case, "--set", "Output/Directory=" + ref] + common, capture_output=True).returncode != 0:
    sys.exit("the uninterrupted run failed")
fail = []


def final_files_read(folder, when):
    for f in glob.glob(os.path.join(folder, "summary.json")):
        try:
            json.load(open(f))
        except ValueError as e:
            fail.append("%s: summary.json does not parse: %s" % (when, e))
    for f in glob.glob(os.path.join(folder, "compaction.csv")):
        rows = open(f).read().splitlines()
        if any(len(r.split(",")) != len(rows[0].split(",")) for r in rows):
            fail.append("%s: compaction.csv has a short row" % when)
    for f in glob.glob(os.path.join(folder, "snapshots", "*.h5")):
        try:
            with h5py.File(f, "r") as h5:
                h5["grains/centres"][:]
        except Exception as e:
            fail.append("%s: %s does not read: %s" % (when, f, e))


rng, kills, first = random.Random(22), 0, True
while kills < 40:
    args = [exe, case, "--set", "Output/Directory=" + run] + common + ([] if first else ["--resume"])
    first = False
    p = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        _, err = p.communicate(timeout=rng.uniform(0.5, 3.0))
        break
    except subprocess.TimeoutExpired:
        p.send_signal(signal.SIGKILL)
        p.communicate()
        kills += 1
        final_files_read(run, "after kill %d" % kills)
else:
    # 40 kills before the end (a loaded machine runs less between two kills): resume to the end
    # without a time limit, as the test means to.
    p = subprocess.Popen([exe, case, "--set", "Output/Directory=" + run] + common + ["--resume"],
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, err = p.communicate()
if p.returncode != 0:
    fail.append("the resumed run ended with exit %d: %s" % (p.returncode, err.decode(errors="replace")[-400:]))
a = list(csv.DictReader(open(os.path.join(ref, "compaction.csv"))))
b = list(csv.DictReader(open(os.path.join(run, "compaction.csv"))))
if len(a) != len(b):
    fail.append("%d rows uninterrupted, %d after the kills" % (len(a), len(b)))
diff = [(i, k, x[k], y[k]) for i, (x, y) in enumerate(zip(a, b)) for k in x if k != "wall_time" and x[k] != y[k]]
if diff:
    fail.append("fields that differ from the uninterrupted run: %s" % diff[:8])
print("%d kills with -9, then resumed to the end: %d rows, %d fields differ (wall time excepted)" % (kills, len(b), len(diff)))
if kills == 0:
    fail.append("no kill happened (the run was faster than the first kill)")
if fail:
    print("\n".join(fail))
    sys.exit(1)
