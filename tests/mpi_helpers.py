"""What the MPI and restart checks share (check_mpi.py, check_mpi_spheres.py, check_sphere_resume.py)."""
import csv
import glob
import json
import os

MPIRUN = ["mpirun", "--allow-run-as-root", "--oversubscribe", "--bind-to", "none"]


def rank_pid(parent, rank):
    """The pid of the process of `rank` among the children of mpirun."""
    for d in glob.glob("/proc/[0-9]*"):
        try:
            if int(open(d + "/stat").read().split(")")[1].split()[1]) != parent:
                continue
            env = open(d + "/environ", "rb").read().split(b"\0")
        except (OSError, ValueError, IndexError):
            continue
        if b"OMPI_COMM_WORLD_RANK=%d" % rank in env:
            return int(os.path.basename(d))
    return None


def rows(folder, name):
    """The rows of a run's CSV, the wall-time columns left out (they differ from run to run)."""
    with open(os.path.join(folder, name)) as f:
        return [{k: v for k, v in r.items() if "wall_time" not in k} for r in csv.DictReader(f)]


def row_difference(a, b, what, name, other):
    """None when the rows b equal the reference rows a (not empty); else a message naming the first
    row and fields that differ, or the row counts (`other`: what the reference is)."""
    if a and a == b:
        return None
    for i, (x, y) in enumerate(zip(a, b)):
        d = [k for k in x if x[k] != y.get(k)]
        if d:
            return "%s: %s row %d differs from the %s in %s (%s against %s)" % (what, name, i + 1, other, d[:4], y[d[0]], x[d[0]])
    return "%s: %s has %d rows, the %s %d" % (what, name, len(b), other, len(a))


def summary(folder):
    with open(os.path.join(folder, "summary.json")) as f:
        return json.load(f)


def sphere_cases(src, progress_every=None):
    """The small cases of the four sphere protocols: {name: (case file, --set values, the CSVs to compare)}:
    a frictional isotropic cycle of 400 spheres, a triaxial test brought to 150 kPa, a box
    compression of 500 spheres, a pouring of 300 rods into a cylinder. progress_every: steps between
    progress lines (the cycle and the triaxial test 4 times as often), else the cases' own."""
    cases = {
        "cycle": (os.path.join(src, "cases", "spheres", "isotropic_cycle.prm"),
                  ["Spheres/Number of spheres=400", "Materials/Grain friction=0.5"], ["cycle.csv"]),
        "triaxial": (os.path.join(src, "cases", "goncu_spheres", "triaxial.prm"),
                     ["Spheres/Number of spheres=400", "Materials/Grain friction=0.5", "Triaxial/Final axial strain=0.02",
                      "Triaxial/Initial pressure=1.5e5"],
                     ["triaxial.csv"]),
        "box": (os.path.join(src, "cases", "deposition", "box_compression.prm"),
                ["Spheres/Number of spheres=500", "Box compression/Final side=8", "Box compression/Initial side=16",
                 "Box compression/Height=15", "Box compression/Relaxation time=30", "Box compression/Strain rate=0.02"],
                ["deposition.csv", "profile.csv"]),
        "rods": (os.path.join(src, "cases", "deposition", "shapes.prm"),
                 ["Spheres/Number of spheres=300", "Pouring/Container=cylinder", "Pouring/Container diameter=8",
                  "Pouring/Wall exclusion=2"],
                 ["deposition.csv", "profile.csv"]),
    }
    if progress_every:
        for name, (_, sets, _) in cases.items():
            every = progress_every // 4 if name in ("cycle", "triaxial") else progress_every
            sets.append("Output/Progress interval=%d" % every)
    return cases
