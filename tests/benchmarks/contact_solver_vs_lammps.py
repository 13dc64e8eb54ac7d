#!/usr/bin/python3
"""Contact-solver benchmark (issue #20): rigid jamming with softgrains against LAMMPS.

Both codes start from the same positions: N disks, 50:50 bidisperse with diameter ratio 1.4
(mean diameter d = 1 mm), on a triangular lattice at phi = 0.65, sizes shuffled. Both compact
isotropically to P = 1e-4 E (E = 1e7 Pa, so P = 1000 Pa; rho = 1000 kg/m^3, per metre of
thickness) and stop with the same criterion, checked once per stability window of physical time
tau_w = 0.01 s (10 d sqrt(rho/P)):

  "phi":  the packing fraction changed by less than 5e-4 (relative) over the last window and the
          contact stress balances the applied pressure to 1 % (softgrains' own stable-state
          test: Compaction/Stability tolerance, Stress balance tolerance), or
  "KE":   the translational kinetic energy per grain is below 1e-8 P d^2 (and the stress balances).

softgrains: a box of four force-driven frictionless walls (the compaction driver), rigid disks,
exact contact (Moreau-Jean, theta = 1). LAMMPS (Debian package `lammps`, installed by this script
if missing): gran/hooke/history with k_n = 1e4 P (overlaps ~ 1e-4 d), k_t = 2/7 k_n, normal
damping 0.7 of critical, periodic box under a Berendsen barostat (fix press/berendsen on the
virial pressure), velocity Verlet with dt = 1/50 of the binary contact time.

Bulk values: softgrains away from the walls (Observables/Bulk margin, 3 d); LAMMPS the whole
periodic box. Z*: 2 x force-carrying grain pairs / non-rattlers, rattlers removed iteratively
(fewer than 3 contacts frictionless, 2 frictional), as in softgrains' observables.

Writes <outdir>/contact_solver_vs_lammps.md and .csv. Usage:
  contact_solver_vs_lammps.py --softgrains build/softgrains --out build/benchmarks \
      [--sizes 1000,4000,16000] [--mu 0,0.5] [--repeats 1] [--seed 1] [--set 'Contact solver/Relaxation=1.8' ...]
"""
import argparse
import csv
import json
import math
import os
import random
import re
import shutil
import statistics
import subprocess
import sys
import time

D = 1e-3          # mean diameter, m
RATIO = 1.4       # d_large / d_small
RHO = 1000.       # kg/m^3 (per metre of thickness)
E = 1e7           # Pa, unit of the pressure
P_OVER_E = 1e-4
P = P_OVER_E * E
PHI0 = 0.65
TAU_W = 0.01      # s, the stability window
DPHI = 5e-4
KE_TOL = 1e-8     # translational KE per grain / (P d^2)
BALANCE = 1e-2


def lattice(n, seed):
    """n disks on a triangular lattice at phi ~ PHI0 in [0, W] x [0, H]; radii shuffled."""
    d_small = 2. * D / (1. + RATIO)
    d_large = RATIO * d_small
    diam = [d_small] * (n // 2) + [d_large] * (n - n // 2)
    rnd = random.Random(seed)
    rnd.shuffle(diam)
    solid = sum(math.pi * x * x / 4. for x in diam)
    nx = max(2, int(round(math.sqrt(n * 2. / math.sqrt(3.)))))
    ny = -(-n // nx)
    ny += ny % 2  # even number of rows: the triangular lattice is periodic in y
    # Box area solid/PHI0 = (nx + 1/2) a x ((ny - 1) sqrt(3)/2 + 1.2) a.
    a = math.sqrt(solid / PHI0 / ((nx + 0.5) * ((ny - 1) * math.sqrt(3.) / 2. + 1.2)))
    if a <= d_large * 1.001:
        raise SystemExit("lattice too dense for the large disks")
    sites = [((i + 0.5 + 0.5 * (j % 2)) * a, (0.6 + j * math.sqrt(3.) / 2.) * a) for j in range(ny) for i in range(nx)]
    rnd.shuffle(sites)
    sites = sorted(sites[:n], key=lambda s: (s[1], s[0]))
    W = (nx + 0.5) * a
    H = ((ny - 1) * math.sqrt(3.) / 2. + 1.2) * a
    return [(x, y, dd / 2.) for (x, y), dd in zip(sites, diam)], W, H, solid


def write_positions(path, disks):
    with open(path, "w") as f:
        f.write("# x y radius (m)\n")
        for x, y, r in disks:
            f.write(f"{x:.12e} {y:.12e} {r:.12e}\n")


def write_lammps_data(path, disks, W, H):
    with open(path, "w") as f:
        f.write("softgrains benchmark positions\n\n")
        f.write(f"{len(disks)} atoms\n1 atom types\n\n")
        f.write(f"0 {W:.12e} xlo xhi\n0 {H:.12e} ylo yhi\n-5e-4 5e-4 zlo zhi\n\n")
        # atom_style sphere: id type diameter density x y z; the deck sets the 2d masses
        # (set density/disc: m = rho pi r^2).
        f.write("Atoms # sphere\n\n")
        for k, (x, y, r) in enumerate(disks, 1):
            f.write(f"{k} 1 {2. * r:.12e} {RHO:.6e} {x:.12e} {y:.12e} 0\n")


def ensure_lammps():
    exe = shutil.which("lmp")
    if exe:
        return exe
    print("installing the Debian package lammps ...", flush=True)
    env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
    subprocess.run(["apt-get", "install", "-y", "lammps"], check=True, env=env, stdout=subprocess.DEVNULL)
    exe = shutil.which("lmp")
    if not exe:
        raise SystemExit("lammps installed but no 'lmp' on PATH")
    return exe


def contacts_and_zstar(disks, W, H, periodic, frictional):
    """Force-carrying pairs (overlap > 0) and Z* with softgrains' rattler rule."""
    n = len(disks)
    cell = max(r for _, _, r in disks) * 2.
    nx, ny = max(1, int(W / cell)), max(1, int(H / cell))
    grid = {}
    for k, (x, y, r) in enumerate(disks):
        grid.setdefault((int(x / W * nx) % nx, int(y / H * ny) % ny), []).append(k)
    pairs = []
    for (cx, cy), ks in grid.items():
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                other = grid.get(((cx + dx) % nx, (cy + dy) % ny), [])
                for i in ks:
                    for j in other:
                        if j <= i:
                            continue
                        xi, yi, ri = disks[i]
                        xj, yj, rj = disks[j]
                        ddx, ddy = xj - xi, yj - yi
                        if periodic:
                            ddx -= W * round(ddx / W)
                            ddy -= H * round(ddy / H)
                        if math.hypot(ddx, ddy) < ri + rj:
                            pairs.append((i, j))
    pairs = sorted(set(pairs))
    c_min = 2 if frictional else 3
    rattler = [False] * n
    changed = True
    while changed:
        count = [0] * n
        for i, j in pairs:
            if not rattler[i] and not rattler[j]:
                count[i] += 1
                count[j] += 1
        changed = False
        for k in range(n):
            if not rattler[k] and count[k] < c_min:
                rattler[k] = True
                changed = True
    live = [(i, j) for i, j in pairs if not rattler[i] and not rattler[j]]
    n_star = n - sum(rattler)
    return len(pairs), (2. * len(live) / n_star if n_star else float("nan"))


def read_dump(path):
    disks = []
    with open(path) as f:
        lines = f.read().splitlines()
    box = []
    for k, line in enumerate(lines):
        if line.startswith("ITEM: BOX BOUNDS"):
            box = [tuple(map(float, lines[k + 1 + m].split()[:2])) for m in range(2)]
        if line.startswith("ITEM: ATOMS"):
            for row in lines[k + 1:]:
                _, r, x, y = row.split()[:4]
                disks.append((float(x) - box[0][0], float(y) - box[1][0], float(r)))
            break
    W, H = box[0][1] - box[0][0], box[1][1] - box[1][0]
    return [((x % W), (y % H), r) for x, y, r in disks], W, H


def run_lammps(lmp, work, disks, W, H, solid, mu, phi_only=False):
    data = os.path.join(work, "lammps.data")
    write_lammps_data(data, disks, W, H)
    kn = 1e4 * P
    m_small = RHO * math.pi * (D / (1. + RATIO)) ** 2
    m_eff = m_small / 2.
    omega = math.sqrt(kn / m_eff)
    zeta = 0.7
    gamman = 2. * zeta * omega  # LAMMPS: F_damp = m_eff gamma_n v_n
    t_contact = math.pi / (omega * math.sqrt(1. - zeta ** 2))
    dt = t_contact / 50.
    window = max(1, int(round(TAU_W / dt)))
    # Berendsen: strain rate (P_target - P) / (modulus pdamp) per unit time (2D: /2); with
    # modulus = P a dilute box shrinks at about 1/(2 pdamp), a jammed one relaxes within
    # ~kn/(2 modulus) steps x dt/pdamp: pdamp = 0.05 s keeps that gain below 0.2 per step.
    pdamp, modulus = 0.05, P
    vars_ = {"data": data, "P": P, "kn": kn, "gamman": gamman, "gammat": 0.5 * gamman, "mu": mu, "dt": dt,
             "window": window, "maxwin": 60, "dphi": DPHI, "ketol": KE_TOL, "d": D,
             "out": os.path.join(work, "lammps"), "skin": 0.1 * D, "pdamp": pdamp, "modulus": modulus,
             "solid_area": solid, "rho": RHO, "phi_only": int(phi_only)}
    cmd = [lmp, "-in", os.path.join(os.path.dirname(os.path.abspath(__file__)), "lammps_compaction.in"),
           "-log", os.path.join(work, "lammps.log"), "-screen", "none"]
    for k, v in vars_.items():
        cmd += ["-var", k, str(v)]
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, cwd=work, env=dict(os.environ, OMP_NUM_THREADS="1"))
    wall = time.perf_counter() - t0
    log = open(os.path.join(work, "lammps.log")).read()
    res = {"code": "lammps", "dt": dt, "wall_phi": None, "wall_ke": wall}
    loop_times = [float(x) for x in re.findall(r"Loop time of ([0-9.eE+-]+)", log)]
    m = re.search(r"STOP_PHI step (\d+) time ([0-9.eE+-]+)", log)
    if m:
        steps_phi = int(m.group(1))
        # wall time until the phi stop: the loop times of the windows up to it
        res["steps_phi"] = steps_phi
        res["wall_phi"] = sum(loop_times[:steps_phi // window])
    m = re.search(r"STOP_KE step (\d+) time ([0-9.eE+-]+)", log)
    res["steps_ke"] = int(m.group(1)) if m else None
    res["stopped_ke"] = m is not None
    for which in ("phi", "ke"):
        path = os.path.join(work, f"lammps_{which}.dump")
        if os.path.exists(path):
            dd, w_, h_ = read_dump(path)
            nc, zs = contacts_and_zstar(dd, w_, h_, True, mu > 0.)
            res[f"phi_{which}"] = solid / (w_ * h_)
            res[f"zstar_{which}"] = zs
    return res


def run_softgrains(exe, work, positions, W, H, mu, h, overrides, ke):
    window = max(1, int(round(TAU_W / h)))
    prm = os.path.join(work, "softgrains.prm")
    with open(prm, "w") as f:
        f.write(f"""set Driver = compaction
set Grain model = rigid
subsection Sample
  set Number of grains = {sum(1 for _ in open(positions)) - 1}
  set Mean diameter = {D}
  set Positions file = {positions}
  set Box width = {W:.12e}
  set Box height = {H:.12e}
end
subsection Materials
  set Density = {RHO}
  set Young modulus = {E}
  set Grain friction = {mu}
end
subsection Time stepping
  set Time step = {h}
end
subsection Compaction
  set Pressure levels = {P_OVER_E}
  set Ramp steps = {window}
  set Hold window = {window}
  set Stability tolerance = {1. if ke else DPHI}
  set Kinetic energy tolerance = {0. if not ke else KE_TOL * 4. * PHI0 / math.pi}
  set Stress balance tolerance = {BALANCE}
  set Maximum steps per level = {400 * window}
end
subsection Output
  set Directory = {os.path.join(work, 'out')}
  set Snapshots = false
  set Plots = false
  set Checkpoint interval = 0
  set Progress interval = 1000
end
""")
    cmd = [os.path.abspath(exe), prm]
    for o in overrides:
        cmd += ["--set", o]
    t0 = time.perf_counter()
    r = subprocess.run(cmd, cwd=work, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    wall = time.perf_counter() - t0
    if r.returncode not in (0, 3):
        raise SystemExit(f"softgrains failed ({r.returncode}):\n{r.stdout}")
    summary = json.load(open(os.path.join(work, "out", "summary.json")))
    row = list(csv.DictReader(open(os.path.join(work, "out", "compaction.csv"))))[-1]
    return {"code": "softgrains", "wall": wall, "steps": int(row["step"]), "stable": row["stable"] == "1",
            "sweeps": float(summary["mean_sweeps_per_step"]), "phi": float(row["phi"]),
            "phi_bulk": float(row["phi_bulk"] or "nan"), "zstar": float(row["Z_star"] or "nan"),
            "zstar_bulk": float(row["Z_star_bulk"] or "nan"), "capped": int(summary["steps_at_sweep_cap"]),
            "nlgs_s": float(summary["wall_time"]["nlgs"]), "detection_s": float(summary["wall_time"]["detection"])}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--softgrains", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--sizes", default="1000,4000,16000")
    ap.add_argument("--mu", default="0,0.5")
    ap.add_argument("--time-step", type=float, default=2e-5, help="softgrains' h, s")
    ap.add_argument("--repeats", type=int, default=1, help="softgrains runs per row (median wall time)")
    ap.add_argument("--set", action="append", default=[], help="softgrains --set override, repeatable")
    ap.add_argument("--no-lammps", action="store_true")
    ap.add_argument("--seed", type=int, default=1, help="shuffle of the lattice's sizes (the table: 1)")
    ap.add_argument("--lammps-phi-only-from", type=int, default=16000,
                    help="from this N on, LAMMPS stops at the phi stop (its KE stop takes ~4x longer)")
    ap.add_argument("--softgrains-ke", action="store_true",
                    help="also run softgrains to the KE criterion (frictionless NSCD packings keep KE/PV ~ 3e-7: "
                         "it may run to the step cap)")
    ap.add_argument("--label", default="", help="name of this softgrains configuration in the table")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    lmp = None if args.no_lammps else ensure_lammps()
    rows = []
    for n in [int(x) for x in args.sizes.split(",")]:
        disks, W, H, solid = lattice(n, seed=args.seed)
        for mu in [float(x) for x in args.mu.split(",")]:
            work = os.path.join(args.out, f"bench_{n}_{mu:g}")
            os.makedirs(work, exist_ok=True)
            positions = os.path.join(work, "positions.txt")
            write_positions(positions, disks)
            sg = [run_softgrains(args.softgrains, work, positions, W, H, mu, args.time_step, args.set, False)
                  for _ in range(args.repeats)]
            s = sg[0]
            s["wall"] = statistics.median(x["wall"] for x in sg)
            ske = (run_softgrains(args.softgrains, work, positions, W, H, mu, args.time_step, args.set, True)
                   if args.softgrains_ke else {"wall": None, "steps": None, "stable": None})
            lam = run_lammps(lmp, work, disks, W, H, solid, mu, n >= args.lammps_phi_only_from) if lmp else {}
            row = {"N": n, "mu": mu, "phi0": solid / (W * H), "label": args.label, "h": args.time_step,
                   "sg_wall": s["wall"], "sg_steps": s["steps"], "sg_sweeps": s["sweeps"], "sg_stable": s["stable"],
                   "sg_capped": s["capped"], "sg_phi_bulk": s["phi_bulk"], "sg_zstar_bulk": s["zstar_bulk"],
                   "sg_solver_s": s["nlgs_s"], "sg_ke_wall": ske["wall"], "sg_ke_steps": ske["steps"],
                   "sg_ke_stable": ske["stable"]}
            for k, v in lam.items():
                row["lmp_" + k] = v
            rows.append(row)
            print(json.dumps(row), flush=True)
    with open(os.path.join(args.out, "contact_solver_vs_lammps.csv"), "w", newline="") as f:
        keys = sorted({k for r in rows for k in r})
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    fmt = lambda x, p=1: "-" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{p}f}"
    with open(os.path.join(args.out, "contact_solver_vs_lammps.md"), "w") as f:
        f.write("| N | mu | softgrains s (steps, sweeps/step) | bulk phi | bulk Z* | LAMMPS s, phi stop (steps) | LAMMPS phi, Z* "
                "| LAMMPS s, KE stop | LAMMPS phi, Z* | LAMMPS / softgrains, phi stop | LAMMPS / softgrains, KE stop |\n"
                "|---|---|---|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            rp = r.get("lmp_wall_phi") / r["sg_wall"] if r.get("lmp_wall_phi") else None
            rk = r.get("lmp_wall_ke") / r["sg_wall"] if r.get("lmp_wall_ke") and r.get("lmp_stopped_ke") else None
            f.write(f"| {r['N']} | {r['mu']:g} | {fmt(r['sg_wall'], 2)} ({r['sg_steps']}, {fmt(r['sg_sweeps'], 0)})"
                    f"{'' if r['sg_stable'] else ' NOT STABLE'} | {fmt(r['sg_phi_bulk'], 4)} | {fmt(r['sg_zstar_bulk'], 3)} "
                    f"| {fmt(r.get('lmp_wall_phi'), 1)} ({r.get('lmp_steps_phi', '-')}) "
                    f"| {fmt(r.get('lmp_phi_phi'), 4)}, {fmt(r.get('lmp_zstar_phi'), 3)} "
                    f"| {fmt(r.get('lmp_wall_ke'), 1)}{'' if r.get('lmp_stopped_ke', True) else ' (no stop in 0.6 s)'} "
                    f"| {fmt(r.get('lmp_phi_ke'), 4)}, {fmt(r.get('lmp_zstar_ke'), 3)} | {fmt(rp, 1)} | {fmt(rk, 1)} |\n")
    print(open(os.path.join(args.out, "contact_solver_vs_lammps.md")).read())


if __name__ == "__main__":
    main()
