#!/usr/bin/python3
"""The contacts of a sphere snapshot (snapshots/contacts_NNNN.vtu, issue #25) against the run's own
rows: a frictional isotropic cycle of 400 spheres; at the end of the compression (v = 0.75, where a
snapshot and a row are written from the same state) the snapshot's contact lines, read with
meshio (Debian's python3-meshio, as ParaView's users read them), give back
  - the pressure of the row: P = tr(sum_c f_c ⊗ l_c) / (3 V), from the lines' forces and ends,
    against the stepper's virial (another code path: the pair loop), to 2e-3 (the row's forces are
    those of the step's middle velocities, the snapshot's of its end: the dashpots differ by the
    last half kick);
  - the contact count of every sphere in spheres_NNNN.vtu (each line counted at both ends);
  - the row's sliding fraction to 0.02, and |f_t| <= mu f_n on every line (to round-off);
and snapshots.pvd lists each contacts file as part 1 of its time step.
usage: check_sphere_snapshots.py SOFTGRAINS SOURCE_DIR WORK_DIR"""
import csv
import json
import os
import re
import shutil
import subprocess
import sys

import meshio
import numpy as np

exe, src, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
MU = 0.5
r = subprocess.run([exe, os.path.join(src, "cases", "spheres", "isotropic_cycle.prm"), "--set", "Output/Directory=" + work,
                    "--set", "Spheres/Number of spheres=400", "--set", "Materials/Grain friction=%g" % MU,
                    "--set", "Output/Progress interval=0"], capture_output=True, text=True, timeout=600)
if r.returncode != 0:
    sys.exit("the cycle failed (exit %d): %s" % (r.returncode, r.stderr[-400:]))
fail = []
rows = list(csv.DictReader(open(os.path.join(work, "cycle.csv"))))
row = [x for x in rows if x["phase"] == "compression"][-1]
summary = json.load(open(os.path.join(work, "summary.json")))
V = summary["solid_volume"] / float(row["volume_fraction"])

c = meshio.read(os.path.join(work, "snapshots", "contacts_0001.vtu"))
s = meshio.read(os.path.join(work, "snapshots", "spheres_0001.vtu"))
lines = c.cells_dict["line"]
F = c.cell_data_dict["force"]["line"]
fn = c.cell_data_dict["normal_force"]["line"]
ft = c.cell_data_dict["tangential_force"]["line"]
sliding = c.cell_data_dict["sliding"]["line"]
l = c.points[lines[:, 1]] - c.points[lines[:, 0]]
P = np.einsum("ki,ki->", F, l) / (3. * V)
P_row = float(row["pressure"])
print("end of compression: %d contacts, P from the snapshot %.6g Pa, the row's %.6g Pa (%.2e)" %
      (len(lines), P, P_row, abs(P / P_row - 1.)))
if not abs(P / P_row - 1.) < 2e-3:
    fail.append("the snapshot's contacts give P = %g Pa, the row %g Pa" % (P, P_row))
# Each line starts at the centre of its first sphere (its far end may be a periodic image); the
# spheres' own counts hold each line twice.
from scipy.spatial import cKDTree  # noqa: E402
dist, _ = cKDTree(s.points).query(c.points[lines[:, 0]])
unmatched = int(np.sum(dist > 1e-9))
total = int(s.point_data["contacts"].sum())
if unmatched or total != 2 * len(lines):
    fail.append("the spheres' contact counts sum to %d for %d lines (%d line starts off a sphere centre)" %
                (total, len(lines), unmatched))
frac = float(np.mean(sliding)) if len(sliding) else 0.
if not abs(frac - float(row["sliding_fraction"])) < 0.02:
    fail.append("sliding fraction %.4f in the snapshot, %.4f in the row" % (frac, float(row["sliding_fraction"])))
over = np.max(ft - MU * fn) if len(fn) else 0.
if over > 1e-9 * max(1., float(np.max(fn))):
    fail.append("a contact exceeds the Coulomb limit by %g N" % over)
print("sliding fraction %.4f (row %.4f); largest |f_t| - mu f_n %.3g N" % (frac, float(row["sliding_fraction"]), over))
pvd = open(os.path.join(work, "snapshots.pvd")).read()
parts = re.findall(r'part="1" file="(snapshots/contacts_\d+\.vtu)"', pvd)
if not parts or not all(os.path.isfile(os.path.join(work, p)) for p in parts) or \
        len(parts) != len(re.findall(r'part="0"', pvd)):
    fail.append("snapshots.pvd lists %d contacts files for %d sphere files" % (len(parts), len(re.findall(r'part="0"', pvd))))
if fail:
    sys.exit("FAILED:\n  " + "\n  ".join(fail))
print("the snapshot's contacts agree with the run's rows")
