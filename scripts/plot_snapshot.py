#!/usr/bin/python3
"""Draws one stable state of a run as Cantor et al. 2020 draw their Fig. 1: the deformable grains
in their current shape, each cell shaded by its volumetric strain -ln J (J the cell's mean
dilatation), the walls around them; rigid disks as circles.

    /usr/bin/python3 scripts/plot_snapshot.py RUN_DIR [LEVEL] [--zoom F] [-o PNG]

LEVEL counts the stable states from 1 (snapshots/snapshot_NNNN.h5 holds state NNNN + 1); without
it, the last snapshot in the folder. --zoom F (0 < F <= 1) shows the central F of the box's
width and height (1500 grains are hard to see whole). The default output is
RUN_DIR/snapshot_level<LEVEL>.png. Needs python3-h5py (scripts/setup.sh installs it).
scripts/cantor2020_report.py draws its Fig. 1 with the functions here.
"""
import csv
import glob
import os
import re
import sys

import numpy as np

from plot_common import plt, save

from matplotlib.collections import PatchCollection, PolyCollection  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402


def snapshot_files(run):
    """The run's snapshots, by state: {level (from 1): path}."""
    return {int(re.search(r"(\d+)\.h5$", f).group(1)) + 1: f
            for f in glob.glob(os.path.join(run, "snapshots", "snapshot_*.h5"))}


def view_box(pts, zoom):
    """(lo, hi) of the view: the points' extent, or its central fraction zoom."""
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    if zoom < 1:
        mid, half = 0.5 * (lo + hi), 0.5 * zoom * (hi - lo)
        lo, hi = mid - half, mid + half
    return lo, hi


def state_rows(run):
    """The rows of the run's compaction.csv (row k = stable state k + 1); [] without it."""
    table = os.path.join(run, "compaction.csv")
    if not os.path.exists(table):
        return []
    with open(table) as f:
        return list(csv.DictReader(f))


def state_label(run, level):
    """': P/E = ..., phi = ...' of a state from the run's table, or '' when it has none."""
    rows = state_rows(run)
    if level - 1 < len(rows):
        r = rows[level - 1]
        return ": P/E = %.3g, phi = %.4f" % (float(r["P_over_E"]), float(r["phi"]))
    return ""


def draw_state(fig, ax, path, zoom=1.0, colorbar=True):
    """Draws snapshot file `path` into ax: cells shaded by -ln J on a range symmetric about 0
    (darker = more compressed, dilated cells in blue), walls as lines, rigid disks as circles.
    zoom < 1 shows the central part of the box. Needs h5py (ImportError otherwise)."""
    import h5py
    with h5py.File(path, "r") as h5:
        if "deformable" in h5:
            pts = h5["deformable/points"][:, :2]
            cells = h5["deformable/cells"][:]
            eps = h5["deformable/volumetric_strain"][:]
            lim = max(np.abs(eps).max(), 1e-12)
            col = PolyCollection(pts[cells], array=eps, cmap="RdBu_r", edgecolors="none")
            col.set_clim(-lim, lim)
            ax.add_collection(col)
            if colorbar:
                fig.colorbar(col, ax=ax, shrink=0.8, label="volumetric strain -ln J (per cell)")
            extent = np.array([pts.min(axis=0), pts.max(axis=0)])
        else:
            c = h5["grains/centres"][:, :2]
            r = h5["grains/radius"][:]
            ax.add_collection(PatchCollection([Circle(x, R) for x, R in zip(c, r)], facecolor="0.75",
                                              edgecolor="0.3", lw=0.3))
            extent = np.array([(c - r[:, None]).min(axis=0), (c + r[:, None]).max(axis=0)])
        if "walls" in h5:
            wp = h5["walls/points"][:, :2]
            for a, b in h5["walls/lines"][:]:
                ax.plot(wp[[a, b], 0], wp[[a, b], 1], "k-", lw=1)
    lo, hi = view_box(extent, zoom)
    pad = 0. if zoom < 1 else 0.02 * (hi - lo).max()
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(lo[1] - pad, hi[1] + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x, m")
    ax.set_ylabel("y, m")


def main(argv):
    args, out, zoom = [], None, 1.0
    i = 1
    while i < len(argv):
        if argv[i] in ("-o", "--zoom") and i + 1 < len(argv):
            if argv[i] == "-o":
                out = argv[i + 1]
            else:
                try:
                    zoom = float(argv[i + 1])
                except ValueError:
                    zoom = -1.
                if not 0 < zoom <= 1:
                    print("plot_snapshot: --zoom takes a fraction of the box in (0, 1], got '%s'" % argv[i + 1],
                          file=sys.stderr)
                    return 2
            i += 2
        else:
            args.append(argv[i])
            i += 1
    if not 1 <= len(args) <= 2:
        print(__doc__)
        return 2
    run = args[0]
    try:
        import h5py  # noqa: F401
    except ImportError:
        print("plot_snapshot: needs python3-h5py (scripts/setup.sh installs it)", file=sys.stderr)
        return 1
    files = snapshot_files(run)
    if not files:
        print("plot_snapshot: %s has no snapshots/snapshot_*.h5 (Output/Snapshots = false, or none yet)" % run,
              file=sys.stderr)
        return 1
    if len(args) == 2:
        if not args[1].isdigit() or int(args[1]) < 1:
            print("plot_snapshot: LEVEL is a stable state counted from 1, got '%s'" % args[1], file=sys.stderr)
            return 2
        level = int(args[1])
        if level not in files:
            print("plot_snapshot: no snapshot of state %d in %s (present: %s)" % (
                level, run, ", ".join(str(h) for h in sorted(files))), file=sys.stderr)
            return 1
    else:
        level = max(files)
    fig, ax = plt.subplots(figsize=(7, 7))
    draw_state(fig, ax, files[level], zoom)
    ax.set_title("%s, state %d%s" % (os.path.basename(os.path.normpath(run)), level, state_label(run, level)),
                 fontsize=10)
    out = out or os.path.join(run, "snapshot_level%d.png" % level)
    save(fig, out)
    print("wrote %s" % out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
