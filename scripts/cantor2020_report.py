#!/usr/bin/python3
"""Regenerates docs/NAME.md and docs/NAME/*.png from Cantor 2020 study run folders (compaction runs
with 'Voronoi cells' on and 'Single-grain b' set), next to the paper's values.
Usage: /usr/bin/python3 scripts/cantor2020_report.py [--name NAME] [--single-grain CALIBRATION_DIR] [--snapshots RUN]
       [--docs DIR] RUN_DIR [RUN_DIR ...]
(--docs: write DIR/NAME.md and DIR/NAME/ instead of docs/; --snapshots: a run folder with its
snapshots/, the frictionless one, for Fig. 1; the run folders in data/ carry no snapshots, so a
regeneration without it keeps the Fig. 1 drawn before, if there is one)
NAME defaults to cantor2020 (the full study); scripts/run_cantor2020.sh uses cantor2020_reduced and
cantor2020_mid for the smaller studies. A run folder needs summary.json and compaction.csv only (the
copies the sweep keeps in data/cantor2020/ are enough). The calibration run of the study's mesh
template gives Fig. 5: scripts/run_cantor2020.sh makes it."""
import csv
import json
import os
import sys

import numpy as np

from compare_runs import settings
from plot_common import plt, save

HERE = os.path.dirname(os.path.abspath(__file__))
DOCS = os.path.join(HERE, "..", "docs")
# ../shared/reference/README.md (Cantor et al. 2020)
PAPER = {"k": 5.1, "alpha": 0.5, "phi_max": {0.0: 0.998, 0.8: 0.968}}
TOL = {"k": 0.25, "alpha": 0.25, "eq7": 0.20}  # issue #4's acceptance bounds


def load(run):
    with open(os.path.join(run, "summary.json")) as f:
        summary = json.load(f)
    with open(os.path.join(run, "compaction.csv")) as f:
        rows = list(csv.DictReader(f))
    mu = summary.get("grain_friction")
    if mu is None:  # older summaries: from the folder name ..._mu0.4
        mu = float(run.rstrip("/").rsplit("_mu", 1)[-1]) if "_mu" in run else float("nan")
    col = lambda name: np.array([float(r[name]) for r in rows])
    # provenance.txt has one line per start or resume of the run (run_cantor2020.sh); None when absent.
    starts = None
    if os.path.exists(os.path.join(run, "provenance.txt")):
        with open(os.path.join(run, "provenance.txt")) as f:
            starts = sum(1 for line in f if line.strip())
    return {"run": run, "mu": mu, "summary": summary, "starts": starts, "P": col("P_over_E"), "phi": col("phi"),
            "Z": col("Z_star"), "K": col("K_over_E"), "eps_v": col("eps_v"), "eps_c": col("voronoi_strain_plain") if "voronoi_strain_plain" in rows[0] else col("voronoi_strain"),
            "vor_total": col("voronoi_total_over_box"), "P_sigma": col("P_sigma_over_P"), "stable": col("stable"),
            # <eps_c,l> unweighted and weighted by V_l,0 (runs of 2026-12-13 wrote the weighted one
            # as voronoi_strain and the unweighted one as voronoi_strain_plain)
            "eps_c_weighted": col("voronoi_strain_weighted") if "voronoi_strain_weighted" in rows[0] else
            col("voronoi_strain") if "voronoi_strain_plain" in rows[0] else col("voronoi_strain") * np.nan,
            # The grains' own volumetric strain -ln(S/S_0) (runs since 2026-12-15; 0 for incompressible grains)
            "solid": col("solid_strain") if "solid_strain" in rows[0] else np.full(len(rows), np.nan),
            "mean_l": col("mean_l")}


def load_single(run):
    with open(os.path.join(run, "summary.json")) as f:
        summary = json.load(f)
    with open(os.path.join(run, "calibration.csv")) as f:
        rows = list(csv.DictReader(f))
    col = lambda name: np.array([float(r[name]) for r in rows])
    return {"run": run, "summary": summary, "phi_p": col("phi_p"), "P_p": col("P_p_over_E")}


def eq5(phi_p, b, phi_p_max):
    return -b * np.log((phi_p_max - phi_p) / (phi_p_max - np.pi / 4))


def eq6(phi, b, z, phi_max):
    Z = z["Z0"] + z["k"] * np.clip(phi - z["phi0"], 0, None) ** z["alpha"]
    return -(b * phi / (2 * np.pi)) * Z * np.log((phi_max - phi) / (phi_max - z["phi0"]))


def eq7(phi, b, z, phi_max):
    Z = z["Z0"] + z["k"] * np.clip(phi - z["phi0"], 0, None) ** z["alpha"]
    return b * phi ** 2 * Z / (2 * np.pi * (phi_max - phi))


def difference_quotient_bias(d):
    """The measured K is a difference quotient, (P_k+1 - P_k-1) / (eps_k+1 - eps_k-1) (one-sided at
    the ends; compaction_driver.cc), over levels a factor 2 apart in P. Its own error, estimated on
    the run's fitted Eq. 6: the same quotient of Eq. 6 at the measured phi and eps_v, over Eq. 6's
    exact dP/d eps_v = phi dP/dphi. 1 where the spacing resolves the curve; far from 1 next to
    phi_max, where Eq. 6 and Eq. 7 diverge."""
    a = d["summary"]["analysis"]
    if a["eq6"]["phi_max"] <= 0:
        return np.full(len(d["phi"]), np.nan)
    b, z, pm = a["eq6"]["b"], a["z_phi"], a["eq6"]["phi_max"]
    phi, e = d["phi"], d["eps_v"]
    P6 = eq6(phi, b, z, pm)
    n, out = len(phi), np.full(len(phi), np.nan)
    for k in range(n):
        i, j = max(k - 1, 0), min(k + 1, n - 1)
        dphi = 1e-7 * (pm - phi[k])
        exact = phi[k] * (eq6(phi[k] + dphi, b, z, pm) - eq6(phi[k] - dphi, b, z, pm)) / (2 * dphi)
        if j > i and e[j] != e[i] and exact > 0 and phi[k] > z["phi0"]:
            out[k] = (P6[j] - P6[i]) / (e[j] - e[i]) / exact
    return out


def eq2(phi, Z, phi0, Z0):
    return (Z * phi / np.pi) * (1.25 - phi0 / (2 * phi)) - Z0 * phi / (4 * np.pi)


FIG1 = "fig1_snapshots.png"
FIG1_P = (5e-4, 0.5)  # the paper's Fig. 1 (a) and (b)


def fig1_choice(run):
    """(files, P/E by state, the states Fig. 1 draws, zoom) of a run folder: the stable states
    nearest P/E = 5e-4 and 0.5 (in log P) among its snapshots, and the zoom that shows about 150
    grains. None (with a message) when the run has no snapshots or h5py is missing."""
    import plot_snapshot
    try:
        import h5py  # noqa: F401
    except ImportError:
        print("cantor2020_report: Fig. 1 needs python3-h5py (scripts/setup.sh installs it), left out")
        return None
    files, rows = plot_snapshot.snapshot_files(run), plot_snapshot.state_rows(run)
    levels = [k for k in sorted(files) if k - 1 < len(rows)]
    if not levels:
        print("cantor2020_report: %s has no snapshots of its stable states, Fig. 1 left out" % run)
        return None
    P = {k: float(rows[k - 1]["P_over_E"]) for k in levels}
    chosen = []
    for target in FIG1_P:
        k = min(levels, key=lambda k: abs(np.log(P[k] / target)))
        if k not in chosen:
            chosen.append(k)
    with open(os.path.join(run, "summary.json")) as f:
        n = json.load(f).get("n_grains", 150)
    return files, P, chosen, min(1.0, np.sqrt(150.0 / max(n, 1)))


def fig1_snapshots(run, out_dir):
    """The paper's Fig. 1 from a run folder's snapshots (fig1_choice): about 150 grains around
    the box centre. Returns the caption's source note, or None."""
    import plot_snapshot
    choice = fig1_choice(run)
    if choice is None:
        return None
    files, P, chosen, zoom = choice
    with open(os.path.join(run, "summary.json")) as f:
        mu = json.load(f).get("grain_friction")
    fig, axes = plt.subplots(1, len(chosen), figsize=(6 * len(chosen), 5.5), squeeze=False)
    for ax, k, tag in zip(axes[0], chosen, "ab"):
        plot_snapshot.draw_state(fig, ax, files[k], zoom)
        ax.set_title("(%s) state %d%s" % (tag, k, plot_snapshot.state_label(run, k)), fontsize=10)
    fig.suptitle("Fig. 1: %s%s" % (os.path.basename(os.path.normpath(run)),
                                    "" if zoom >= 1 else ", central %.0f %% of the box" % (100 * zoom)))
    save(fig, os.path.join(out_dir, FIG1))
    off = any(abs(np.log(P[k] / t)) > np.log(2) for k, t in zip(chosen, FIG1_P)) or len(chosen) < 2
    return "drawn from the snapshots of `%s`%s (states %s%s)" % (
        os.path.relpath(run, os.path.join(HERE, "..")), "" if mu is None else ", mu = %g" % mu,
        ", ".join("%d at P/E = %.3g" % (k, P[k]) for k in chosen),
        "; the nearest of the snapshots the folder holds" if off else "")


def material_text(summary):
    """nu, Compaction/Mass scaling, Compaction/Kinetic energy tolerance and Deformable
    grains/Maximum mass boost as the summary records them (runs before 7176cd5 did not): the
    settings in which the study's cases have changed, so that curves run at different ones show
    it."""
    if "settings" not in summary:
        return "not recorded"
    own = settings(summary)
    return "%s, %s, %s, %s" % ("%g" % summary["poisson_ratio"] if "poisson_ratio" in summary else "-",
                               own.get("Compaction/Mass scaling", "off"),
                               own.get("Compaction/Kinetic energy tolerance", "0"),
                               own.get("Deformable grains/Maximum mass boost", "off"))


def main(args):
    global DOCS
    single, name, snapshots = None, "cantor2020", None
    while len(args) >= 2 and args[0] in ("--single-grain", "--name", "--docs", "--snapshots"):
        if args[0] == "--name":
            name = args[1]
        elif args[0] == "--snapshots":
            snapshots = args[1]
        elif args[0] == "--docs":  # another folder than docs/ (the test writes into the build folder)
            DOCS = args[1]
        else:
            single = load_single(args[1])
        args = args[2:]
    runs = args
    missing = [r for r in runs if not os.path.exists(os.path.join(r, "summary.json"))]
    for r in missing:
        print("cantor2020_report: %s has no summary.json (no stable state yet), left out" % r)
    data = sorted((load(r) for r in runs if r not in missing), key=lambda d: d["mu"])
    if not data:
        print("no runs given")
        return 1
    out_dir = os.path.join(DOCS, name)
    os.makedirs(out_dir, exist_ok=True)
    figs = []

    def figure(name, title, xlabel, ylabel, draw, legend_size=8, legend_loc="best"):
        """One report figure: draw(ax) plots the runs; labels, title and legend are set here."""
        fig, ax = plt.subplots(figsize=(6, 4.5))
        draw(ax)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.set_title(title)
        ax.legend(fontsize=legend_size, loc=legend_loc)
        figs.append((name, fig))

    def linear_inset(ax, draw):
        """The paper's insets: the same data on linear axes (lower right)."""
        ins = ax.inset_axes([0.56, 0.1, 0.4, 0.38])
        draw(ins)
        ins.tick_params(labelsize=6)
        return ins

    # Heckel's law, ln(1/(1 - phi)) = K P + B (Cantor 2020, introduction), fitted by least squares
    # to the frictionless curve as in the paper's Fig. 2 (the lowest friction run, if mu = 0 is
    # not there). The paper's three other models are named there without their equations.
    heckel_run = min(data, key=lambda d: d["mu"])
    heckel_K, heckel_B = np.polyfit(heckel_run["P"], -np.log(1 - heckel_run["phi"]), 1)

    def heckel(P):
        return 1 - np.exp(-(heckel_K * P + heckel_B))

    def phi_points(plot, log, d):
        """One run's phi(P) points (Fig. 2 and 6; smaller in the linear insets)."""
        plot(d["P"], d["phi"], "o", ms=4 if log else 2,
             label="mu = %g%s" % (d["mu"], "" if d["summary"].get("complete") else " (partial)"))

    def fig2(ax):
        def points(a, log):
            for d in data:
                phi_points(a.semilogx if log else a.plot, log, d)
            P = np.logspace(np.log10(min(d["P"].min() for d in data)), np.log10(max(d["P"].max() for d in data)), 200)
            (a.semilogx if log else a.plot)(P, heckel(P), "k--", lw=1,
                                            label="Heckel, fitted to mu = %g: K %.3g, B %.3f" % (heckel_run["mu"], heckel_K, heckel_B))
        points(ax, True)
        linear_inset(ax, lambda a: points(a, False))

    def fig6_eq6(ax):
        def curves(a, log):
            plot = a.semilogx if log else a.plot
            for d in data:
                e = d["summary"]["analysis"]["eq6"]
                phi_points(plot, log, d)
                if e["phi_max"] > 0 and d["summary"].get("complete"):
                    x = np.linspace(d["phi"][0], min(e["phi_max"] - 1e-4, d["phi"].max() + 0.01), 200)
                    plot(eq6(x, e["b"], d["summary"]["analysis"]["z_phi"], e["phi_max"]), x, "--",
                         color=a.lines[-1].get_color(), lw=1)
        curves(ax, True)
        linear_inset(ax, lambda a: curves(a, False))

    def fig3(ax):
        def draw(a, log):
            plot = a.loglog if log else a.plot
            for d in data:
                z = d["summary"]["analysis"]["z_phi"]
                x, y = d["phi"] - z["phi0"], d["Z"] - z["Z0"]
                m = (x > 0) & (y > 0)
                plot(x[m], y[m], "o", ms=2 if log else 4, label="mu = %g: k %.2f, alpha %.2f" % (d["mu"], z["k"], z["alpha"]))
                if z["points"] > 0:
                    xx = np.logspace(np.log10(x[m].min()), np.log10(x[m].max()), 50)
                    plot(xx, z["k"] * xx ** z["alpha"], "-", lw=0.8, color=a.lines[-1].get_color())
            xx = np.logspace(-3, np.log10(max(d["phi"].max() - d["summary"]["analysis"]["z_phi"]["phi0"] for d in data)), 50)
            plot(xx, PAPER["k"] * xx ** PAPER["alpha"], "k--", label="paper: k 5.1, alpha 0.5")
        # As the paper: linear axes, log-log in the inset.
        draw(ax, False)
        linear_inset(ax, lambda a: draw(a, True))

    def fig4(ax):
        # As the paper: measured K (open symbols), Eq. 3 (full symbols), Eq. 2 (dotted) and
        # Eq. 7 (dashed); the paper draws the lines for mu = 0 (and Eq. 7 for 0.8), here for every run.
        for d in data:
            a = d["summary"]["analysis"]
            z = a["z_phi"]
            ax.semilogy(d["phi"], d["K"], "o", mfc="none", label="mu = %g measured" % d["mu"])
            c = ax.lines[-1].get_color()
            K3 = np.array([st.get("K_eq3_over_E", 0.) for st in d["summary"]["states"]])
            m = K3 > 0
            if m.any():
                ax.semilogy(np.array([st["phi"] for st in d["summary"]["states"]])[m], K3[m], "o", ms=4, color=c)
            # The lines on a fine phi grid, with Z from the fitted Z-phi law (Eq. 2 takes the
            # measured Z in the tables).
            x = np.linspace(z["phi0"], d["phi"].max(), 200)
            if a["eq6"]["phi_max"] > 0:
                x = x[x < a["eq6"]["phi_max"] - 1e-4]
                ax.semilogy(x, eq7(x, a["eq6"]["b"], z, a["eq6"]["phi_max"]), "--", lw=1, color=c)
            Zfit = z["Z0"] + z["k"] * np.clip(x - z["phi0"], 0, None) ** z["alpha"]
            ax.semilogy(x, eq2(x, Zfit, z["phi0"], z["Z0"]), ":", lw=1, color=c)

    def fig6(ax):
        for d in data:
            ax.plot(d["eps_v"], d["eps_c"], "o", label="mu = %g" % d["mu"])
        m = max(d["eps_v"].max() for d in data)
        ax.plot([0, m], [0, m], "k--", label="<eps_c> = eps_v")

    def fig5(ax):
        f = single["summary"]["eq5_fit"]
        ax.plot(single["phi_p"], single["P_p"], "ks", label="one grain, %s (%d cells)" % (
            single["summary"]["mesh"], single["summary"]["cells"]))
        x = np.linspace(np.pi / 4, min(f["phi_p_max"] - 1e-4, single["phi_p"].max() + 0.005), 200)
        ax.plot(x, eq5(x, f["b"], f["phi_p_max"]), "k-",
                label="Eq. 5: b %.4f, phi_p,max %.4f (R^2 %.3f)" % (f["b"], f["phi_p_max"], f["r2"]))
        for d in data:
            ax.plot(d["phi"], d["P"], "o-", ms=3, lw=0.8, label="%d grains, mu = %g: phi(P)" % (
                d["summary"]["n_grains"], d["mu"]))
        ax.set_yscale("log")

    def fig5b(ax):
        for d in data:
            st = d["summary"]["states"]
            P = np.array([s["P_over_E"] for s in st])
            P4 = np.array([s.get("P_eq4_over_E", 0.) for s in st])
            m = P4 > 0
            ax.loglog(P[m], P4[m], "o", label="mu = %g" % d["mu"])
        lo = min(d["P"].min() for d in data)
        ax.loglog([lo, 1], [lo, 1], "k--", label="Eq. 4 = measured")

    figure("fig2_phi_P.png", "Fig. 2: packing fraction against pressure (inset: linear)", "P/E", "phi", fig2, 7, "upper left")
    figure("fig3_Z_phi.png", "Fig. 3: Z-phi law, Z* without rattlers (inset: log-log)", "phi - phi0", "Z - Z0", fig3, 7, "upper left")
    figure("fig4_K_phi.png", "Fig. 4: bulk modulus, measured (open), Eq. 3 (full),\nEq. 2 (dotted), Eq. 7 (dashed)",
           "phi", "K/E", fig4, 7)
    if single:
        figure("fig5_single_grain.png", "Fig. 5: one grain between four walls (points, Eq. 5) and the packings",
               "phi_p (one grain), phi (packings)", "P_p/E, P/E", fig5, 7)
    if any(s.get("P_eq4_over_E", 0) > 0 for d in data for s in d["summary"]["states"]):
        figure("fig5b_eq4.png", "Eq. 4: P ~ (Z phi / 2 pi) P_p at the same strain", "measured P/E",
               "Eq. 4 P/E", fig5b)
    figure("fig6_eq6.png", "Fig. 6: compaction curves and Eq. 6 (dashed; inset: linear)", "P/E", "phi", fig6_eq6, 7, "upper left")
    figure("voronoi_strain.png", "Mean Voronoi strain against the macroscopic strain", "eps_v = -ln(phi0/phi)",
           "mean Voronoi strain <eps_c,l>", fig6)

    for fig_name, fig in figs:
        save(fig, os.path.join(out_dir, fig_name))
    fig1 = fig1_snapshots(snapshots, out_dir) if snapshots else None
    if fig1 is None and os.path.exists(os.path.join(out_dir, FIG1)):
        fig1 = "drawn at an earlier regeneration (its panel titles name the run and the states)"

    sizes = sorted({d["summary"]["n_grains"] for d in data})
    lines = ["# Cantor et al. 2020 compaction study", "",
             "Generated by `scripts/cantor2020_report.py` from the run folders below; do not edit by hand. "
             "Grains per run: %s; grain frictions run: %s (the study has 0, 0.2, 0.4, 0.6, 0.8)."
             % (", ".join(str(n) for n in sizes), ", ".join("%g" % d["mu"] for d in data)),
             "Paper values: `../shared/reference/README.md` (Cantor et al. 2020).", "",
             "| mu | run | complete | states (stable) | phi range | Z0 | k (paper 5.1) | alpha (paper 0.5) | R^2 Z-phi | "
             "phi_max Eq. 6 (paper) | R^2 Eq. 6 | max abs(P_sigma/P - 1) | Voronoi sum / box - 1 | nu, mass scaling, KE tolerance, mass boost | wall time, s (starts) | machine (of the last start) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for d in data:
        s, a = d["summary"], d["summary"]["analysis"]
        z, e6 = a["z_phi"], a["eq6"]
        paper = PAPER["phi_max"].get(round(d["mu"], 3))
        # phi_max of a partial curve is an extrapolation from its low states: not shown.
        pm_text = ("%.4f%s" % (e6["phi_max"], " (%.3f)" % paper if paper else "")) if s.get("complete") else \
            "- (partial curve)"
        lines.append("| %g | `%s` | %s | %d (%d) | %.4f–%.4f | %.3f | %.2f | %.3f | %.3f | %s | %.3f | %.1e | %.1e | %s | %.0f%s | %s |" % (
            d["mu"], os.path.relpath(d["run"], os.path.join(HERE, "..")), "yes" if s.get("complete") else "**no** (running or stopped)",
            len(d["P"]), int(d["stable"].sum()),
            d["phi"].min(), d["phi"].max(), z["Z0"], z["k"], z["alpha"], z["r2"], pm_text,
            e6["r2"], np.abs(d["P_sigma"] - 1).max(),
            np.abs(d["vor_total"] - 1).max(), material_text(s), s["wall_time"]["total"],
            " (%d)" % d["starts"] if d["starts"] else "", s["machine"]))
    lines += ["", "Starts: the run's start and its resumes from a checkpoint (`provenance.txt`). A run of more than "
              "one start may have run on other hosts and beside other jobs in between, so its wall time is a record, "
              "not a timing; docs/performance.md has the timed runs.", "",
              "Each run's wall time split by stage (s): the rigid preparation (rigid steps to the first level), "
              "then in the deformable step loop FE (assembly, factorisation, condensation), contact "
              "detection, NLGS, and outside it analysis (observables, Voronoi cells) and output (CSV, JSON, "
              "snapshots). \"-\": not recorded (runs before 2026-12-16 record no preparation time; an uninterrupted "
              "one has it in its total, a resumed one did not count it).", "",
              "| mu | total | preparation | FE | detection | NLGS | analysis | output | steps |",
              "|---|---|---|---|---|---|---|---|---|"]
    for d in data:
        w = d["summary"]["wall_time"]
        opt = lambda key, fmt: fmt % w[key] if key in w else "-"
        lines.append("| %g | %.0f | %s | %s | %.0f | %.0f | %s | %s | %d |" % (
            d["mu"], w["total"], opt("preparation", "%.0f"), opt("fe", "%.0f"), w["detection"], w["nlgs"],
            opt("analysis", "%.1f"), opt("output", "%.1f"), d["summary"]["steps"]))

    # Acceptance against the paper (issue #4), on the complete runs only (a partial curve has no
    # top to fit phi_max on, and no K).
    done = [d for d in data if d["summary"].get("complete")]
    checks, info = [], []
    for d in done:
        z = d["summary"]["analysis"]["z_phi"]
        checks.append(("alpha within 25 %% of 0.5, mu = %g" % d["mu"], "%.3f" % z["alpha"],
                       abs(z["alpha"] / PAPER["alpha"] - 1) <= TOL["alpha"]))
        checks.append(("k within 25 %% of 5.1, mu = %g" % d["mu"], "%.2f" % z["k"], abs(z["k"] / PAPER["k"] - 1) <= TOL["k"]))
    pm = {round(d["mu"], 3): d["summary"]["analysis"]["eq6"]["phi_max"] for d in done}
    if 0.0 in pm:
        checks.append(("phi_max >= 0.99 at mu = 0", "%.4f" % pm[0.0], pm[0.0] >= 0.99))
    if 0.0 in pm and 0.8 in pm:
        checks.append(("phi_max(0.8) < phi_max(0)", "%.4f < %.4f" % (pm[0.8], pm[0.0]), pm[0.8] < pm[0.0]))
    for d in done:
        r = [st["K_eq7_over_E"] / st["K_over_E"] for st in d["summary"]["states"][1:]
             if st["K_over_E"] > 0 and st["K_eq7_over_E"] > 0]
        if r:
            inside = sum(abs(x - 1) <= TOL["eq7"] for x in r)
            checks.append(("Eq. 7 within 20 %% of the measured K, mu = %g" % d["mu"],
                           "%d of %d states; median ratio %.2f" % (inside, len(r), np.median(r)), inside == len(r)))
            # The same where the difference quotient resolves the curve (its bias on Eq. 6
            # within 10 %), as information: the check above stays the issue's.
            bias = difference_quotient_bias(d)
            r2 = [st["K_eq7_over_E"] / st["K_over_E"] for st, q in zip(d["summary"]["states"][1:], bias[1:])
                  if st["K_over_E"] > 0 and st["K_eq7_over_E"] > 0 and abs(q - 1) <= 0.10]
            if r2:
                inside2 = sum(abs(x - 1) <= TOL["eq7"] for x in r2)
                info.append("mu = %g: Eq. 7 within 20 %% of the measured K at %d of the %d states where the "
                            "difference quotient is within 10 %% on Eq. 6 (median ratio %.2f)." % (
                                d["mu"], inside2, len(r2), np.median(r2)))
    mus = [d["mu"] for d in done]
    if len(done) >= 3:
        for key, label in (("phi0", "phi0"), ("Z0", "Z0")):
            v = [d["summary"]["analysis"]["z_phi"][key] for d in done]
            checks.append(("%s falls with mu (paper's trend)" % label, ", ".join("%.3f" % x for x in v),
                           all(b <= a for a, b in zip(v, v[1:]))))
        v = [pm[round(m, 3)] for m in mus]
        checks.append(("phi_max falls with mu (paper's trend)", ", ".join("%.4f" % x for x in v),
                       all(b <= a for a, b in zip(v, v[1:]))))
    lines += ["", "## Acceptance against the paper", "",
              "Evaluated on the complete runs above (%s; the issue's bounds). A study smaller than the paper's "
              "1500 grains is a check of the machinery, not of the numbers." % (
                  "mu = " + ", ".join("%g" % d["mu"] for d in done) if done else "none yet"), "",
              "| check | measured | holds |", "|---|---|---|"]
    lines += ["| %s | %s | %s |" % (c, m, "yes" if ok else "**no**") for c, m, ok in checks]
    if info:
        lines += ["", "The measured K is a difference quotient over levels a factor 2 apart in P; on the fitted "
                  "Eq. 6 the same quotient is off its exact derivative by the factor in the last column of "
                  "the K table below (up to 10-20 % near the top, far more at the last state). Where it is "
                  "within 10 %:", ""] + ["- " + x for x in info]

    lines += ["", "## Figures", "",
              "As the paper's Fig. 2-6, with its insets (Fig. 2, 3, 6). Fig. 2: Heckel's law, ln(1/(1 - phi)) = K P/E + B, "
              "fitted as in the paper to the frictionless curve (to the lowest friction run: mu = %g); the paper also draws the models of Kim and Carroll, "
              "Nezamabadi et al. and Zhang et al., whose equations its text does not give. Fig. 4 draws Eq. 2 and "
              "Eq. 7 for every run (the paper: Eq. 2 for mu = 0, Eq. 7 for mu = 0 and 0.8). Fig. 5 shows the study's "
              "template with the packings; the paper compares mesh resolutions there (docs/validation.md has ours). "
              "Then Eq. 4 against the measured pressure, and the mean Voronoi strain against eps_v." % heckel_run["mu"], ""]
    if fig1:
        lines += ["Fig. 1: stable states nearest the paper's (P/E = 5e-4 and 0.5, frictionless sample), "
                  "the central part of the box, each cell shaded by its volumetric strain -ln J; %s." % fig1, "",
                  "![%s](%s/%s)" % (FIG1, name, FIG1), ""]
    for fig_name, _ in figs:
        lines.append("![%s](%s/%s)" % (fig_name, name, fig_name))
        lines.append("")

    lines += ["## Strains: Voronoi cells and branch lengths", "",
              "eps_v = -ln(phi0/phi); <eps_c,l> = mean of -ln(V_l/V_l,0) over the radical Voronoi cells of the "
              "grains (the paper's average), and the same weighted by V_l,0 (equal to eps_v to first order; it "
              "exceeds eps_v by half the variance of the cell strains). "
              "eps_v,l = -2 ln(<l>/<l>_0) from the mean branch length (the paper writes 2 ln(<l>/d); here "
              "relative to the first state, as eps_v is); the paper observes eps_v = 2 eps_v,l. "
              "eps_s = -ln(S/S_0), the grains' own volumetric strain (S the solid area): the cells tile the "
              "box, whose strain is eps_v + eps_s, so for grains that are not quite incompressible "
              "<eps_c,l> - eps_s is what follows eps_v (at nu = 0.499, eps_s reaches 3e-3 at P/E = 0.5).", "",
              "| mu | P/E | eps_v | eps_s | <eps_c,l> / eps_v | (<eps_c,l> - eps_s) / eps_v | V0-weighted / eps_v | eps_v / (2 eps_v,l) |",
              "|---|---|---|---|---|---|---|---|"]
    for d in data:
        l0 = d["mean_l"][0]
        for k in range(1, len(d["P"])):
            ev = d["eps_v"][k]
            evl = -2 * np.log(d["mean_l"][k] / l0) if d["mean_l"][k] > 0 and l0 > 0 else float("nan")
            es = d["solid"][k]
            lines.append("| %g | %.3g | %.4f | %s | %.4f | %s | %.4f | %s |" % (
                d["mu"], d["P"][k], ev, "not recorded" if np.isnan(es) else "%.1e" % es,
                d["eps_c"][k] / ev if ev else float("nan"),
                "-" if np.isnan(es) or not ev else "%.4f" % ((d["eps_c"][k] - es) / ev),
                d["eps_c_weighted"][k] / ev if ev else float("nan"), "%.3f" % (ev / (2 * evl)) if evl > 0 else "-"))

    lines += ["", "## Eq. 2, 3, 4 and 7 against the measured bulk modulus and pressure", "",
              "Eq. 3 and Eq. 4: the single grain at the same volumetric strain (b and phi_p,max of the "
              "calibration of the same template), times Z phi / (2 pi).", "",
              "| mu | phi | K/E measured | Eq. 7 | Eq. 7 / measured | Eq. 2 | Eq. 3 / measured | Eq. 4 P / P | "
              "difference quotient / dP/d eps_v, on Eq. 6 |",
              "|---|---|---|---|---|---|---|---|---|"]
    for d in data:
        bias = difference_quotient_bias(d)
        for st, q in zip(d["summary"]["states"], bias):
            if st["K_over_E"] > 0:
                K3, P4 = st.get("K_eq3_over_E", 0.), st.get("P_eq4_over_E", 0.)
                lines.append("| %g | %.4f | %.4g | %.4g | %s | %.4g | %s | %s | %s |" % (
                    d["mu"], st["phi"], st["K_over_E"], st["K_eq7_over_E"],
                    "%.3f" % (st["K_eq7_over_E"] / st["K_over_E"]) if st["K_eq7_over_E"] > 0 else "-",
                    st["K_eq2_over_E"], "%.3f" % (K3 / st["K_over_E"]) if K3 > 0 else "-",
                    "%.3f" % (P4 / st["P_over_E"]) if P4 > 0 else "-", "%.3f" % q if np.isfinite(q) else "-"))
    text = "\n".join(lines) + "\n"
    path = os.path.join(DOCS, name + ".md")
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)
    print("wrote", os.path.normpath(path), "and", len(figs), "figures in", os.path.normpath(out_dir))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
