#!/usr/bin/python3
"""PNG plots of a dynamics run: energies and momenta against time, read from
RUN_DIR/timeseries.csv.

usage: /usr/bin/python3 scripts/plot_dynamics.py RUN_DIR   ->  RUN_DIR/energy.png, RUN_DIR/momentum.png
"""
import os

from plot_common import cli, plt, read_columns, save


def main(run):
    col = read_columns(os.path.join(run, "timeseries.csv"))
    if col is None:
        return 0
    t = col["time"]
    fig, ax = plt.subplots(figsize=(5.5, 3.8))
    for key, label in (("kinetic_energy", "kinetic"), ("elastic_energy", "elastic"),
                       ("potential_energy", "gravity"), ("total_energy", "total")):
        ax.plot(t, col[key], label=label)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("energy [J/m]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, os.path.join(run, "energy.png"))
    fig, ax = plt.subplots(figsize=(5.5, 3.8))
    for key, label in (("momentum_x", "$p_x$ [kg m/s per m]"), ("momentum_y", "$p_y$ [kg m/s per m]"),
                       ("angular_momentum", "$L_z$ [kg m$^2$/s per m]")):
        ax.plot(t, col[key], label=label)
    ax.set_xlabel("t [s]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, os.path.join(run, "momentum.png"))
    return 0


if __name__ == "__main__":
    cli(main, __doc__)
