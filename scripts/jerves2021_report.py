#!/usr/bin/python3
"""Regenerates docs/jerves2021.md and docs/jerves2021/*.png from the biaxial runs of the Jerves &
Galindo-Torres study (seed 004), next to the paper's numbers.

usage: /usr/bin/python3 scripts/jerves2021_report.py [--docs DIR] DATA_DIR
       /usr/bin/python3 scripts/jerves2021_report.py --reduce CONTACTS_CSV OUT_CSV
       /usr/bin/python3 scripts/jerves2021_report.py --variants CONTACTS_CSV SUMMARY_JSON OUT_JSON

DATA_DIR holds one folder per run, n<N>_mu<mu>/, with summary.json, biaxial.csv and
contacts_by_angle.csv (scripts/run_jerves2021.sh copies them there from results/). --reduce turns
a run's contacts_isotropic.csv (one row per inner contact) into contacts_by_angle.csv: per degree
of branch angle delta, the number of contacts, how many slide, and the mean, minimum and maximum of
sin(Phi_lim^alpha) (seed 004, Eq. 11). --variants evaluates Eq. 8/11/12 again from the contacts
(independently of the C++ of src/observables/peak_strength.cc, which it must reproduce to 1e-9, or
it exits 1) and under other readings of the paper (VARIANTS), into eq12_variants.json.

Error of the prediction, as the paper's: per friction |Phi_pred - Phi_peak| / Phi_peak (angles in
degrees) and |Phi_pred - Phi_peak| in degrees, averaged over the frictions of a sample size."""
import csv
import json
import math
import os
import re
import sys

import numpy as np

from plot_common import plt, read_columns, save, tolerances, write_text

HERE = os.path.dirname(os.path.abspath(__file__))
# ../shared/reference/README.md, seed 004: average error of Eq. 12 against the simulated peak.
PAPER_ERROR = {5752: (6.14, 1.1), 2876: (6.49, None), 1438: (5.80, None)}
PAPER_FRICTIONS = [0.01, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]


def reduce_contacts(src, dst):
    bins = {}
    with open(src) as f:
        for r in csv.DictReader(f):
            b = min(89, int(float(r["delta_deg"])))
            s = float(r["sin_phi_lim"])
            e = bins.setdefault(b, [0, 0, 0., 1., 0.])
            e[0] += 1
            e[1] += int(r["sliding"])
            e[2] += s
            e[3] = min(e[3], s)
            e[4] = max(e[4], s)
    with open(dst, "w") as f:
        f.write("delta_deg_from,contacts,sliding,mean_sin_phi_lim,min_sin_phi_lim,max_sin_phi_lim\n")
        for b in range(90):
            n, sl, tot, lo, hi = bins.get(b, [0, 0, 0., float("nan"), float("nan")])
            f.write(f"{b},{n},{sl},{tot / n if n else float('nan'):.6g},{lo:.6g},{hi:.6g}\n")


# Readings of Eq. 8-12 beside ours (docs/jerves2021.md, "Why Eq. 12 overshoots at high mu").
VARIANTS = {
    "as_read": "ours (docs/design.md)",
    "contact_mean": "plain mean over the contacts instead of the trapezoid rule in delta",
    "k1": "k = 1 (Rowe's regular packing at every contact)",
    "nc3": "rolling unless both discs have >= 3 inner contacts (ours: >= 2)",
    "no_rolling": "every inner contact slides (mu everywhere)",
    "mu0": "every inner contact rolls (mu = 0 everywhere)",
}


def sin_phi_lim(delta, k, mu):
    """Eq. 8 (load along y) clamped as Eq. 11; k = inf is the limit (1 - c) / (1 + c)."""
    c = np.cos(2. * delta) - mu * np.sin(2. * delta)
    with np.errstate(all="ignore"):
        s = np.where(np.isfinite(k), ((k - 1.) - (k + 1.) * c) / ((k + 1.) - (k - 1.) * c), (1. - c) / (1. + c))
    return np.clip(np.where(np.isfinite(s), s, 1.), 0., 1.)


def eq12(delta, s):
    """Eq. 12: the trapezoid rule over the contacts sorted by delta (the plain mean if one delta)."""
    o = np.argsort(delta, kind="stable")
    d, s = delta[o], s[o]
    span = d[-1] - d[0]
    return float(np.mean(s)) if span <= 1e-12 else float(np.sum((s[1:] + s[:-1]) * np.diff(d)) / (2. * span))


def eq12_variants(contacts_csv, summary_json, out_json):
    with open(summary_json) as f:
        s = json.load(f)
    mu = s["grain_friction"]
    with open(contacts_csv) as f:
        rows = list(csv.DictReader(f))
    a = np.array([int(r["a"]) for r in rows])
    b = np.array([int(r["b"]) for r in rows])
    d = np.array([float(r["delta"]) for r in rows])
    k = np.array([float(r["k"]) for r in rows])
    sliding = np.array([r["sliding"] == "1" for r in rows])
    count = np.bincount(np.concatenate([a, b]))
    nc3 = (count[a] >= 3) & (count[b] >= 3)
    ours = np.where(sliding, mu, 0.)
    v = {"as_read": eq12(d, sin_phi_lim(d, k, ours)),
         "contact_mean": float(np.mean(sin_phi_lim(d, k, ours))),
         "k1": eq12(d, sin_phi_lim(d, np.ones_like(k), ours)),
         "nc3": eq12(d, sin_phi_lim(d, k, np.where(nc3, mu, 0.))),
         "no_rolling": eq12(d, sin_phi_lim(d, k, np.full_like(d, mu))),
         "mu0": eq12(d, sin_phi_lim(d, k, np.zeros_like(d)))}
    ref = s["contact_network_prediction"]["mean_sin_phi_lim"]
    out = {"grain_friction": mu, "inner_contacts": len(rows), "rolling_nc3": int(np.sum(~nc3)),
           "mean_sin_phi_lim": v, "summary_mean_sin_phi_lim": ref}
    if abs(v["as_read"] - ref) > 1e-9:
        print(f"jerves2021_report: {contacts_csv}: Eq. 12 from the contacts gives {v['as_read']:.12g}, the run's summary "
              f"{ref:.12g}: the two implementations disagree", file=sys.stderr)
        return 1
    write_text(out_json, json.dumps(out, indent=1) + "\n")
    return 0


def deg(s):
    return math.degrees(math.asin(min(1., max(-1., s)))) if s is not None and math.isfinite(s) else float("nan")


def load(data):
    """({n: {mu: run}}, the same for the runs with fixed rotations: folders n<N>_mu<mu>_fixed)."""
    runs, fixed = {}, {}
    for name in sorted(os.listdir(data)):
        m = re.fullmatch(r"n(\d+)_mu([0-9.]+)(_fixed)?", name)
        path = os.path.join(data, name)
        if not m or not os.path.isfile(os.path.join(path, "summary.json")):
            continue
        with open(os.path.join(path, "summary.json")) as f:
            s = json.load(f)
        if not s.get("complete") and not (m.group(3) and s.get("not_valid")):
            continue
        n, mu = int(m.group(1)), float(m.group(2))
        r = {"n": n, "mu": mu, "summary": s, "rows": read_columns(os.path.join(path, "biaxial.csv")),
             "bins": read_columns(os.path.join(path, "contacts_by_angle.csv"))}
        r["locked"] = s.get("not_valid")
        r["peak"] = deg(s["peak"]["sin_phi"])
        r["pred"] = deg(s["contact_network_prediction"]["mean_sin_phi_lim"])
        r["residual"] = deg(s["residual"]["sin_phi"])
        variants = os.path.join(path, "eq12_variants.json")
        r["variants"] = json.load(open(variants)) if os.path.isfile(variants) else None
        (fixed if m.group(3) else runs).setdefault(n, {})[mu] = r
    return runs, fixed


def fig9(runs, fixed, out):
    fig, ax = plt.subplots(figsize=(6, 4.2))
    for n, by_mu in sorted(runs.items()):
        mus = sorted(by_mu)
        line = ax.plot(mus, [by_mu[m]["peak"] for m in mus], "o-", ms=4, label=f"{n} discs: peak (simulation)")[0]
        ax.plot(mus, [by_mu[m]["pred"] for m in mus], "s--", ms=4, color=line.get_color(),
                label=f"{n} discs: Eq. 12 (isotropic contact network)")
        ok = sorted(m for m, r in fixed.get(n, {}).items() if not r["locked"])
        if ok:
            ax.plot(ok, [fixed[n][m]["peak"] for m in ok], "^:", ms=5, color=line.get_color(),
                    label=f"{n} discs: peak, rotations fixed (others locked)")
    ax.set_xlabel(r"inter-particle friction $\mu$")
    ax.set_ylabel(r"peak friction angle $\Phi_{lim}$ [deg]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    save(fig, out)


def fig7(run, out):
    b = run["bins"]
    centre = np.array(b["delta_deg_from"]) + 0.5
    n = np.array(b["contacts"])
    deg_of = lambda v: np.degrees(np.arcsin(np.clip(np.array(v), 0., 1.)))
    fig, (a, h) = plt.subplots(2, 1, figsize=(6, 5.5), sharex=True, gridspec_kw={"height_ratios": [2, 1]})
    ok = n > 0
    a.fill_between(centre[ok], deg_of(b["min_sin_phi_lim"])[ok], deg_of(b["max_sin_phi_lim"])[ok], alpha=0.25,
                   label="min-max over the contacts of each degree")
    a.plot(centre[ok], deg_of(b["mean_sin_phi_lim"])[ok], "-", label=r"mean of $\sin\Phi^\alpha_{lim}$ per degree")
    a.axhline(run["pred"], color="C3", ls="--", label=f"Eq. 12: {run['pred']:.1f} deg")
    a.axhline(run["peak"], color="k", ls=":", label=f"simulated peak: {run['peak']:.1f} deg")
    a.set_ylabel(r"$\Phi^\alpha_{lim}$ [deg]")
    a.grid(True, alpha=0.3)
    a.legend(fontsize=7)
    h.bar(centre, n, width=1., color="0.6", label="inner contacts")
    h.bar(centre, n - np.array(b["sliding"]), width=1., color="C1", label="of them rolling")
    h.set_xlabel(r"branch angle $\delta^\alpha$ [deg] (folded into [0, 90])")
    h.set_ylabel("contacts")
    h.legend(fontsize=7)
    save(fig, out)


def curves(by_mu, out):
    fig, (a, b) = plt.subplots(2, 1, figsize=(6, 6.5), sharex=True)
    for mu in sorted(by_mu):
        r = by_mu[mu]["rows"]
        a.plot(r["eps_a"], r["sin_phi"], "-", lw=1, label=f"mu = {mu:g}")
        b.plot(r["eps_a"], r["eps_v"], "-", lw=1)
    a.set_ylabel(r"$\sin\varphi = (\sigma_1-\sigma_2)/(\sigma_1+\sigma_2)$")
    a.grid(True, alpha=0.3)
    a.legend(fontsize=6, ncol=3)
    b.set_xlabel(r"axial strain $\varepsilon_a$")
    b.set_ylabel(r"volumetric strain $\varepsilon_v$ (compression > 0)")
    b.grid(True, alpha=0.3)
    save(fig, out)


def variant_ranges(runs):
    """'name min to max' of Phi_pred(variant) - Phi_pred(ours) over every run with eq12_variants.json."""
    diffs = {k: [] for k in VARIANTS if k not in ("as_read", "mu0")}
    for by_mu in runs.values():
        for r in by_mu.values():
            v = r["variants"]
            if v:
                for k in diffs:
                    diffs[k].append(deg(v["mean_sin_phi_lim"][k]) - deg(v["mean_sin_phi_lim"]["as_read"]))
    return ", ".join(f"`{k}` {min(d):+.1f} to {max(d):+.1f}" for k, d in diffs.items() if d)


def locked_list(fixed):
    """' (N discs mu = ..: sigma1 = .. p0 at eps_a ..; ...)' for the locked runs, from their summaries."""
    out = []
    for n in sorted(fixed):
        for mu in sorted(fixed[n]):
            r = fixed[n][mu]
            if r["locked"]:
                m = re.search(r"axial strain ([0-9.e-]+): the mean stress reached sigma1 = ([0-9.e+]+) p0", r["locked"])
                out.append(f"{n} discs, mu = {mu:g}" + (f": sigma1 = {float(m.group(2)):.0f} p0 at eps_a {float(m.group(1)):.4f}"
                                                       if m else ""))
    return " (" + "; ".join(out) + ")" if out else " (none of the runs here)"


def both_sides(runs, fixed):
    """One sentence with the numbers of the largest friction that has free, fixed and Eq. 12 values."""
    for n in sorted(fixed):
        common = [mu for mu in fixed[n] if mu in runs.get(n, {}) and not fixed[n][mu]["locked"]]
        if common:
            mu = max(common)
            r, f = runs[n][mu], fixed[n][mu]
            return (f" At mu = {mu:g} ({n} discs): free {r['peak']:.1f} deg, fixed {f['peak']:.1f} deg, Eq. 12"
                    f" {r['pred']:.1f} deg.")
    return ""


def overshoot(runs, fixed, w):
    """The section on the readings of Eq. 8-12 and the runs with fixed rotations."""
    w("## Why Eq. 12 overshoots at high mu\n")
    w("Eq. 12 integrates sin Phi_lim^alpha over the branch angle with the trapezoid rule, and Phi_lim^alpha is a")
    w("function of delta^alpha, the box's L2/L1 and mu (Eq. 8/11, k^alpha = (L2/L1) |cot delta^alpha|). The contact")
    w("network enters only through which contacts roll (mu = 0 in Eq. 8) and the span of delta, which is 0-90 deg in")
    w("every run here. So the prediction is close to a fixed curve of mu whatever the packing, and no reading of the")
    w("paper's rules that we could find brings it down to the simulated peaks at mu >= 0.5. Each column is Eq. 12")
    w("evaluated again from the run's contacts (`--variants`, a second implementation that reproduces the C++")
    w("value to 1e-9 or the report is not written):\n")
    for key, text in VARIANTS.items():
        w(f"- `{key}`: {text}")
    w("")
    for n, by_mu in sorted(runs.items()):
        have = [mu for mu in sorted(by_mu) if by_mu[mu]["variants"]]
        if not have:
            continue
        fx = fixed.get(n, {})
        w(f"{n} discs, angles in degrees (rolling contacts of `nc3` in brackets):\n")
        w("| mu | simulated peak | peak, rotations fixed | " + " | ".join(f"`{k}`" for k in VARIANTS) + " |")
        w("|---|---|---|" + "---|" * len(VARIANTS))
        for mu in have:
            r, v = by_mu[mu], by_mu[mu]["variants"]
            cells = [f"{deg(v['mean_sin_phi_lim'][k]):.1f}" + (f" ({v['rolling_nc3']})" if k == "nc3" else "")
                     for k in VARIANTS]
            f = ("locked" if fx[mu]["locked"] else f"{fx[mu]['peak']:.1f}") if mu in fx else "-"
            w(f"| {mu:g} | {r['peak']:.1f} | {f} | " + " | ".join(cells) + " |")
        w("")
    w("- Change of each reading against ours, over all runs (deg): " + variant_ranges(runs) + ". None")
    w("  closes the gap at high mu: the fabric's weighting and the sliding/rolling rule are not where it comes")
    w("  from. Rolling everywhere (`mu0`) gives the geometric floor, the same for every mu.")
    w("- \"rotations fixed\": the same case with `Sample/Grain rotations = fixed` (the discs translate only, the")
    w("  no-rolling limit that Rowe's Eq. 2 assumes; the frictionless preparation does not depend on it, but the")
    w("  run is another realisation of it). Free discs yield by rolling, and their peak saturates; discs that")
    w("  cannot turn keep gaining strength with mu and end far above Eq. 12." + both_sides(runs, fixed))
    w("  So Eq. 12, as we read it, lies between the rolling and the non-rolling material, and matches neither at")
    w("  high mu; the paper's Krabbenhoft contact dynamics let discs turn, and the paper finds its error")
    w("  negligible there. Dense samples that cannot turn may also lock: the run then stops NOT VALID (exit")
    w("  code 3) with the rows written, and the table says \"locked\"" + locked_list(fixed) + ".\n")


def report(data, docs):
    runs, fixed = load(data)
    if not runs:
        print(f"jerves2021_report: no complete runs in {data}")
        return 1
    figs = os.path.join(docs, "jerves2021")
    os.makedirs(figs, exist_ok=True)
    fig9(runs, fixed, os.path.join(figs, "fig9_peak_friction.png"))
    largest = max(runs)
    if 0.5 in runs[largest]:
        fig7(runs[largest][0.5], os.path.join(figs, "fig7_phi_lim_vs_delta.png"))
    curves(runs[largest], os.path.join(figs, "stress_strain.png"))
    any_run = next(iter(runs[largest].values()))["summary"]
    L = []
    w = L.append
    w("# Jerves & Galindo-Torres: peak friction angle from the contact network (seed 004)\n")
    w("Generated by `scripts/jerves2021_report.py` from `data/jerves2021/` (runs of `scripts/run_jerves2021.sh`,")
    w("case `cases/jerves2021/biaxial.prm`); do not edit by hand.\n")
    w("## Current results\n")
    w("| discs | frictions run | time step; NLGS tolerance (isotropic / shear) | average error of Eq. 12 | average mismatch | error, mu < 0.5 | error, mu >= 0.5 | paper: error (mismatch) |")
    w("|---|---|---|---|---|---|---|---|")
    errors = {}
    for n, by_mu in sorted(runs.items()):
        e = [abs(r["pred"] - r["peak"]) / r["peak"] * 100. for r in by_mu.values()]
        d = [abs(r["pred"] - r["peak"]) for r in by_mu.values()]
        errors[n] = (np.mean(e), np.mean(d))
        pe, pd = PAPER_ERROR.get(n, (None, None))
        paper = "" if pe is None else f"{pe:.2f} %" + (f" ({pd:.1f} deg)" if pd else "")
        part = lambda keep: [abs(r["pred"] - r["peak"]) / r["peak"] * 100. for m, r in by_mu.items() if keep(m)]
        lo, hi = part(lambda m: m < 0.5), part(lambda m: m >= 0.5)
        cell = lambda e: f"{np.mean(e):.1f} % ({len(e)})" if e else "-"
        steps = ", ".join(f"{h:g}" for h in sorted({r["summary"]["time_step"] for r in by_mu.values()}))
        steps += "; " + ", ".join(sorted({tolerances(r["summary"]) for r in by_mu.values()}))
        w(f"| {n} | {len(by_mu)} of {len(PAPER_FRICTIONS)} | {steps} | {errors[n][0]:.1f} % | {errors[n][1]:.1f} deg | {cell(lo)} | "
          f"{cell(hi)} | {paper} |")
    w("")
    w("(n): the number of frictions in the average. The paper reports the error largest at small mu and")
    w("negligible for mu >= 0.5; the per-run table below shows where ours lies. Time step 6e-4 puts the peak")
    w("within 0.5 deg of converged runs; 1.2e-3 puts it 1.2-2.1 deg higher at I = 1e-3 (measured on 1438 discs,")
    w("docs/accuracy_vs_cost.md, \"Biaxial compression of the Jerves study\"): runs at 1.2e-3 are to be read so.")
    w("The NLGS tolerance (quadratic norm; the maximum norm is ten times it) 1e-3 moves the peak by -0.04 deg on")
    w("average over the twelve frictions at 1438 discs (mean |difference| 0.4 deg) against 1e-4, for a third of")
    w("the cost (docs/accuracy_vs_cost.md, \"... the contact solver's tolerance\"). The compaction and the hold at p0")
    w("after the friction is switched on are solved at 1e-4 (`Biaxial/Isotropic tolerance`): their stress balance")
    w("needs converged impulses (at 1e-3 the hold of 2876 discs at mu = 0.8 never passed it).\n")
    w("Error as the paper's: per friction |Phi_pred - Phi_peak| / Phi_peak with the angles in degrees, and the")
    w("mismatch |Phi_pred - Phi_peak|, averaged over the frictions run. Phi_peak is the highest sin(phi) of the")
    w("rows of `biaxial.csv` (the Love-Weber stress averaged over each output interval), Phi_pred the Eq. 12 mean")
    w("over the inner force-carrying contacts of the isotropic state before the shear (docs/design.md, \"Peak")
    w("strength from the contact network\", for our reading of Eq. 8-12).\n")
    w("![Fig. 9](jerves2021/fig9_peak_friction.png)\n")
    w("## Per run\n")
    w("| discs | mu | phi0 | Z*0 | peak sin phi | Phi_peak [deg] | at eps_a | Eq. 12 Phi_pred [deg] | error | "
      "residual [deg] | sin psi at peak | inner contacts (rolling) | max I | h | tol (isotropic / shear) | wall [s] |")
    w("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for n, by_mu in sorted(runs.items()):
        for mu in sorted(by_mu):
            r = by_mu[mu]
            s = r["summary"]
            c = s["contact_network_prediction"]
            err = abs(r["pred"] - r["peak"]) / r["peak"] * 100.
            psi = s["peak"]["sin_psi"]
            at_end = r["rows"] is not None and s["peak"]["eps_a"] >= max(r["rows"]["eps_a"]) - 1e-9
            w(f"| {n} | {mu:g} | {s['isotropic']['phi']:.4f} | {s['isotropic']['Z_star']:.2f} | "
              f"{s['peak']['sin_phi']:.3f} | {r['peak']:.1f} | {s['peak']['eps_a']:.4f}{' (end)' if at_end else ''} | {r['pred']:.1f} | {err:.0f} % | "
              f"{r['residual']:.1f} | {psi if psi is not None else float('nan'):.2f} | {c['inner_contacts']} ({c['rolling']}) | "
              f"{s['inertial_number_max']:.1e} | {s['time_step']:g} | {tolerances(s)} | {s['wall_time']['total']:.0f} |")
    w("")
    w("(end): the highest row is the run's last; the stress may still rise beyond 'Final axial strain'.\n")
    w("## The set-up\n")
    st = any_run["settings"]
    w(f"- Rigid discs, mean diameter 0.6, uniform diameters in [0.2, 1.0] (standard deviation 0.23 as the paper's;")
    w("  the paper does not give the distribution's shape), box aspect ratio set for about 49.8 x 44 at 5752 discs;")
    w(f"  walls with mu_w = 1e-6, confining pressure p0 = 100, density 1 (the paper gives none).")
    w("- Preparation: isotropic compaction frictionless to p0 (`Preparation friction = 0`: a dense packing, as the")
    w("  paper's \"dense (dilative)\" packings), then the grain friction is switched on and the sample held at p0")
    w("  until stable again; the contact network of that state gives Eq. 12.")
    w(f"- Shear: bottom wall fixed, top wall at an axial strain rate giving an inertial number I = 1e-3, side walls")
    w(f"  at p0; the time step of each run is in the tables, rows every 0.25 % of axial strain. The paper used the")
    w("  contact dynamics of Krabbenhoft et al. (k = 7.5e4, top wall velocity 7.5e-6, backward Euler); ours is")
    w("  Moreau-Jean NSCD with exact Signorini-Coulomb contacts (no stiffness).")
    sources = {}
    for by_mu in runs.values():
        for r in by_mu.values():
            sources[r["summary"].get("source", "?")] = sources.get(r["summary"].get("source", "?"), 0) + 1
    w(f"- Machine of the runs: {any_run.get('machine', '?')}; code: " +
      ", ".join(f"{k} ({v} runs)" for k, v in sorted(sources.items())) + " (summary.json `source` of each run).")
    w("- Wall times are single runs, two at a time on the machine's two cores (and sharing them with other work")
    w("  at times): a measure of the cost, not a benchmark.\n")
    w("## Fig. 7: local strength against the branch angle\n")
    if 0.5 in runs[largest]:
        w(f"{largest} discs, mu = 0.5. Phi_lim^alpha follows from delta^alpha, k^alpha = (L2 / L1) |cot delta^alpha| and mu")
        w("alone (Eq. 8/11), so for one packing it is a curve of delta: the band is that curve's change within one")
        w("degree where it is steep, and the rolling contacts at 0. The histogram is the fabric; the trapezoid rule")
        w("of Eq. 12 weights every degree of delta alike, however many contacts it holds.\n")
        w("![Fig. 7](jerves2021/fig7_phi_lim_vs_delta.png)\n")
    overshoot(runs, fixed, w)
    w(f"## Stress-strain curves ({largest} discs)\n")
    w("![curves](jerves2021/stress_strain.png)\n")
    path = os.path.join(docs, "jerves2021.md")
    write_text(path, "\n".join(L) + "\n")
    print(f"jerves2021_report: {path} ({sum(len(v) for v in runs.values())} runs)")
    return 0


def main(argv):
    if len(argv) == 4 and argv[1] == "--reduce":
        reduce_contacts(argv[2], argv[3])
        return 0
    if len(argv) == 5 and argv[1] == "--variants":
        return eq12_variants(argv[2], argv[3], argv[4])
    docs = os.path.join(HERE, "..", "docs")
    if len(argv) == 4 and argv[1] == "--docs":
        docs, argv = argv[2], [argv[0], argv[3]]
    if len(argv) != 2:
        print(__doc__)
        return 2
    return report(argv[1], docs)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
