"""Shared by the plot scripts: matplotlib without a display, atomic PNG writes."""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402,F401  (re-exported for the scripts)


def save(fig, path):
    """Writes fig to path under a temporary name, then renames it (no half-written PNG)."""
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=120, bbox_inches="tight")
    os.replace(tmp, path)
    plt.close(fig)


def write_text(path, text):
    """Writes text to path under a temporary name, then renames it (no half-written report)."""
    with open(path + ".tmp", "w") as f:
        f.write(text)
    os.replace(path + ".tmp", path)


def read_columns(path):
    """The columns of a CSV file by header name, as floats (an empty field is NaN; a column with text,
    e.g. cycle.csv's `phase`, as strings); None without rows."""
    import csv
    with open(path) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return None

    def column(k):
        try:
            return [float(r[k]) if r[k] != "" else float("nan") for r in rows]
        except ValueError:
            return [r[k] for r in rows]
    return {k: column(k) for k in rows[0]}


def complete_runs(data, pattern):
    """{x: (folder, summary)} of the folders of `data` named by `pattern` (one group: the number x)
    whose summary.json says the run is complete."""
    import json
    import re
    out = {}
    if not data or not os.path.isdir(data):
        return out
    for name in sorted(os.listdir(data)):
        m = re.fullmatch(pattern, name)
        path = os.path.join(data, name)
        if m and os.path.isfile(os.path.join(path, "summary.json")):
            with open(os.path.join(path, "summary.json")) as f:
                s = json.load(f)
            if s.get("complete"):
                out[float(m.group(1))] = (path, s)
    return out


def fmt(x, spec):
    """x formatted by spec; "" for None and values that are not finite."""
    import math
    return "" if x is None or (isinstance(x, float) and not math.isfinite(x)) else format(x, spec)


def tolerance(summary):
    """A run summary's NLGS tolerance (Contact solver/Tolerance; the default 1e-4 is not in `settings`)."""
    for x in summary.get("settings", []):
        if x.startswith("Contact solver/Tolerance ="):
            return float(x.split("=")[1])
    return 1e-4


def tolerances(summary):
    """A biaxial run's NLGS tolerances as text: "shear" or, when the isotropic stages (compaction
    and hold, Biaxial/Isotropic tolerance) had their own, "isotropic / shear"."""
    shear = summary.get("shear_contact_solve", {}).get("tolerance", tolerance(summary))
    iso = summary.get("isotropic", {}).get("contact_solver_tolerance", shear)
    return f"{shear:g}" if iso == shear else f"{iso:g} / {shear:g}"


def cli(main, doc):
    """The scripts' command line: one argument, RUN_DIR; otherwise print the usage (doc)."""
    if len(sys.argv) != 2 or sys.argv[1] in ("-h", "--help"):
        print(doc)
        sys.exit(0 if len(sys.argv) == 2 else 2)
    if not os.path.isdir(sys.argv[1]):
        print(f"{sys.argv[0]}: {sys.argv[1]} is not a run folder\n\n{doc}", file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1]))


def sources_line(summaries, wall_note=""):
    """The report's closing line: the commits of the runs with their counts, then wall_note."""
    src = {}
    for s in summaries:
        src[s.get("source", "?")] = src.get(s.get("source", "?"), 0) + 1
    return ("Code of the runs: " + ", ".join(f"{k} ({v} runs)" for k, v in sorted(src.items())) +
            "; machine in each summary.json (`machine`)." + (" " + wall_note if wall_note else ""))


def report_main(report, doc, here):
    """The study reports' command line: [--docs DIR] DATA; docs default to <here>/../docs."""
    argv = sys.argv
    docs = os.path.join(here, "..", "docs")
    if len(argv) >= 3 and argv[1] == "--docs":
        docs, argv = argv[2], [argv[0]] + argv[3:]
    if len(argv) != 2:
        print(doc)
        return 2
    return report(argv[1], docs)
