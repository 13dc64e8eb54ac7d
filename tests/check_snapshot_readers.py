#!/usr/bin/python3
"""Snapshots open in standard tools (issue #22): for a rigid compaction and a deformable grain
(quadrilaterals, and triangles: disk_t96),
meshio (Debian's python3-meshio) reads every VTU block of snapshots.pvd, and its cell counts and
fields equal those of the HDF5 file of the same state read by h5py (two writers, two readers);
the HDF5 datasets carry units, ids are integers, deformable runs hold their node contacts, and
the walls end at the box corners. If pvpython (Debian's paraview) is installed, ParaView's
default reader opens snapshots.pvd with the same cell counts.

usage: check_snapshot_readers.py SOFTGRAINS SOURCE_DIR WORK_DIR"""
import math
import os
import re
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

import h5py
import meshio
import numpy as np

exe, src, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
fail = []


def check(cond, msg):
    if not cond:
        fail.append(msg)


def run(case, out, *sets):
    args = [exe, os.path.join(src, "cases", case), "--set", "Output/Directory=" + out, "--set", "Output/Plots=false"]
    for s in sets:
        args += ["--set", s]
    p = subprocess.run(args, capture_output=True, text=True, timeout=900)
    if p.returncode != 0:
        sys.exit("%s failed (%d): %s" % (case, p.returncode, p.stderr))


rigid = os.path.join(work, "rigid")
run("quickstart.prm", rigid, "Sample/Number of grains=120", "Compaction/Pressure levels=1e-4, 1e-3",
    "Compaction/Ramp steps=200", "Compaction/Hold window=200", "Output/Progress interval=0")
grain = os.path.join(work, "grain")
run("single_grain_pressure_step.prm", grain)
# The same grain as linear triangles (disk_t96): a triangle block.
triangles = os.path.join(work, "triangles")
run("single_grain_pressure_step.prm", triangles, "Deformable grains/Mesh=" + os.path.join(src, "meshes", "disk_t96.msh"))

for folder in (rigid, grain, triangles):
    pvd = ET.parse(os.path.join(folder, "snapshots.pvd")).getroot()
    sets = pvd.findall("./Collection/DataSet")
    check(len(sets) > 0, folder + ": empty snapshots.pvd")
    times = sorted({float(d.get("timestep")) for d in sets})
    for d in sets:
        vtu = os.path.join(folder, d.get("file"))
        block = d.get("name")
        h5name = vtu.rsplit("_", 1)[0] + ".h5"
        m = meshio.read(vtu)
        with h5py.File(h5name, "r") as h5:
            g = h5[block]
            check(abs(h5.attrs["time"] - float(d.get("timestep"))) < 1e-12 * max(1., abs(h5.attrs["time"])),
                  vtu + ": time differs from the HDF5 file's")
            for name, ds in g.items():
                check("units" in ds.attrs, "%s:%s/%s has no units" % (h5name, block, name))
            n_cells = sum(len(c.data) for c in m.cells)
            if block == "grains":
                n = g["centres"].shape[0]
                check(n_cells == n and m.cells[0].type == "vertex", "%s: %d vertices for %d grains" % (vtu, n_cells, n))
                check(np.allclose(m.point_data["radius"].ravel(), g["radius"][:]), vtu + ": radius differs from HDF5")
                check(g["id"].dtype.kind == "i" and m.point_data["id"].dtype.kind == "i", vtu + ": ids are not integers")
                check(h5["grains/radius"].attrs["units"] == "m", "radius units")
            elif block == "contacts":
                n = g["lines"].shape[0]
                check(n_cells == n, "%s: %d lines for %d contacts" % (vtu, n_cells, n))
                check(n > 0, vtu + ": no contacts in a compacted state")
                fn = m.cell_data["normal_force"][0].ravel()
                check(np.allclose(fn, g["normal_force"][:]), vtu + ": normal force differs from HDF5")
                # The force vector's normal part is the normal force (independent fields).
                check(np.all(np.linalg.norm(m.cell_data["force"][0], axis=1) >= np.abs(fn) * (1 - 1e-9)),
                      vtu + ": |force| below its normal component")
                if folder != rigid:
                    check(np.all(m.cell_data["kind"][0] == 1), vtu + ": a deformable grain's contacts are node contacts")
            elif block == "walls":
                pts = g["points"][:]
                check(g["lines"].shape[0] == 4 and n_cells == 4, vtu + ": not four walls")
                # Box walls end at the corners: every end point is shared by two walls.
                ends = [tuple(np.round(p[:2], 12)) for p in pts]
                check(all(ends.count(e) == 2 for e in ends), "%s: walls do not meet at the corners: %s" % (vtu, ends))
            elif block == "deformable":
                n = g["cells"].shape[0]
                kind, nv = ("triangle", 3) if folder == triangles else ("quad", 4)
                check(n_cells == n and m.cells[0].type == kind and g["cells"].shape[1] == nv,
                      "%s: %d %ss for %d cells" % (vtu, n_cells, kind, n))
                J = m.cell_data["J"][0].ravel()
                check(np.allclose(m.cell_data["volumetric_strain"][0].ravel(), -np.log(J)), vtu + ": volumetric strain is not -ln J")
                check(g["grain_id"].dtype.kind == "i", h5name + ": grain_id is not an integer")
    blocks = {d.get("name") for d in sets}
    check(blocks == ({"grains", "contacts", "walls"} if folder == rigid else {"contacts", "walls", "deformable"}),
          folder + ": blocks " + str(blocks))

# The numbers of compaction.csv and summary.json against the snapshot of the same state,
# recomputed here from the grains and contacts (an independent path from the one that wrote the
# CSV): phi = sum pi r^2 / box area, the box from the walls; the Love-Weber mean stress
# P_sigma = -(1/2V) sum f . (p1 - p0), f the force on the first grain, p0 its centre, p1 the other
# centre or the wall point. Both to 1e-8 (the CSV prints 10 digits).
import csv
import json
rows = list(csv.DictReader(open(os.path.join(rigid, "compaction.csv"))))
summary = json.load(open(os.path.join(rigid, "summary.json")))
check(len(rows) == len(summary["states"]) == 2, "rigid: %d CSV rows, %d JSON states" % (len(rows), len(summary["states"])))
text = open(os.path.join(rigid, "compaction.csv")).read()
check(not re.search(r"(^|,)-0(,|$)", text, re.M), "compaction.csv holds a -0")
for k, row in enumerate(rows):
    with h5py.File(os.path.join(rigid, "snapshots", "snapshot_%04d.h5" % k), "r") as h5:
        r = h5["grains/radius"][:].ravel()
        wp, wid = h5["walls/points"][:], h5["walls/id"][:].ravel()
        ends = {int(w): wp[2 * i: 2 * i + 2] for i, w in enumerate(wid)}
        W = ends[-2][0][0] - ends[-4][0][0]  # right - left
        H = ends[-3][0][1] - ends[-1][0][1]  # top - bottom
        V = W * H
        phi = np.pi * np.sum(r * r) / V
        pts, f = h5["contacts/points"][:], h5["contacts/force"][:]
        P_sigma = -0.5 / V * np.sum(f[:, :2] * (pts[1::2, :2] - pts[0::2, :2]))
    P = float(row["P"])
    for name, mine, theirs in (("phi", phi, float(row["phi"])), ("P_sigma", P_sigma, float(row["P_sigma"])),
                               ("P_sigma/P", P_sigma / P, float(row["P_sigma_over_P"])),
                               ("JSON phi", phi, summary["states"][k]["phi"]),
                               ("JSON P_sigma/P", P_sigma / P, summary["states"][k]["P_sigma_over_P"])):
        check(abs(mine / theirs - 1) < 1e-8, "state %d: %s from the snapshot %.10g, in the output %.10g" % (k, name, mine, theirs))
    print("state %d: phi %.6f, P_sigma/P %.6f from the snapshot; CSV and JSON agree" % (k, phi, P_sigma / P))

pvpython = shutil.which("pvpython")
if pvpython:
    script = os.path.join(work, "pv.py")
    with open(script, "w") as f:
        f.write("import sys\nfrom paraview.simple import *\nfrom paraview import servermanager as sm\n"
                "r = OpenDataFile(sys.argv[1]); r.UpdatePipeline(max(r.TimestepValues))\nd = sm.Fetch(r)\n"
                "print(r.GetXMLName(), ' '.join('%s=%d' % (d.GetMetaData(i).Get(d.NAME()), d.GetBlock(i).GetNumberOfCells()) "
                "for i in range(d.GetNumberOfBlocks())))\n")
    for folder in (rigid, grain, triangles):
        cmd = [pvpython, "--force-offscreen-rendering", script, os.path.join(folder, "snapshots.pvd")]
        if shutil.which("xvfb-run"):
            cmd = ["xvfb-run", "-a"] + cmd
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
        line = [l for l in p.stdout.splitlines() if "PVDReader" in l]
        print("ParaView:", line[0] if line else p.stdout + p.stderr)
        check(bool(line), folder + ": ParaView's PVD reader did not open snapshots.pvd")
        if line:
            last = sorted(ET.parse(os.path.join(folder, "snapshots.pvd")).getroot().findall("./Collection/DataSet"),
                          key=lambda d: float(d.get("timestep")))[-1].get("file").rsplit("_", 1)[0]
            with h5py.File(os.path.join(folder, last + ".h5"), "r") as h5:
                for k, v in (kv.split("=") for kv in line[0].split()[1:]):
                    ds = "centres" if k == "grains" else "cells" if k == "deformable" else "lines"
                    check(int(v) == h5[k][ds].shape[0], "%s: ParaView shows %s cells of %s, HDF5 has %d" % (folder, v, k, h5[k][ds].shape[0]))
else:
    print("pvpython not installed: ParaView check skipped (Debian package paraview)")

if fail:
    print("\n".join(fail))
    sys.exit(1)
print("snapshots read by meshio%s: rigid and deformable, blocks, counts, fields and units agree with HDF5" %
      (" and ParaView" if pvpython else ""))
