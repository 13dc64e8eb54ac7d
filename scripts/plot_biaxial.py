#!/usr/bin/python3
"""PNG plot of a biaxial run: the mobilised friction sin(phi) = q/p and the volumetric strain
against the axial strain, read from RUN_DIR/biaxial.csv.

usage: /usr/bin/python3 scripts/plot_biaxial.py RUN_DIR   ->  RUN_DIR/biaxial.png
"""
import os

from plot_common import cli, plt, read_columns, save


def main(run):
    col = read_columns(os.path.join(run, "biaxial.csv"))
    if col is None:
        return 0
    fig, (a, b) = plt.subplots(2, 1, figsize=(5, 6), sharex=True)
    a.plot(col["eps_a"], col["sin_phi"], "o-", ms=3)
    a.set_ylabel(r"$\sin\varphi = (\sigma_1 - \sigma_2)/(\sigma_1 + \sigma_2)$")
    a.grid(True, alpha=0.3)
    b.plot(col["eps_a"], col["eps_v"], "o-", ms=3)
    b.set_xlabel(r"axial strain $\varepsilon_a$")
    b.set_ylabel(r"volumetric strain $\varepsilon_v$ (compression > 0)")
    b.grid(True, alpha=0.3)
    save(fig, os.path.join(run, "biaxial.png"))
    return 0


if __name__ == "__main__":
    cli(main, __doc__)
