#!/usr/bin/python3
"""PNG plots of a compaction run folder: phi(P/E) and Z(phi).

usage: /usr/bin/python3 scripts/plot_compaction.py RUN_DIR
Reads RUN_DIR/compaction.csv (one row per stable state) and writes RUN_DIR/phi_P.png and
RUN_DIR/Z_phi.png (written under a temporary name, then renamed).
"""
import csv
import os

from plot_common import cli, plt, save


def main(run):
    with open(os.path.join(run, "compaction.csv")) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        print("no stable state in", run)
        return 1
    # An empty field is a value undefined for that state (e.g. no bulk window in a small box).
    col = lambda k: [float(r[k]) if r[k] != "" else float("nan") for r in rows]
    P, phi, phib = col("P_over_E"), col("phi"), col("phi_bulk")
    Z, Zs, Zsb = col("Z"), col("Z_star"), col("Z_star_bulk")
    title = os.path.basename(os.path.normpath(run))

    fig, ax = plt.subplots(figsize=(5, 3.8))
    ax.semilogx(P, phi, "o-", label=r"$\phi$ (whole box)")
    ax.semilogx(P, phib, "s--", label=r"$\phi$ (bulk window)")
    ax.set_xlabel("$P/E$")
    ax.set_ylabel(r"$\phi$")
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    save(fig, os.path.join(run, "phi_P.png"))

    fig, ax = plt.subplots(figsize=(5, 3.8))
    ax.plot(phi, Z, "o-", label="$Z$")
    ax.plot(phi, Zs, "s-", label="$Z^*$ (no rattlers)")
    ax.plot(phib, Zsb, "^--", label="$Z^*$ bulk vs bulk $\\phi$")
    ax.set_xlabel(r"$\phi$")
    ax.set_ylabel("coordination")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend()
    save(fig, os.path.join(run, "Z_phi.png"))
    return 0


if __name__ == "__main__":
    cli(main, __doc__)
