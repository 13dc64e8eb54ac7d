#!/usr/bin/python3
"""PNG plot of a single-grain calibration run: P_p/E against phi_p with the Eq. 5 fit
(Cantor et al. 2020), read from RUN_DIR/calibration.csv and RUN_DIR/summary.json.

usage: /usr/bin/python3 scripts/plot_calibration.py RUN_DIR   ->  RUN_DIR/calibration.png
"""
import csv
import json
import math
import os

import numpy as np
from plot_common import cli, plt, save


def main(run):
    with open(os.path.join(run, "calibration.csv")) as f:
        rows = list(csv.DictReader(f))
    with open(os.path.join(run, "summary.json")) as f:
        summary = json.load(f)
    fit = summary["eq5_fit"]
    phi = [float(r["phi_p"]) for r in rows]
    P = [float(r["P_p_over_E"]) for r in rows]
    phi0 = math.pi / 4
    fig, ax = plt.subplots(figsize=(5, 3.8))
    ax.plot(phi, P, "o", label="simulation")
    if fit["b"] > 0:
        x = np.linspace(phi0, min(fit["phi_p_max"] - 1e-4, max(phi) + 0.005), 200)
        y = -fit["b"] * np.log((fit["phi_p_max"] - x) / (fit["phi_p_max"] - phi0))
        ax.plot(x, y, "k--", label="Eq. 5: b = %.3f, $\\phi_{p,max}$ = %.4f, $R^2$ = %.4f"
                % (fit["b"], fit["phi_p_max"], fit["r2"]))
    ax.set_xlabel(r"$\phi_p$")
    ax.set_ylabel("$P_p/E$")
    ax.set_title("single grain, %s" % summary["mesh"])
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, os.path.join(run, "calibration.png"))
    return 0


if __name__ == "__main__":
    cli(main, __doc__)
