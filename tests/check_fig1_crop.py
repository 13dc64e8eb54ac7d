#!/usr/bin/python3
"""Part of check_report.cmake: the Fig. 1 crops that the checkpoint packs carry
(cantor2020_report.py --fig1-crop, plot_snapshot.crop_snapshot) must draw what the full
snapshots draw, and the report must find them once the full snapshots are gone.

    /usr/bin/python3 tests/check_fig1_crop.py SRC RUN    (RUN: a compaction run with snapshots)

Exits non-zero with a message on the first failure. Leaves RUN without its snapshots/ (renamed
to snapshots.full/)."""
import os
import subprocess
import sys

import numpy as np

src, run = sys.argv[1], sys.argv[2]
sys.path.insert(0, os.path.join(src, "scripts"))
import cantor2020_report  # noqa: E402
import plot_snapshot  # noqa: E402
from plot_common import plt  # noqa: E402


def fail(msg):
    print("check_fig1_crop: " + msg)
    sys.exit(1)


def pixels(path, zoom):
    fig, ax = plt.subplots(figsize=(5, 5))
    plot_snapshot.draw_state(fig, ax, path, zoom)
    fig.canvas.draw()
    a = np.asarray(fig.canvas.buffer_rgba()).copy()
    plt.close(fig)
    return a


# 1. A crop at zoom 0.5 draws, at that zoom, the picture of the full snapshot: the cells it
#    drops are outside the view. Antialiasing at the view's edge may differ by a few pixels; a
#    crop that drops a visible cell changes hundreds (a disk_q20 cell of a 9-grain box is
#    about 20 x 20 pixels here).
files = plot_snapshot.snapshot_files(run)
last = files[max(files)]
crop = os.path.join(os.path.dirname(run.rstrip("/")), "crop_test.h5")
plot_snapshot.crop_snapshot(last, crop, 0.5)
import h5py  # noqa: E402
with h5py.File(last) as a, h5py.File(crop) as b:
    n_full, n_crop = len(a["deformable/cells"]), len(b["deformable/cells"])
if not 0 < n_crop < n_full:
    fail("the zoom-0.5 crop kept %d of %d cells (expected some, not all)" % (n_crop, n_full))
diff = int((pixels(last, 0.5) != pixels(crop, 0.5)).any(axis=2).sum())
if diff > 20:
    fail("the crop draws differently from its snapshot at zoom 0.5: %d pixels differ" % diff)
print("check_fig1_crop: zoom-0.5 crop keeps %d of %d cells, %d pixels differ" % (n_crop, n_full, diff))

# 2. --fig1-crop writes the states Fig. 1 draws into RUN/fig1/, and without snapshots/ the report
#    chooses the same states from the crops.
before = cantor2020_report.fig1_choice(run)[2]
out = subprocess.run([sys.executable, os.path.join(src, "scripts", "cantor2020_report.py"), "--fig1-crop", run],
                     capture_output=True, text=True)
listed = out.stdout.split()
if out.returncode != 0 or len(listed) != len(before):
    fail("--fig1-crop failed or listed %s for states %s\n%s%s" % (listed, before, out.stdout, out.stderr))
os.rename(os.path.join(run, "snapshots"), os.path.join(run, "snapshots.full"))
choice = cantor2020_report.fig1_choice(run)
if choice is None or choice[2] != before or not all("/fig1/" in choice[0][k] for k in before):
    fail("without snapshots/ the report's Fig. 1 states are %s, from %s; expected %s from fig1/" % (
        None if choice is None else choice[2], None if choice is None else choice[0], before))
print("check_fig1_crop: states %s drawn from the crops %s" % (before, ", ".join(listed)))
