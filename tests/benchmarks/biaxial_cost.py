#!/usr/bin/python3
"""Markdown table of tests/benchmarks/biaxial_cost.sh: for each friction, each variant's steps, wall
time, inertial number, and peak / residual / dilatancy angles with their differences from the
reference variant. Usage: biaxial_cost.py RESULTS_DIR FRICTION..."""
import json
import os
import sys

ORDER = ["I2.5e-4_h6e-4", "I5e-4_h6e-4", "I1e-3_h6e-4", "I1e-3_h1.2e-3", "I1e-3_h1.2e-3_seed2", "I5e-4_h1.2e-3",
         "I2e-3_h1.2e-3", "I1e-3_h1.2e-3_4pc", "I5e-4_h2.4e-3", "I1e-3_h2.4e-3", "I2e-3_h2.4e-3"]
REFERENCE = "I5e-4_h6e-4"


def label(v):
    parts = v.split("_")
    text = f"I {parts[0][1:]}, h {parts[1][1:]}"
    extra = {"seed2": ", another sample (Seed 2)", "4pc": ", to 4 % strain"}
    text += "".join(extra[p] for p in parts[2:])
    if v == REFERENCE:
        text += " (reference)"
    if v == "I2.5e-4_h6e-4":
        text += " (convergence)"
    if v == "I1e-3_h6e-4":
        text += " (the study)"
    return text


def load(root, variant, mu):
    path = os.path.join(root, f"{variant}_mu{mu}", "summary.json")
    if not os.path.exists(path):
        return None
    s = json.load(open(path))
    return s if s.get("complete") else None


def main(root, frictions):
    for mu in frictions:
        runs = {v: load(root, v, mu) for v in ORDER}
        ref = runs[REFERENCE]
        print(f"\nmu = {mu}\n")
        print("| settings | steps | wall time, s | I max | peak phi, deg (difference) | residual phi, deg (difference) "
              "| dilatancy psi at peak, deg (difference) |")
        print("|---|---|---|---|---|---|---|")
        for v in ORDER:
            s = runs[v]
            if s is None:
                continue

            def cell(value, ref_value):
                if ref is None or v == REFERENCE:
                    return f"{value:.2f}"
                return f"{value:.2f} ({value - ref_value:+.2f})"
            peak, res = s["peak"], s["residual"]
            r = ref or s
            print(f"| {label(v)} | {s['steps']} | {s['wall_time']['total']:.0f} | {s['inertial_number_max']:.1e} "
                  f"| {cell(peak['phi_deg'], r['peak']['phi_deg'])} | {cell(res['phi_deg'], r['residual']['phi_deg'])} "
                  f"| {cell(peak['psi_deg'], r['peak']['psi_deg'])} |")
    return 0


if __name__ == "__main__":
    if len(sys.argv) < 3:
        print(__doc__)
        sys.exit(2)
    sys.exit(main(sys.argv[1], sys.argv[2:]))
