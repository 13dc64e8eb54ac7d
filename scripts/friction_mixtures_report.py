#!/usr/bin/python3
"""Regenerates docs/friction_mixtures.md and docs/friction_mixtures/*.png: seed 003 (binary friction
mixtures) in softgrains, from the runs of scripts/run_friction_mixtures.sh, beside the paper's
P0, P1 (Eq. 3) and its effective friction laws (Eq. 5, 6).

usage: /usr/bin/python3 scripts/friction_mixtures_report.py [--docs DIR] DATA

DATA holds box_mu<mu>/, pour_mu<mu>/, box_x<x>_<muA>_<muB>/, pour_x<x>_<muA>_<muB>/,
pour_a<alpha>_x<x>_<muA>_<muB>/, box_rate<r>_mu<mu>/ and box_spc<n>_mu<mu>_seed<s>/ (summary.json,
profile.csv)."""
import json
import math
import os
import re
import sys

import numpy as np
from scipy.optimize import curve_fit

from plot_common import report_main, sources_line, fmt, plt, save, write_text

HERE = os.path.dirname(os.path.abspath(__file__))
P0_PAPER, P1_PAPER = 0.924, -2.984  # seed 003, Eq. 3 (compression protocol)
K = 0.99                            # seed 003: phi_bar = (phi - k phi_min) / (phi_max - k phi_min)
PROTOCOLS = {"box": "box compression", "pour": "pouring"}


def runs(data):
    """{name: summary} of the complete runs."""
    out = {}
    if not os.path.isdir(data):
        return out
    for name in sorted(os.listdir(data)):
        path = os.path.join(data, name, "summary.json")
        if os.path.isfile(path):
            with open(path) as f:
                s = json.load(f)
            if s.get("complete") and s.get("packing_fraction") is not None:
                out[name] = s
    return out


def scatter(R, key):
    """The standard deviation of phi over the seeds of one friction (seed 1: <key>_mu<mu>), the largest over
    the frictions with seeds: (std, seeds, frictions) or None."""
    out = None
    mus = sorted({m.group(1) for n in R if (m := re.fullmatch(key + r"_mu([0-9.]+)_seed[0-9]+", n))}, key=float)
    worst, counts = 0., []
    for mu in mus:
        v = [s["packing_fraction"] for n, s in R.items() if re.fullmatch(key + r"_mu" + re.escape(mu) + r"(_seed[0-9]+)?", n)]
        if len(v) >= 2:
            worst = max(worst, float(np.std(v, ddof=1)))
            counts.append(len(v))
    if counts:
        out = (worst, min(counts), ", ".join(mus))
    return out


def exp_fit(mu, phibar):
    """P0, P1 of phi_bar = P0 exp(P1 mu) (least squares on phi_bar, as the paper's Fig. 3a)."""
    (p0, p1), _ = curve_fit(lambda m, a, b: a * np.exp(b * m), np.asarray(mu), np.asarray(phibar), p0=(1., -3.))
    return p0, p1


class Reference:
    """A protocol's single-friction curve: phi_min, phi_max, the fit; phi -> mu_e by the fit."""

    def __init__(self, mus, phis):
        self.mus, self.phis = np.asarray(mus), np.asarray(phis)
        self.lo, self.hi = float(self.phis.min()), float(self.phis.max())
        self.bar = (self.phis - K * self.lo) / (self.hi - K * self.lo)
        self.P0, self.P1 = exp_fit(self.mus, self.bar)
        pred = self.P0 * np.exp(self.P1 * self.mus)
        self.r2 = 1. - np.sum((self.bar - pred) ** 2) / np.sum((self.bar - self.bar.mean()) ** 2)

    def phibar(self, phi):
        return (phi - K * self.lo) / (self.hi - K * self.lo)

    def mu_e(self, phi):
        """The friction of the single-component packing as dense (Eq. 3 inverted); None above P0."""
        b = self.phibar(phi)
        return math.log(b / self.P0) / self.P1 if 0. < b < self.P0 else None


def eq6_exponent(x, alpha):
    """a of Eq. 6 (b = 1 - a): a : b = x d_A^3 : (1 - x) (d_B / d_bar)^3, d_A = 1, d_B = alpha, d_bar = x + (1 - x) alpha."""
    dbar = x + (1. - x) * alpha
    wb = (1. - x) * (alpha / dbar) ** 3
    return x / (x + wb)


def power_law(points):
    """log mu_e = c + a log mu_A + b log mu_B by least squares over points (mu_A, mu_B, mu_e): (a, b, c, r2)."""
    A = np.array([[1., math.log(a), math.log(b)] for a, b, _ in points])
    y = np.array([math.log(e) for _, _, e in points])
    coef, *_ = np.linalg.lstsq(A, y, rcond=None)
    r = y - A @ coef
    r2 = 1. - np.sum(r ** 2) / np.sum((y - y.mean()) ** 2) if len(y) > 1 else float("nan")
    return coef[1], coef[2], coef[0], r2


def constrained_exponent(points):
    """a of mu_e = mu_A^a mu_B^(1-a) by least squares in log mu_e (the paper's Eq. 4 with a + b = 1)."""
    u = np.array([math.log(a) - math.log(b) for a, b, _ in points])
    y = np.array([math.log(e) - math.log(b) for a, b, e in points])
    return float(u @ y / (u @ u)) if len(u) and u @ u > 0. else float("nan")


def r2_of(measured, predicted):
    m, p = np.asarray(measured), np.asarray(predicted)
    return 1. - np.sum((m - p) ** 2) / np.sum((m - m.mean()) ** 2) if len(m) > 1 else float("nan")


SUBSET = (0.01, 0.1, 0.3, 1.)  # the arithmetic rule's mu_A, mu_B (MUS_ARITH in scripts/run_friction_mixtures.sh)


def steps_per_contact(s):
    """The run's `DEM/Steps per contact time` (30, the default, when not set)."""
    for line in s.get("settings", []):
        k, _, v = line.partition(" = ")
        if k.strip() == "DEM/Steps per contact time":
            return float(v)
    return 30.


def mixtures(R, key, x, suffix=""):
    """[(mu_A, mu_B, summary)] of the equal-size mixtures <key>_x<x>_<muA>_<muB><suffix>, sorted."""
    pts = []
    for n, s in R.items():
        m = re.fullmatch(key + r"_x([0-9.]+)_([0-9.]+)_([0-9.]+)" + re.escape(suffix), n)
        if m and abs(float(m.group(1)) - x) < 1e-9:
            pts.append((float(m.group(2)), float(m.group(3)), s))
    return sorted(pts, key=lambda t: (t[0], t[1]))


def fit_mixtures(ref, x, pts):
    """The exponents of mu_e = c mu_A^a mu_B^b, a with a + b = 1, R^2 of Eq. 5 (phi_bar against
    P0 exp(P1 mu_e(Eq. 5))), the mixtures and those with a measured mu_e."""
    meas, pred, law = [], [], []
    for a, b, s in pts:
        phi = s["packing_fraction"]
        me = ref.mu_e(phi)
        meas.append(ref.phibar(phi))
        pred.append(ref.P0 * math.exp(ref.P1 * a ** x * b ** (1. - x)))
        if me is not None and me > 0.:
            law.append((a, b, me))
    A, B, _, _ = power_law(law) if len(law) >= 3 else (float("nan"),) * 4
    return A, B, constrained_exponent(law), r2_of(meas, pred), len(pts), len(law)


def report(data, docs):
    R = runs(data)
    scatters = {key: scatter(R, key) for key in PROTOCOLS}  # single runs' scatter: the one-friction and rate findings
    figs = os.path.join(docs, "friction_mixtures")
    os.makedirs(figs, exist_ok=True)
    L = []
    w = L.append
    w("# Friction mixtures: seed 003 in softgrains (3D spheres, Hertz-Mindlin)")
    w("")
    w("Generated by `scripts/friction_mixtures_report.py` from `data/friction_mixtures/` (the runs of")
    w("`scripts/run_friction_mixtures.sh`); do not edit by hand. The paper: packings of equal or bidisperse")
    w("spheres whose species A and B have their own friction, made by compression of a box in x and y")
    w("and by random pouring into a cylinder (LAMMPS, Hertz-Mindlin no-slip); the normalised packing")
    w("fraction phi_bar = (phi - 0.99 phi_min) / (phi_max - 0.99 phi_min) of one-friction packings is")
    w("P0 exp(P1 mu) (Eq. 3: P0 = 0.924, P1 = -2.984 for compression), and a mixture packs as the")
    w("one-friction packing of mu_e = mu_A^x mu_B^(1-x) (Eq. 5; Eq. 6 with size ratio alpha = d_B / d_A).")
    w("")
    w("Ours (cases/deposition/*.prm): d = 1 mm, rho = 2500 kg/m^3, E = 1e7 Pa, nu = 0.3, restitution 0.5,")
    w("walls with mu = 0.5; times in tau = sqrt(d/g). Smaller than the paper's: **box compression** of")
    spc = {PROTOCOLS[k]: sorted({steps_per_contact(s) for n, s in R.items() if re.fullmatch(k + r"_mu[0-9.]+", n)}) for k in PROTOCOLS}
    w("2000 spheres from 47 d to 10 d (their ratio 140/30; they had 140 d to 30 d and some 50 000")
    w("spheres) in a box 30 d high at 0.01 / tau (4 times their rate: the rate table below), 20 tau")
    w("of settling before; **pouring** of 1500 spheres into a cylinder of 12 d (theirs: 40 d, 20 000-")
    w("60 000 spheres) from a random gas of volume fraction 0.2. Time steps: t_c / n with n (`DEM/Steps per")
    w("contact time`) " + ", ".join(f"{'/'.join(f'{v:g}' for v in vals)} for {label}" for label, vals in spc.items() if vals) +
      " (the time-step table below). Both end when the translational")
    w("kinetic energy per sphere is below 1e-6 m g d; phi and Z are measured in the bulk, 2 d from the")
    w("floor and the cylinder, 2 d below the free surface (docs/outputs.md, `packing_region.h`).")
    w("")
    at_findings = len(L)
    findings = []
    refs = {}
    # ---- one friction
    w("## One friction: phi(mu) and Eq. 3")
    w("")
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    rows = {}
    for key, label in PROTOCOLS.items():
        # One point per friction: the mean over its seeds (<key>_mu<mu>, <key>_mu<mu>_seed<s>), so that the
        # ends phi_min, phi_max of phi_bar are not single runs' scatter.
        seeds = {}
        for n, s in R.items():
            if (m := re.fullmatch(key + r"_mu([0-9.]+)(_seed[0-9]+)?", n)):
                seeds.setdefault(float(m.group(1)), []).append(s)
        pts = sorted((mu, float(np.mean([s["packing_fraction"] for s in v])), float(np.mean([s["Z"] for s in v])), len(v))
                     for mu, v in seeds.items())
        if len(pts) < 3:
            continue
        ref = Reference([p[0] for p in pts], [p[1] for p in pts])
        refs[key] = ref
        for p, b in zip(pts, ref.bar):
            rows.setdefault(p[0], {})[key] = (p, b)
        mm = np.linspace(0., 1., 101)
        ax[0].plot([p[0] for p in pts], [p[1] for p in pts], "o-", label=label)
        dots, = ax[1].semilogy(ref.mus, ref.bar, "o", label=f"{label}: P0 {ref.P0:.3f}, P1 {ref.P1:.3f}")
        ax[1].semilogy(mm, ref.P0 * np.exp(ref.P1 * mm), "-", lw=0.8, color=dots.get_color())
    if refs:
        mm = np.linspace(0., 1., 101)
        ax[1].semilogy(mm, P0_PAPER * np.exp(P1_PAPER * mm), "k--", label="seed 003, Eq. 3")
        ax[0].set_xlabel("mu")
        ax[0].set_ylabel("bulk packing fraction phi")
        ax[1].set_xlabel("mu")
        ax[1].set_ylabel("phi_bar")
        for a in ax:
            a.legend(fontsize=8)
        save(fig, os.path.join(figs, "single.png"))
        w("phi and Z: means over the seeds run at that friction (runs).")
        w("")
        w("| mu | box: phi | Z | runs | phi_bar | pouring: phi | Z | runs | phi_bar | Eq. 3 (paper) |")
        w("|---|---|---|---|---|---|---|---|---|---|")
        for mu in sorted(rows):
            c = []
            for key in PROTOCOLS:
                if key in rows[mu]:
                    (_, phi, z, nr), b = rows[mu][key]
                    c += [f"{phi:.4f}", f"{z:.2f}", f"{nr}", f"{b:.3f}"]
                else:
                    c += ["", "", "", ""]
            w(f"| {mu:g} | " + " | ".join(c) + f" | {P0_PAPER * math.exp(P1_PAPER * mu):.3f} |")
        w("")
        for key, ref in refs.items():
            sc = scatters[key]
            findings.append(f"- One friction, {PROTOCOLS[key]}: phi falls from {ref.hi:.3f} to {ref.lo:.3f}; Eq. 3 fitted P0 = "
                            f"{ref.P0:.3f}, P1 = {ref.P1:.2f} (the paper's compression: 0.924, -2.98)." +
                            (f" Single runs scatter by up to {sc[0]:.4f} in phi (the largest standard deviation over {sc[1]} seeds, at mu = "
                             f"{sc[2]}): above mu = 0.5, where phi changes by less than that, a single run's phi_bar is mostly noise."
                             if sc else ""))
            w(f"- {PROTOCOLS[key]}: phi from {ref.hi:.4f} to {ref.lo:.4f}; Eq. 3 fitted: P0 = {ref.P0:.3f}, "
              f"P1 = {ref.P1:.3f} (R^2 = {ref.r2:.3f}); the paper: P0 = 0.924, P1 = -2.984 (compression).")
        w("")
        w("![phi(mu) and phi_bar(mu)](friction_mixtures/single.png)")
        w("")
    else:
        plt.close(fig)
        w("(no complete runs yet)")
        w("")

    # ---- binary, equal sizes
    w("## Mixtures of equal spheres: mu_e against Eq. 5")
    w("")
    w("mu_e: the friction whose one-friction packing (our Eq. 3 fit of the same protocol) is as dense;")
    w("Eq. 5: mu_A^x mu_B^(1-x); geometric mixing mu_AB = sqrt(mu_A mu_B). a, b: the exponents of")
    w("mu_e = c mu_A^a mu_B^b fitted over the mixtures of one x and protocol (the paper: a = x, b = 1 - x).")
    w("R^2: of phi_bar against P0 exp(P1 mu_e(Eq. 5)), as the paper's residual analysis. Pouring runs the")
    w("paper's grid in both protocols, mu_A, mu_B in 0.01, 0.1, 0.2, ..., 1 (110 mixtures per x; fitted also on")
    w("the subset 0.01, 0.1, 0.3, 1 of the arithmetic rule's runs).")
    w("")
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    summary, grids = [], []
    for i, (key, label) in enumerate(PROTOCOLS.items()):
        if key not in refs:
            continue
        ref = refs[key]
        for x in (0.5, 0.8):
            pts = mixtures(R, key, x)
            if not pts:
                continue
            full = len(pts) > 30
            w(f"### {label}, x = {x:g} ({len(pts)} mixtures)")
            w("")
            if full:
                grids.append((key, label, x, pts))
                w("The grid as a table of mu_e (measured): rows mu_A, columns mu_B; empty where the mixture packs")
                w("denser than the fit's P0 (no mu_e); Eq. 5 in the figure below.")
                w("")
                mus = sorted({a for a, _, _ in pts})
                w("| mu_A \\ mu_B | " + " | ".join(f"{b:g}" for b in mus) + " |")
                w("|---" * (len(mus) + 1) + "|")
                cell = {(a, b): ref.mu_e(s["packing_fraction"]) for a, b, s in pts}
                for a in mus:
                    w(f"| {a:g} | " + " | ".join("-" if a == b else fmt(cell.get((a, b)), ".3f") for b in mus) + " |")
            else:
                w("| mu_A | mu_B | phi | Z | phi_bar | mu_e (measured) | mu_e (Eq. 5) |")
                w("|---|---|---|---|---|---|---|")
                for a, b, s in pts:
                    phi = s["packing_fraction"]
                    w(f"| {a:g} | {b:g} | {phi:.4f} | {s['Z']:.2f} | {ref.phibar(phi):.3f} | {fmt(ref.mu_e(phi), '.3f')} | "
                      f"{a ** x * b ** (1. - x):.3f} |")
            fits = [("all", fit_mixtures(ref, x, pts))]
            if full:
                sub = [t for t in pts if t[0] in SUBSET and t[1] in SUBSET]
                fits.append(("the 4 x 4 subset", fit_mixtures(ref, x, sub)))
            ax[i].semilogy([a ** x * b ** (1 - x) for a, b, _ in pts], [ref.phibar(s["packing_fraction"]) for _, _, s in pts],
                           "o" if x == 0.5 else "s", ms=3 if full else 5, label=f"x = {x:g}")
            w("")
            for grid, (A, B, a1, r2, n, nl) in fits:
                summary.append((label, x, grid, A, B, a1, r2, n, nl))
                w(f"Fitted exponents ({grid}, {nl} with a mu_e) a = {fmt(A, '.2f')}, b = {fmt(B, '.2f')}; with a + b = 1: "
                  f"a = {fmt(a1, '.2f')} (paper: a = {x:g}, b = {1 - x:g}); R^2 of Eq. 5: {fmt(r2, '.3f')}.")
            w("")
        mm = np.linspace(0., 1., 101)
        ax[i].semilogy(mm, ref.P0 * np.exp(ref.P1 * mm), "k-", lw=0.8, label="one friction (fit)")
        ax[i].set_xlabel("mu_e = mu_A^x mu_B^(1-x) (Eq. 5)")
        ax[i].set_ylabel("phi_bar")
        ax[i].set_title(label)
        if ax[i].get_legend_handles_labels()[0]:
            ax[i].legend(fontsize=8)
    for label, x, grid, A, B, a1, r2, n, nl in summary:
        if grid == "all":
            findings.append(f"- Mixtures, {label}, x = {x:g}: mu_e = mu_A^a mu_B^(1-a) with a = {a1:.2f} (Eq. 5: {x:g}); "
                            f"R^2 of Eq. 5 {r2:.3f} over {n} mixtures.")
    if summary:
        save(fig, os.path.join(figs, "binary.png"))
        w("| protocol | x | grid | mixtures | a | b | a with a + b = 1 | R^2 of Eq. 5 |")
        w("|---|---|---|---|---|---|---|---|")
        for label, x, grid, A, B, a1, r2, n, nl in summary:
            w(f"| {label} | {x:g} | {grid} | {n} | {fmt(A, '.2f')} (paper {x:g}) | {fmt(B, '.2f')} (paper {1 - x:g}) | "
              f"{fmt(a1, '.2f')} (paper {x:g}) | {fmt(r2, '.3f')} |")
        w("")
        w("![phi_bar against Eq. 5](friction_mixtures/binary.png)")
        w("")
    else:
        plt.close(fig)
    if grids:
        # The paper's Fig. 4: mu_e against mu_A, one line per mu_B (log-log), Eq. 5 beside.
        fig, ax = plt.subplots(1, len(grids), figsize=(5 * len(grids), 4), squeeze=False)
        for j, (key, label, x, pts) in enumerate(grids):
            ref = refs[key]
            mus = sorted({b for _, b, _ in pts})
            cmap = plt.get_cmap("viridis")
            for k, b in enumerate(mus[::2]):
                line = sorted((a, ref.mu_e(s["packing_fraction"])) for a, bb, s in pts if bb == b)
                line = [(a, e) for a, e in line if e is not None and e > 0.]
                c = cmap(k / max(1, len(mus[::2]) - 1))
                ax[0][j].loglog([a for a, _ in line], [e for _, e in line], "o", color=c, ms=4, label=f"mu_B = {b:g}")
                aa = np.logspace(-2, 0, 50)
                ax[0][j].loglog(aa, aa ** x * b ** (1 - x), "-", color=c, lw=0.8)
            ax[0][j].set_xlabel("mu_A")
            ax[0][j].set_ylabel("mu_e (measured; lines: Eq. 5)")
            ax[0][j].set_title(f"{label}, x = {x:g}")
            ax[0][j].legend(fontsize=7)
        save(fig, os.path.join(figs, "grid.png"))
        w("mu_e against mu_A for every other mu_B (the paper's Fig. 4), the lines Eq. 5:")
        w("")
        w("![mu_e against mu_A](friction_mixtures/grid.png)")
        w("")

    # ---- arithmetic mixing (the paper's Fig. 5c, d)
    arith = []
    for key, label in PROTOCOLS.items():
        if key not in refs:
            continue
        ref = refs[key]
        for x in (0.5, 0.8):
            pa = mixtures(R, key, x, "_arith")
            if not pa:
                continue
            geo = {(a, b): s["packing_fraction"] for a, b, s in mixtures(R, key, x)}
            d = [s["packing_fraction"] - geo[(a, b)] for a, b, s in pa if (a, b) in geo]
            A, B, a1, r2, n, nl = fit_mixtures(ref, x, pa)
            arith.append((label, x, n, a1, r2, d))
    if arith:
        w("## Arithmetic mixing: mu_AB = (mu_A + mu_B) / 2")
        w("")
        w("The same mixtures (mu_A, mu_B in 0.01, 0.1, 0.3, 1) with the friction between an A and a B sphere the")
        w("arithmetic mean instead of the geometric one (the paper's Fig. 5c, d: \"nearly identical\"). phi")
        w("difference: arithmetic minus geometric, mixture by mixture.")
        w("")
        w("| protocol | x | mixtures | a with a + b = 1 | R^2 of Eq. 5 | phi difference: mean | largest |")
        w("|---|---|---|---|---|---|---|")
        for label, x, n, a1, r2, d in arith:
            w(f"| {label} | {x:g} | {n} | {fmt(a1, '.2f')} (paper {x:g}) | {fmt(r2, '.3f')} | "
              f"{fmt(float(np.mean(d)) if d else None, '+.4f')} | {fmt(max(d, key=abs) if d else None, '+.4f')} |")
        w("")
        means = [float(np.mean(d)) for *_, d in arith if d]
        geo_r2 = [r2 for label, x, grid, A, B, a1, r2, n, nl in summary if grid == "all" and n <= 30 or grid != "all"]
        if means:
            findings.append(f"- Arithmetic mixing (mu_AB = (mu_A + mu_B) / 2, at least the geometric mean): the mixtures pack looser, "
                            f"phi {min(means):+.4f} to {max(means):+.4f} on average per protocol and x; a is still near x ("
                            + ", ".join(f"{r[3]:.2f} at x = {r[1]:g} ({r[0]})" for r in arith) + f") but Eq. 5, which knows mu_A and mu_B only, fits them "
                            f"less well (R^2 {min(r[4] for r in arith):.2f}-{max(r[4] for r in arith):.2f}, the geometric rule's on the same "
                            f"grid {min(geo_r2):.2f}-{max(geo_r2):.2f}); the paper found the two rules nearly identical.")

    # ---- size ratios (pouring)
    w("## Size ratios (pouring): Eq. 6 against Eq. 5")
    w("")
    w("d_B = alpha d_A. For each alpha and x the reference is the exponential fit through the mixtures")
    w("with mu_A = mu_B (the paper's Fig. 6: one reference line per composition and size ratio); mu_e of")
    w("the others by that fit, against Eq. 6 (a : b = x : (1 - x)(alpha / d_bar)^3, d_bar = x + (1 - x) alpha, in")
    w("units of d_A; the printed Eq. 6 is garbled, this is its text's a : b with a + b = 1) and Eq. 5.")
    w("rms: of ln(mu_e measured / mu_e law) over the mixtures with mu_A != mu_B.")
    w("")
    size_rows = []
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    for j, al in enumerate((1.2, 1.4)):
        for x in (0.2, 0.5, 0.8):
            pts = []
            for n, s in R.items():
                m = re.fullmatch(r"pour_a([0-9.]+)_x([0-9.]+)_([0-9.]+)_([0-9.]+)", n)
                if m and abs(float(m.group(1)) - al) < 1e-9 and abs(float(m.group(2)) - x) < 1e-9:
                    pts.append((float(m.group(3)), float(m.group(4)), s["packing_fraction"]))
            diag = sorted((a, phi) for a, b, phi in pts if a == b)
            off = [(a, b, phi) for a, b, phi in pts if a != b]
            if len(diag) < 3 or not off:
                continue
            ref = Reference([a for a, _ in diag], [phi for _, phi in diag])
            ea = eq6_exponent(x, al)
            l6, l5, bars, e6s = [], [], [], []
            for a, b, phi in off:
                me = ref.mu_e(phi)
                e6, e5 = a ** ea * b ** (1. - ea), a ** x * b ** (1. - x)
                bars.append(ref.phibar(phi))
                e6s.append(e6)
                if me is not None and me > 0.:
                    l6.append(math.log(me / e6))
                    l5.append(math.log(me / e5))
            rms = lambda v: math.sqrt(sum(t * t for t in v) / len(v)) if v else float("nan")
            size_rows.append((al, x, ea, len(off), rms(l6), rms(l5), ref.hi, ref.lo))
            ax[j].semilogy(e6s, bars, "o", label=f"x = {x:g}")
        ax[j].set_title(f"alpha = {al:g} (pouring)")
        ax[j].set_xlabel("mu_e (Eq. 6)")
        ax[j].set_ylabel("phi_bar (own reference)")
        if ax[j].get_legend_handles_labels()[0]:
            ax[j].legend(fontsize=8)
    if size_rows:
        wins = sum(r6 < r5 for _, _, _, _, r6, r5, _, _ in size_rows)
        findings.append(f"- Size ratios 1.2, 1.4 (pouring): Eq. 6 predicts mu_e better than Eq. 5 in {wins} of "
                        f"{len(size_rows)} (alpha, x) cases (rms of ln mu_e {min(r[4] for r in size_rows):.2f}-"
                        f"{max(r[4] for r in size_rows):.2f} against {min(r[5] for r in size_rows):.2f}-"
                        f"{max(r[5] for r in size_rows):.2f}); each reference line has three points only.")
        save(fig, os.path.join(figs, "sizes.png"))
        w("| alpha | x | Eq. 6 exponent a | mixtures | rms ln(mu_e / Eq. 6) | rms ln(mu_e / Eq. 5) | phi at mu = 0.01 | at mu = 1 |")
        w("|---|---|---|---|---|---|---|---|")
        for al, x, ea, n, r6, r5, hi, lo in size_rows:
            w(f"| {al:g} | {x:g} | {ea:.3f} | {n} | {r6:.3f} | {r5:.3f} | {hi:.4f} | {lo:.4f} |")
        w("")
        w("![phi_bar against Eq. 6](friction_mixtures/sizes.png)")
        w("")
    else:
        plt.close(fig)

    # ---- time step (accuracy against cost): box_spc<n>_mu<mu>_seed<s> against the study's run of that seed
    pairs = []
    for n, s in R.items():
        m = re.fullmatch(r"box_spc([0-9.]+)_mu([0-9.]+)_seed([0-9]+)", n)
        if m:
            mu, sd = m.group(2), int(m.group(3))
            run = R.get(f"box_mu{mu}" if sd == 1 else f"box_mu{mu}_seed{sd}")
            if run is not None and steps_per_contact(run) != float(m.group(1)):
                pairs.append((float(mu), sd, s, run))
    if pairs:
        w("## Time step: accuracy against cost")
        w("")
        w("Box compression at 0.01 / tau, the study's time step against a finer one on the same seeds (the same")
        w("random gas: the difference is the time step's and the chaos of a packing's history). Wall times:")
        w("single runs, two at a time on the two cores of the machine in summary.json.")
        w("")
        w("| mu | seed | steps per contact time: reference | phi | Z | wall time [s] | study | phi | Z | wall time [s] | phi difference |")
        w("|---|---|---|---|---|---|---|---|---|---|---|")
        d, cost = [], []
        for mu, sd, ref_run, run in sorted(pairs, key=lambda t: (t[0], t[1])):
            dphi = run["packing_fraction"] - ref_run["packing_fraction"]
            d.append(dphi)
            cost.append(ref_run["wall_time"]["total"] / run["wall_time"]["total"])
            w(f"| {mu:g} | {sd} | {steps_per_contact(ref_run):g} | {ref_run['packing_fraction']:.4f} | {ref_run['Z']:.2f} | "
              f"{ref_run['wall_time']['total']:.0f} | {steps_per_contact(run):g} | {run['packing_fraction']:.4f} | {run['Z']:.2f} | "
              f"{run['wall_time']['total']:.0f} | {dphi:+.4f} |")
        w("")
        spread = float(np.std(d, ddof=1)) if len(d) > 1 else float("nan")
        mean, se = float(np.mean(d)), spread / math.sqrt(len(d))

        def pooled(which):
            """The seeds' standard deviation of phi at one time step, pooled over the frictions."""
            by_mu = {}
            for mu, _, ref_run, run in pairs:
                by_mu.setdefault(mu, []).append((ref_run, run)[which]["packing_fraction"])
            v = [float(np.var(p, ddof=1)) for p in by_mu.values() if len(p) > 1]
            return math.sqrt(sum(v) / len(v)) if v else float("nan")
        seeds_ref, seeds_study = pooled(0), pooled(1)
        w(f"Mean phi difference {mean:+.4f} (standard error {fmt(se, '.4f')}, {len(d)} pairs), largest {max(d, key=abs):+.4f}; "
          f"standard deviation of the differences {fmt(spread, '.4f')}, against sqrt(2) times the seeds' scatter "
          f"{fmt(math.sqrt(2.) * seeds_ref, '.4f')} (reference) and {fmt(math.sqrt(2.) * seeds_study, '.4f')} (study; pooled "
          f"over the frictions): a pair differs as much as two seeds do, the time step changes the trajectory and "
          f"no bias is resolved at this number of pairs (|mean| below {fmt(abs(mean) + 2. * se, '.4f')} at two "
          f"standard errors). The study's step is {min(cost):.1f}-{max(cost):.1f} times cheaper.")
        w("")
        findings.append(f"- Time step: box compression at {steps_per_contact(pairs[0][3]):g} steps per contact time instead of "
                        f"{steps_per_contact(pairs[0][2]):g} changes phi by {mean:+.4f} on average (standard error {fmt(se, '.4f')}, "
                        f"{len(d)} seeds and frictions; largest {max(d, key=abs):+.4f}, as far apart as two seeds) and costs "
                        f"{np.median(cost):.1f} times less.")

    # ---- rate (accuracy against cost)
    w("## Compression rate: accuracy against cost")
    w("")
    rate_rows = []
    for n, s in R.items():
        m = re.fullmatch(r"box_rate([0-9.]+)_mu([0-9.]+)", n)
        if m:
            rate_rows.append((float(m.group(2)), float(m.group(1)), s))
    for mu in {mu for mu, _, _ in rate_rows}:
        if f"box_mu{mu:g}" in R:
            rate_rows.append((mu, 0.01, R[f"box_mu{mu:g}"]))
    if rate_rows:
        w("Box compression, 2000 spheres; error against the paper's rate 0.0025 / tau. The steps are the exact")
        w("cost (the same per step at every rate); wall times are single runs beside another run (and at")
        w("times a build) on the two cores of the machine in summary.json.")
        w("")
        w("| mu | rate [1/tau] | phi | error | Z | steps | wall time [s] |")
        w("|---|---|---|---|---|---|---|")
        ref_phi = {mu: s["packing_fraction"] for mu, r, s in rate_rows if abs(r - 0.0025) < 1e-12}
        e01 = [abs(s["packing_fraction"] - ref_phi[mu]) for mu, r, s in rate_rows if abs(r - 0.01) < 1e-12 and mu in ref_phi]
        st = {(mu, r): s["steps"] for mu, r, s in rate_rows}
        ratio = [st[(mu, 0.0025)] / st[(mu, 0.01)] for mu in ref_phi if (mu, 0.01) in st]
        if e01 and ratio:
            sc = scatters["box"]
            signed = {mu: s["packing_fraction"] - ref_phi[mu] for mu, r, s in rate_rows if abs(r - 0.01) < 1e-12 and mu in ref_phi}
            if sc and max(e01) > 2. * sc[0]:
                verdict = (f"more than twice the largest scatter of seeds ({sc[0]:.4f}): the fitted P1 and mu_e are those of "
                           "this rate")
            elif sc:
                verdict = (f"within twice the largest scatter of seeds ({sc[0]:.4f}): single runs at the two rates are not "
                           "told apart")
            else:
                verdict = "(no seeds to compare with)"
            findings.append(f"- Rate: the study compresses at 0.01 / tau, 4 times the paper's rate, for {min(ratio):.1f}-"
                            f"{max(ratio):.1f} times fewer steps; its phi is "
                            + ", ".join(f"{signed[mu]:+.4f} at mu = {mu:g}" for mu in sorted(signed))
                            + f" off the paper's rate (single runs), {verdict}.")
        for mu, r, s in sorted(rate_rows):
            err = s["packing_fraction"] - ref_phi[mu] if mu in ref_phi else None
            w(f"| {mu:g} | {r:g} | {s['packing_fraction']:.4f} | {fmt(err, '+.4f')} | {s['Z']:.2f} | {s['steps']} | "
              f"{s['wall_time']['total']:.0f} |")
        w("")
    if findings:
        L[at_findings:at_findings] = ["## What the runs show", ""] + findings + [""]
    w(sources_line(R.values()))
    path = os.path.join(docs, "friction_mixtures.md")
    write_text(path, "\n".join(L) + "\n")
    print(f"friction_mixtures_report: {path} ({len(R)} runs)")
    return 0


if __name__ == "__main__":
    sys.exit(report_main(report, __doc__, HERE))
