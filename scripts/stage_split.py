#!/usr/bin/python3
"""Wall time of compaction runs by stage, as markdown tables (docs/performance.md, "The Cantor
2020 curves: wall time by stage").

    /usr/bin/python3 scripts/stage_split.py RUN [RUN ...]          one row per run
    /usr/bin/python3 scripts/stage_split.py --levels RUN           one row per level of a run

RUN is a run folder with summary.json (and compaction.csv for --levels): results/... or data/....
Per run: steps, step cuts, mass boosts, factorisations, Newton iterations, the total and its
split into the rigid preparation, FE, contact solve (NLGS), detection and the rest (the step
loop outside the timed stages, the analysis and the output), with shares of the total, and
the peak resident memory. Per level: steps, wall time, seconds per step, phi, Z*, mass scale.
The times are those the summaries record: say in the text which machine, build and load they
ran under (a run resumed from a checkpoint sums its starts).
"""
import csv
import json
import os
import sys


def run_row(folder):
    with open(os.path.join(folder, "summary.json")) as f:
        s = json.load(f)
    w = s["wall_time"]
    total = w["total"]
    prep = w.get("preparation", 0.)
    parts = [prep, w["fe"], w["nlgs"], w["detection"]]
    rest = total - sum(parts)
    cells = ["%.0f (%.0f %%)" % (x, 100. * x / total) for x in parts + [rest]]
    name = "%s, mu = %g" % (os.path.basename(folder.rstrip("/")), s.get("grain_friction", float("nan")))
    return "| %s | %d | %d | %s | %d | %d | %.0f (%.1f min) | %s | %s |" % (
        name, s["steps"], s["step_cuts"], s.get("mass_boosts", "-"), s["factorisations"], s["newton_iterations"],
        total, total / 60., " | ".join(cells), "%.0f" % s["peak_memory_mb"] if "peak_memory_mb" in s else "-")


def level_rows(folder):
    with open(os.path.join(folder, "compaction.csv")) as f:
        rows = list(csv.DictReader(f))
    with open(os.path.join(folder, "summary.json")) as f:
        prep = json.load(f)["wall_time"].get("preparation", 0.)
    out = ["| level | P/E | mass scale | steps | wall, s | s per step | phi | Z* | P_sigma/P |",
           "|---|---|---|---|---|---|---|---|---|"]
    prev = prep  # level 1's wall time starts after the preparation
    for r in rows:
        wall = float(r["wall_time"])
        steps = int(r["level_steps"])
        out.append("| %d | %.3g | %.3g | %d | %.0f | %.3f | %.5f | %.3f | %.4f |" % (
            int(r["level"]) + 1, float(r["P_over_E"]), float(r["mass_scale"]), steps, wall - prev, (wall - prev) / steps,
            float(r["phi"]), float(r["Z_star"]), float(r["P_sigma_over_P"])))
        prev = wall
    return out


def main(args):
    if not args:
        print(__doc__)
        return 2
    if args[0] == "--levels":
        print("\n".join(level_rows(args[1])))
        return 0
    print("| run | steps | step cuts | mass boosts | factorisations | Newton iterations | total, s | preparation | FE | "
          "contact solve (NLGS) | detection | rest | peak memory, MB |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for folder in args:
        print(run_row(folder))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
