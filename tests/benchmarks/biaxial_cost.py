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
# The contact solver's tolerance on one isotropic state (the shared preparation file).
TOL_ORDER = ["I1e-3_h6e-4_tol2.5e-5_cap3e4", "I1e-3_h6e-4_tol1e-4_cap3e4", "I1e-3_h6e-4_tol1e-4", "I1e-3_h6e-4_tol1e-3",
             "I1e-3_h6e-4_tol1e-2"]
TOL_REFERENCE = "I1e-3_h6e-4_tol2.5e-5_cap3e4"


def label(v):
    parts = v.split("_")
    text = f"I {parts[0][1:]}, h {parts[1][1:]}"
    extra = {"seed2": ", another sample (Seed 2)", "4pc": ", to 4 % strain", "cap3e4": ", Maximum sweeps 30000"}
    for p in parts[2:]:
        if p.startswith("tol"):
            t = float(p[3:])
            text += f", tolerance {p[3:]} / {10 * t:g}"
        else:
            text += extra[p]
    if v == TOL_REFERENCE:
        text += " (reference)"
    if v == "I1e-3_h6e-4_tol1e-4":
        text += " (the study)"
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


def solve_cells(s):
    """Sweeps per shear step and steps at the sweep cap (summaries before 2026-12-22 have neither)."""
    c = s.get("shear_contact_solve")
    if c is None:
        return "-", "-"
    return f"{c['sweeps_per_step']:.0f}", f"{c['steps_at_sweep_cap']} of {c['steps']}"


def main(root, frictions):
    for title, order, reference in (("Time step and inertial number", ORDER, REFERENCE),
                                    ("Contact solver tolerance, one isotropic state", TOL_ORDER, TOL_REFERENCE)):
        for mu in frictions:
            table(root, mu, title, order, reference)
    return 0


def table(root, mu, title, order, reference):
    runs = {v: load(root, v, mu) for v in order}
    if not any(runs.values()):
        return
    ref = runs[reference]
    print(f"\n{title}, mu = {mu}\n")
    print("| settings | steps | sweeps per shear step | shear steps at the cap | wall time, s | I max "
          "| peak phi, deg (difference) | residual phi, deg (difference) | dilatancy psi at peak, deg (difference) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for v in order:
        s = runs[v]
        if s is None:
            continue

        def cell(value, ref_value):
            if ref is None or v == reference:
                return f"{value:.2f}"
            return f"{value:.2f} ({value - ref_value:+.2f})"
        peak, res = s["peak"], s["residual"]
        r = ref or s
        sweeps, capped = solve_cells(s)
        print(f"| {label(v)} | {s['steps']} | {sweeps} | {capped} | {s['wall_time']['total']:.0f} "
              f"| {s['inertial_number_max']:.1e} "
              f"| {cell(peak['phi_deg'], r['peak']['phi_deg'])} | {cell(res['phi_deg'], r['residual']['phi_deg'])} "
              f"| {cell(peak['psi_deg'], r['peak']['psi_deg'])} |")


if __name__ == "__main__":
    if len(sys.argv) < 3:
        print(__doc__)
        sys.exit(2)
    sys.exit(main(sys.argv[1], sys.argv[2:]))
