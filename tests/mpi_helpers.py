"""What the MPI checks share (check_mpi.py, check_mpi_spheres.py)."""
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


def summary(folder):
    with open(os.path.join(folder, "summary.json")) as f:
        return json.load(f)
