#!/usr/bin/python3
"""Regenerates docs/goncu_spheres.md and docs/goncu_spheres/*.png: Göncü & Luding (seed 002) in 3D,
isotropic compression-decompression cycles of polydisperse spheres, from the runs of
scripts/run_goncu_spheres.sh, beside the paper's Table 2.

usage: /usr/bin/python3 scripts/goncu_spheres_report.py [--docs DIR] DATA

DATA holds cycle_mu<mu>/ (summary.json, cycle.csv)."""
import csv
import json
import os
import sys

import numpy as np

from plot_common import report_main, sources_line, complete_runs, fmt, plt, read_columns, save, write_text

HERE = os.path.dirname(os.path.abspath(__file__))
# Seed 002, Table 2: mu: (v_c, Z0, Z1, alpha, phi_c, phi_v, lambda, gamma_p), "Energy" and
# "Extrapolation" rows (3D, w = 1.5, 9261 spheres).
ENERGY = {0.0: (0.650, 5.95, 8.66, 0.564, 0.027, 40.84, 0.0426, 0.069),
          0.01: (0.645, 5.85, 8.67, 0.589, 0.031, 44.74, 0.0425, -0.108),
          0.1: (0.628, 5.24, 7.86, 0.555, 0.087, 30.53, 0.0441, 0.000),
          0.5: (0.605, 4.79, 7.09, 0.556, 0.165, 22.94, 0.0457, 0.453),
          1.0: (0.602, 4.74, 7.10, 0.573, 0.160, 20.34, 0.0458, 0.467),
          10.0: (0.600, 4.68, 7.21, 0.583, 0.179, 21.73, 0.0458, 0.515)}
EXTRAPOLATION = {0.0: (0.650, 5.98, 8.71, 0.572, 0.024, 37.71, 0.0430, 0.114),
                 0.01: (0.645, 5.88, 8.72, 0.598, 0.031, 44.76, 0.0428, -0.066),
                 0.1: (0.628, 5.29, 7.89, 0.564, 0.086, 30.54, 0.0446, 0.045),
                 0.5: (0.605, 4.77, 7.09, 0.553, 0.166, 22.93, 0.0455, 0.439),
                 1.0: (0.601, 4.68, 7.09, 0.562, 0.170, 20.66, 0.0450, 0.417),
                 10.0: (0.599, 4.60, 7.21, 0.569, 0.191, 21.90, 0.0446, 0.440)}


# Table 3 (v_0 = 0.70, w = 1.5): mu: (p0 [kPa], phi_f [deg], sliding [%], Z at the peak, C1, C2, C3, C4).
TABLE3 = {0.0: (142.6, 4.00, 0, 8.01, -1.51, -15.81, 8.88, -2916.24), 0.01: (153.5, 6.26, 17.8, 7.98, -3.20, -36.96, 20.80, -2763.10),
          0.05: (164.2, 9.95, 14.9, 7.76, -4.49, -40.64, 34.33, -1841.77), 0.1: (164.9, 14.01, 10.5, 7.57, -4.49, -43.08, 34.98, -1129.61),
          0.2: (167.8, 17.89, 5.1, 7.40, -3.95, -45.55, 31.64, -758.79), 0.3: (167.5, 20.06, 2.4, 7.22, -3.68, -47.34, 29.21, -637.61),
          0.5: (167.0, 21.53, 0.7, 6.96, -3.72, -44.63, 29.51, -598.60), 1.0: (174.5, 20.57, 0.1, 6.83, -3.24, -36.43, 24.52, -526.73),
          10.0: (171.0, 20.65, 0.03, 6.66, -3.39, -32.32, 23.73, -515.17)}

# Table 4 (v_0 = 0.70 prepared without friction, triaxial at mu = 0.4): w: (p0 [kPa], phi_f, psi0, psi [deg], C1-C4).
TABLE4 = {1.0: (154.1, 22.49, -21.18, 33.04, -4.04, -52.49, 31.83, -635.31),
          1.5: (142.7, 22.87, -23.53, 32.53, -4.62, -64.63, 39.58, -755.70),
          2.0: (118.6, 23.39, -24.33, 35.57, -5.25, -72.51, 45.42, -846.88),
          2.5: (105.6, 23.61, -21.72, 35.33, -5.58, -78.61, 46.16, -881.38),
          3.0: (91.1, 23.95, -20.30, 36.15, -6.22, -88.75, 50.12, -965.39),
          3.5: (85.4, 23.67, -20.43, 36.00, -6.24, -86.22, 49.70, -963.43),
          4.0: (77.9, 24.09, -20.03, 33.52, -7.06, -109.96, 58.86, -1130.95),
          4.5: (73.9, 23.67, -19.17, 36.46, -6.96, -93.98, 53.27, -1050.91),
          5.0: (75.2, 23.67, -20.20, 34.20, -7.03, -101.93, 56.93, -1105.46)}

# Table 5 (the same samples brought to p0 = 154.1 kPa): w: (v_0, phi_f, psi0, psi [deg], C1-C4).
TABLE5 = {1.0: (0.700, 22.49, -21.28, 33.04, -4.04, -52.57, 31.94, -636.66),
          1.5: (0.703, 22.71, -23.98, 32.18, -4.38, -60.73, 37.69, -719.80),
          2.0: (0.711, 22.91, -24.38, 31.35, -4.31, -62.90, 38.36, -722.66),
          2.5: (0.716, 22.92, -23.03, 31.48, -4.20, -60.75, 36.20, -692.63),
          3.0: (0.722, 23.00, -23.36, 31.22, -4.30, -63.39, 37.66, -715.27),
          3.5: (0.725, 22.69, -22.36, 33.19, -4.02, -53.68, 32.91, -642.44),
          4.0: (0.727, 22.83, -23.35, 31.14, -4.03, -58.15, 34.90, -667.14),
          4.5: (0.729, 22.55, -22.48, 31.57, -3.87, -53.22, 32.20, -629.29),
          5.0: (0.730, 22.34, -23.44, 31.33, -3.91, -52.94, 32.94, -641.60)}

DISKS_READING = (
    "Reading the table: frictionless disks unjam at v_c = 0.844 with Z0 = 3.83, the 2D random close packing\n"
    "(0.84) near the isostatic 4; friction lowers v_c to 0.782 at mu = 1 with Z0 near the frictional isostatic 3\n"
    "(2.8), as the 3D cycles fall towards 0.60 and 4. The NSCD cycles of deformable disks (docs/goncu2010.md: a\n"
    "walled, pressure-driven box, phi_c extrapolated) give 0.825, 0.813, 0.784, 0.785 at these frictions: the\n"
    "same from mu = 0.5 on, lower without friction, where their walls and the extrapolation weigh most; their Z0\n"
    "is 0.2-0.6 below ours with the same trend.\n")

TABLE5_READING = (
    "Reading the table: the volume fraction each w needs for p0 = 154.1 kPa is theirs within 0.002 at every w\n"
    "(0.698-0.729 against 0.700-0.730): the frictionless preparations have their pressure-density relation. The\n"
    "friction angle is again some 6-7 degrees above theirs, and, as theirs, it hardly changes with w at one\n"
    "pressure (28.0-30.0 degrees against 22.3-23.0): their conclusion that polydispersity matters much less at a\n"
    "constant initial pressure than at a constant volume fraction holds here too. psi0 is within 1-6 degrees of\n"
    "theirs, psi lower (17-21 against 31-33), C1 within 20-40 %; C2-C4 follow the start of q(eps_a) and are far\n"
    "from theirs, as in Table 4. Where the difference sits: our peak comes late (eps_a 0.11-0.13) and at\n"
    "the test's end (eps_a = 0.2) our angle is 23.5-26.3 degrees, near their peak values; their dilatancy at the peak (31-33\n"
    "degrees, ours 17-21) says their peak comes early, while the sample still dilates fast. The paper gives\n"
    "neither its strain rate nor the strain of its peak.\n")


def angle_cells(h, t):
    """psi0 and psi, ours / paper (t[2], t[3] of Tables 4 and 5)."""
    return f"{fmt(h.get('compactancy_deg'), '.2f')} / {fmt(t[2], '.2f')} | {fmt(h.get('dilatancy_deg'), '.2f')} / {fmt(t[3], '.2f')}"


def c_cells(h, t):
    """C1-C4 of the hypoplastic calibration, ours / paper (t[4:8] of Tables 3-5)."""
    return " | ".join(f"{fmt(h.get('C%d' % (k + 1)), '.2f')} / {fmt(t[4 + k], '.2f')}" for k in range(4))


def runs(data, kind="cycle"):
    return complete_runs(data, kind + r"_mu([0-9.]+)")


def report(data, docs):
    cyc = runs(data)
    figs = os.path.join(docs, "goncu_spheres")
    os.makedirs(figs, exist_ok=True)
    L = []
    w = L.append
    w("# Göncü & Luding (seed 002) in 3D: isotropic cycles of polydisperse spheres\n")
    w("Generated by `scripts/goncu_spheres_report.py` from `data/goncu_spheres/` (runs of")
    w("`scripts/run_goncu_spheres.sh`, case `cases/goncu_spheres/isotropic_cycle.prm`); do not edit by hand.")
    w("Linear spring-dashpot spheres (their Table 1 in SI units: <r> = 1 mm, w = 1.5, rho = 2000 kg/m^3,")
    w("k_n = 1e4 N/m, k_t = k_n/5, gamma_n = 1e-2 kg/s, gamma_t = 2e-3 kg/s) in a periodic box compressed from")
    w("v_0 = 0.55 to 0.75 and back along a cosine, prepared as theirs (the case's friction with soft tangential")
    w("springs, k_t/k_n = 0.01, then k_t = k_n/5). Differences from the paper: 1000 spheres (9261); the cycle 2.5")
    w("times faster than their slowest (half period 1 s against about 2.5 s) with background damping 1e-2 kg/s")
    w("(theirs 1e-4 and 2e-5), so that the packing near jamming is close to static within the cycle (the rate's")
    w("effect on Z0 and v_c is measured in docs/accuracy_vs_cost.md, \"Isotropic cycle of spheres: the rate\").\n")
    if cyc:
        w("## Table 2: ours beside the paper's\n")
        w("v_c (energy): the decompression's volume fraction where the mean elastic energy per sphere falls below")
        w("1e-11 J (their 1e-5 µJ); phi_c (Eq. 1): extrapolated by the fit of Eq. 1 (their \"Extrapolation\" rows);")
        w("Z0, Z1, alpha (Eq. 2), phi_r,c, phi_v (Eq. 3), lambda, gamma_p (Eq. 1) fitted to the decompression rows")
        w("above it. Paper: Energy / Extrapolation rows.\n")
        w("| mu | v_c (energy) ours / paper | phi_c (Eq. 1) ours / paper | Z0 ours / paper | Z1 | alpha | phi_r,c | phi_v | "
          "lambda | gamma_p | wall [s] |")
        w("|" + "---|" * 11)
        for mu, (path, s) in sorted(cyc.items()):
            f = s["fit"]
            e, x = ENERGY.get(mu, (None,) * 8), EXTRAPOLATION.get(mu, (None,) * 8)
            w(f"| {mu:g} | {fmt(s.get('v_c_energy'), '.4f')} / {fmt(e[0], '.3f')} | {fmt(f['phi_c'], '.4f')} / {fmt(x[0], '.3f')} | "
              f"{fmt(f['Z0'], '.2f')} / {fmt(x[1], '.2f')} | {fmt(f['Z1'], '.2f')} / {fmt(x[2], '.2f')} | "
              f"{fmt(f['alpha'], '.3f')} / {fmt(x[3], '.3f')} | {fmt(f['phi_r_c'], '.3f')} / {fmt(x[4], '.3f')} | "
              f"{fmt(f['phi_v'], '.1f')} / {fmt(x[5], '.1f')} | {fmt(f['lambda'], '.4f')} / {fmt(x[6], '.4f')} | "
              f"{fmt(f['gamma_p'], '.3f')} / {fmt(x[7], '.3f')} | {s['wall_time']['total']:.0f} |")
        w("")
        missing = [m for m in sorted(ENERGY) if m not in cyc]
        if missing:
            w("Not in the data (no complete run): mu = " + ", ".join(f"{m:g}" for m in missing) + ".\n")
        w("Trends to reproduce (the paper's Sec. 3): v_c falls with mu and saturates near 0.60; Z0 falls from the")
        w("isostatic 6 towards 4; lambda is practically independent of mu; the rattler fraction at jamming grows")
        w("with mu.\n")
        fig, axs = plt.subplots(2, 2, figsize=(11, 8))
        for mu, (path, s) in sorted(cyc.items()):
            c = read_columns(os.path.join(path, "cycle.csv"))
            dec = np.array([p == "decompression" for p in c["phase"]])
            v, p, Z, Zs, fr = (np.array(c[k])[dec] for k in ("volume_fraction", "p", "Z", "Z_star", "rattler_fraction"))
            vc = s["fit"]["phi_c"] or s.get("v_c_energy") or 0.
            line = axs[0, 0].plot(v, p, ".-", ms=3, lw=0.8, label=f"mu = {mu:g}")[0]
            ok = (Z > 0) & (v > vc)
            if vc:
                eps = np.log(vc / v[ok])
                axs[0, 1].plot(-eps, p[ok] * vc / (v[ok] * Z[ok]), ".", ms=3, color=line.get_color())
            axs[1, 0].plot(v[Zs > 0], Zs[Zs > 0], ".", ms=3, color=line.get_color())
            f = s["fit"]
            if f["Z0"] and vc:
                vv = np.linspace(vc, v.max(), 100)
                axs[1, 0].plot(vv, f["Z0"] + f["Z1"] * (vv / vc - 1.) ** f["alpha"], "-", lw=0.8, color=line.get_color())
            axs[1, 1].plot(v, fr, ".", ms=3, color=line.get_color())
        xx = np.linspace(0, 0.2, 10)
        axs[0, 1].plot(xx, 0.045 * xx, "k--", lw=0.8, label="paper: p* = 0.045 (-eps_v)")
        axs[0, 0].set_yscale("log")
        labels = [("volume fraction v", "p = 2<r> tr(sigma) / (3 k_n)"), ("-eps_v = ln(v / v_c)", "p* = p v_c / (v Z)"),
                  ("volume fraction v", "Z* (rattlers excluded)"), ("volume fraction v", "rattler fraction")]
        for ax, (xl, yl) in zip(axs.flat, labels):
            ax.set_xlabel(xl)
            ax.set_ylabel(yl)
            ax.grid(True, alpha=0.3)
        axs[1, 1].set_xlim(0.55, 0.75)
        axs[0, 0].legend(fontsize=7)
        axs[0, 1].legend(fontsize=7)
        save(fig, os.path.join(figs, "cycles.png"))
        w("![decompression branches](goncu_spheres/cycles.png)\n")
        w("Decompression branches: the pressure, the scaled pressure p* against the strain (their Fig. 3b), Z* with")
        w("the Eq. 2 fits, the rattler fraction (their Fig. 4).\n")
        w("Reading the table: for mu <= 0.1 v_c, Z0, alpha and lambda agree with theirs to within the spread of their")
        w("two criteria and a few hundredths; from mu = 0.5 on our packings unjam at a lower v_c with a lower Z0 and")
        w("more rattlers. Their Sec. 3 says its frictional packings were \"prepared with soft tangential springs\"; the")
        w("variant below keeps k_t/k_n = 0.01 through the cycle and lands on their v_c and rattler fraction at mu = 0.5,")
        w("so Table 2's frictional rows are most likely soft-spring cycles. The Z0 of the high-friction fits is an")
        w("extrapolation over the last 0.02 of v, where every body is a rattler by the 4-contact rule.\n")
    disks = complete_runs(data, r"disks_mu([0-9.]+)")
    if disks:
        w("## The same cycle with disks (2D)\n")
        w("`Spheres/Dimension = 2` (`cases/goncu_spheres/isotropic_cycle_disks.prm`): 1000 disks of the same radii in")
        w("a periodic square, the same law with stiffness and damping scaled by the disk's mass (the same contact time")
        w("and restitution), the same preparation and cycle (v_0 = 0.72 -> 0.90 -> 0.72) and the same energy criterion")
        w("(its threshold scaled the same way); rattlers below 3 contacts. References in 2D: frictionless disks jam at")
        w("0.84 (O'Hern et al. 2003), isostatic at Z* = 4 (3 at high friction); our NSCD cycles of deformable disks in")
        w("docs/goncu2010.md extrapolate phi_c 0.825 (mu = 0) to 0.782 (mu = 10) with a pressure-driven box.\n")
        w("| mu | v_c (energy) | phi_c (Eq. 1) | Z0 | Z1 | alpha | phi_r,c | phi_v | rattlers at v_c | wall [s] |")
        w("|" + "---|" * 10)
        for mu, (path, s) in sorted(disks.items()):
            f = s["fit"]
            c = read_columns(os.path.join(path, "cycle.csv"))
            dec = [k for k, ph in enumerate(c["phase"]) if ph == "decompression"]
            vc = s.get("v_c_energy")
            near = min(dec, key=lambda k: abs(c["volume_fraction"][k] - vc)) if (dec and vc) else None
            w(f"| {mu:g} | {fmt(vc, '.4f')} | {fmt(f['phi_c'], '.4f')} | {fmt(f['Z0'], '.2f')} | {fmt(f['Z1'], '.2f')} | "
              f"{fmt(f['alpha'], '.3f')} | {fmt(f['phi_r_c'], '.3f')} | {fmt(f['phi_v'], '.1f')} | "
              f"{fmt(c['rattler_fraction'][near] if near is not None else None, '.3f')} | {s['wall_time']['total']:.0f} |")
        w("")
        w(DISKS_READING)
    tri = runs(data, "triaxial")
    if tri:
        w("## Triaxial tests: Table 3 beside ours\n")
        w("Samples prepared as theirs at v_0 = 0.70 (the friction of the test, soft tangential springs), then z shortened")
        w("at 1 /s (inertial number 2.4e-4) to 20 % with sigma_xx = sigma_yy = p0. phi_f = asin((sigma1 - sigma2)/(sigma1 +")
        w("sigma2))_max, the sliding fraction and Z at that row; C1-C4 by their Appendix A from 5th-order polynomials of")
        w("q and eps_v against eps_a (ours / paper).\n")
        w("| mu | p0 [kPa] | phi_f [deg] | sliding [%] | Z at the peak | eps_a at the peak | C1 | C2 | C3 | C4 | lateral stress error | wall [s] |")
        w("|" + "---|" * 12)
        for mu, (path, s) in sorted(tri.items()):
            t = TABLE3.get(mu, (None,) * 8)
            h = s.get("hypoplastic") or {}
            w(f"| {mu:g} | {s['isotropic']['p0'] / 1e3:.1f} / {fmt(t[0], '.1f')} | {s['peak']['phi_deg']:.2f} / {fmt(t[1], '.2f')} | "
              f"{100 * s['peak']['sliding_fraction']:.1f} / {fmt(t[2], 'g')} | {s['peak']['Z']:.2f} / {fmt(t[3], '.2f')} | {s['peak']['eps_a']:.3f} | "
              + c_cells(h, t) +
              f" | {100 * s['lateral_stress_error_max']:.1f} % | {s['wall_time']['total']:.0f} |")
        w("")
        fig, axs = plt.subplots(1, 2, figsize=(11, 4))
        for mu, (path, s) in sorted(tri.items()):
            c = read_columns(os.path.join(path, "triaxial.csv"))
            line = axs[0].plot(c["eps_a"], c["sin_phi"], "-", lw=1, label=f"mu = {mu:g}")[0]
            axs[1].plot(c["eps_a"], c["eps_v"], "-", lw=1, color=line.get_color())
        axs[0].set_ylabel("(sigma1 - sigma2) / (sigma1 + sigma2)")
        axs[1].set_ylabel("eps_v = ln(V / V0)")
        for ax in axs:
            ax.set_xlabel("axial strain ln(L_z0 / L_z)")
            ax.grid(True, alpha=0.3)
        axs[0].legend(fontsize=7)
        save(fig, os.path.join(figs, "triaxial.png"))
        w("![triaxial](goncu_spheres/triaxial.png)\n")
        w("Reading the table: the isotropic states match (p0 within 1-16 %, Z at the peak within 0.13 at every")
        w("friction), and the friction angle follows theirs up to mu = 0.2; beyond, ours keeps rising to about")
        w("30 degrees where theirs saturates at 21. Neither the background damping (theirs), a 4 times slower test nor")
        w("4 times as many spheres (4000, at mu = 1: 29.50 against 29.95 degrees) moves our peak (variants below). The")
        w("sliding fraction at the peak is higher than theirs at low friction (a")
        w("contact at the Coulomb limit by |f_t| >= mu |f_n| at the row's step; weak contacts slide at once). C1 and the")
        w("frictionless C4 land near theirs; C2-C4 follow the larger strength at high friction. The paper does not give")
        w("its strain rate or how its samples reach v_0 = 0.70 with friction; we report the difference rather than tune")
        w("to it.\n")
    poly = complete_runs(data, r"triaxial_w([0-9.]+)")
    if poly:
        w("## Polydispersity: Table 4 beside ours\n")
        w("Samples of w = r_max / r_min prepared without friction at v_0 = 0.70, then the triaxial test at mu = 0.4")
        w("(their Sec. 5.2; the rest as above). psi0, psi: compactancy and dilatancy angles of the 5th-order")
        w("polynomial of eps_v at the start and at the peak (ours / paper).\n")
        w("| w | p0 [kPa] | phi_f [deg] | psi0 [deg] | psi [deg] | C1 | C2 | C3 | C4 | wall [s] |")
        w("|" + "---|" * 10)
        for wv, (path, s) in sorted(poly.items()):
            t = TABLE4.get(wv, (None,) * 8)
            h = s.get("hypoplastic") or {}
            w(f"| {wv:g} | {s['isotropic']['p0'] / 1e3:.1f} / {fmt(t[0], '.1f')} | {s['peak']['phi_deg']:.2f} / {fmt(t[1], '.2f')} | "
              + angle_cells(h, t) + " | "
              + c_cells(h, t) +
              f" | {s['wall_time']['total']:.0f} |")
        w("")
        w("Reading the table: the initial pressure p0 and its fall with w are theirs (the frictionless preparation")
        w("sets them); the friction angle is some 7 degrees above theirs at every w, as in the friction sweep at mu >=")
        w("0.3, and rises a little with w as theirs; the dilatancy at the peak is lower than theirs. C2-C4 scale with")
        w("the shape of q(eps_a) at the start and are far from theirs; C1 follows theirs within about 30 %.\n")
    poly_p0 = complete_runs(data, r"triaxial_p0_w([0-9.]+)")
    if poly_p0:
        w("## Polydispersity at one initial pressure: Table 5 beside ours\n")
        w("The same frictionless preparations at v_0 = 0.70, then all three sides under pressure control to")
        w("p0 = 154.1 kPa (`Triaxial/Initial pressure`, their monodisperse p0), then the test at mu = 0.4. v_0: the")
        w("volume fraction at p0 (ours / paper).\n")
        w("| w | v_0 | p0 [kPa] | phi_f [deg] | eps_a at the peak | phi at the end [deg] | psi0 [deg] | psi [deg] | C1 | C2 | C3 | C4 | wall [s] |")
        w("|" + "---|" * 13)
        for wv, (path, s) in sorted(poly_p0.items()):
            t = TABLE5.get(wv, (None,) * 8)
            h = s.get("hypoplastic") or {}
            with open(os.path.join(path, "triaxial.csv")) as fh:
                last = list(csv.DictReader(fh))[-1]
            w(f"| {wv:g} | {s['isotropic']['volume_fraction']:.4f} / {fmt(t[0], '.3f')} | {s['isotropic']['p0'] / 1e3:.1f} | "
              f"{s['peak']['phi_deg']:.2f} / {fmt(t[1], '.2f')} | {s['peak']['eps_a']:.3f} | "
              f"{float(last['phi_deg']):.2f} (eps_a {float(last['eps_a']):.2f}) | "
              + angle_cells(h, t) + " | "
              + c_cells(h, t) +
              f" | {s['wall_time']['total']:.0f} |")
        w("")
        w(TABLE5_READING)
    variants = []
    for name in sorted(os.listdir(data)) if os.path.isdir(data) else []:
        f = os.path.join(data, name, "summary.json")
        if name.startswith("variant_") and os.path.isfile(f):
            with open(f) as fh:
                variants.append((name, json.load(fh)))
    if variants:
        w("## Variants (one run each)\n")
        w("What the friction sweeps' differences from the paper could come from: one setting changed from the")
        w("case's (the settings that differ from the defaults are in each summary.json).\n")
        w("| run | driver | changed | result |")
        w("|---|---|---|---|")
        for name, s in variants:
            if s["driver"] == "isotropic cycle":
                f = s["fit"]
                res = (f"v_c (energy) {fmt(s.get('v_c_energy'), '.4f')}, phi_c {fmt(f['phi_c'], '.4f')}, Z0 {fmt(f['Z0'], '.2f')}, "
                       f"lambda {fmt(f['lambda'], '.4f')}")
            else:
                res = (f"p0 {s['isotropic']['p0'] / 1e3:.1f} kPa, phi_f {s['peak']['phi_deg']:.2f} deg, sliding "
                       f"{100 * s['peak']['sliding_fraction']:.1f} %, Z at the peak {s['peak']['Z']:.2f}")
            w(f"| {name[8:]} | {s['driver']} | {s.get('variant', '')} | {res} |")
        w("")
    w(sources_line([s for _, s in list(cyc.values()) + list(disks.values()) + list(tri.values()) + list(poly.values()) +
                    list(poly_p0.values())],
                   "Wall times are single runs, two at a time on the machine's two cores."))
    path = os.path.join(docs, "goncu_spheres.md")
    write_text(path, "\n".join(L) + "\n")
    print(f"goncu_spheres_report: {path} ({len(cyc)} cycles, {len(tri)} triaxial tests)")
    return 0


if __name__ == "__main__":
    sys.exit(report_main(report, __doc__, HERE))
