#!/usr/bin/python3
"""Markdown table of tests/benchmarks/biaxial_cost.sh: for each friction, each variant's steps, wall
time, inertial number, and peak / residual / dilatancy angles with their differences from the
reference variant. Usage: biaxial_cost.py RESULTS_DIR FRICTION..."""
import json
import os
import sys

ORDER = ["finer", "reference", "study", "seed2", "rate_x2", "step_x2", "strain_4pc", "rate_x2_step_x2", "rate_half",
         "rate_half_step_x2", "step_half"]
LABEL = {"reference": "I 5e-4, h/2 (reference)", "study": "I 1e-3, h, 6 % (the study)",
         "seed2": "the study, another sample (Seed 2)", "rate_x2": "I 2e-3", "step_x2": "h x 2",
         "strain_4pc": "final strain 4 %", "rate_x2_step_x2": "I 2e-3 and h x 2", "rate_half": "I 5e-4",
         "rate_half_step_x2": "I 5e-4 and h x 2", "step_half": "h/2", "finer": "I 2.5e-4, h/2 (convergence of the reference)"}


def load(root, variant, mu):
    path = os.path.join(root, f"{variant}_mu{mu}", "summary.json")
    if not os.path.exists(path):
        return None
    s = json.load(open(path))
    return s if s.get("complete") else None


def main(root, frictions):
    for mu in frictions:
        runs = {v: load(root, v, mu) for v in ORDER}
        ref = runs["reference"]
        print(f"\nmu = {mu}\n")
        print("| settings | steps | wall time, s | I max | peak phi, deg (difference) | residual phi, deg (difference) "
              "| dilatancy psi at peak, deg (difference) |")
        print("|---|---|---|---|---|---|---|")
        for v in ORDER:
            s = runs[v]
            if s is None:
                continue

            def cell(value, ref_value):
                if ref is None or v == "reference":
                    return f"{value:.2f}"
                return f"{value:.2f} ({value - ref_value:+.2f})"
            peak, res = s["peak"], s["residual"]
            r = ref or s
            print(f"| {LABEL[v]} | {s['steps']} | {s['wall_time']['total']:.0f} | {s['inertial_number_max']:.1e} "
                  f"| {cell(peak['phi_deg'], r['peak']['phi_deg'])} | {cell(res['phi_deg'], r['residual']['phi_deg'])} "
                  f"| {cell(peak['psi_deg'], r['peak']['psi_deg'])} |")
    return 0


if __name__ == "__main__":
    if len(sys.argv) < 3:
        print(__doc__)
        sys.exit(2)
    sys.exit(main(sys.argv[1], sys.argv[2:]))
