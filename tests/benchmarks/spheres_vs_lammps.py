#!/usr/bin/python3
"""Side by side with LAMMPS (Debian's lmp): the same isotropic compression-decompression cycle of
the same spheres (softgrains writes its starting gas as a LAMMPS data file), with the same law,
time step, skin and box path, in softgrains and in LAMMPS, one process each (--np 1,2: also
under mpirun with 2 processes, both codes; one thread per process).

Laws: 'hooke' = softgrains' linear spring-dashpot with effective-mass damping against LAMMPS
gran/hooke/history; 'hertz' = softgrains' Hertz-Mindlin with Tsuji damping against LAMMPS
pair_style granular hertz/material + tangential mindlin + damping tsuji. Rotational background
damping is off in both (LAMMPS 2021 has no fix viscous for rotation); translational: fix viscous.

Writes <out>/spheres_vs_lammps.md (the table docs/performance.md quotes) and
<out>/<law>/{softgrains,lammps}/ with both curves (pv.csv). Timings are medians of --repeats runs
each, back to back on this machine.
"""
import argparse, json, math, os, re, statistics, subprocess, sys, time

ap = argparse.ArgumentParser()
ap.add_argument("--softgrains", required=True)
ap.add_argument("--lmp", default="lmp")
ap.add_argument("--out", required=True)
ap.add_argument("--case", default=os.path.join(os.path.dirname(__file__), "..", "..", "cases", "spheres", "isotropic_cycle.prm"))
ap.add_argument("--n", type=int, default=2000)
ap.add_argument("--half-period", type=float, default=0.05)
ap.add_argument("--friction", type=float, default=0.5)
ap.add_argument("--laws", default="hooke,hertz")
ap.add_argument("--repeats", type=int, default=3)
ap.add_argument("--np", default="1", help="process counts, e.g. 1,2")
a = ap.parse_args()
MPIRUN = ["mpirun", "--allow-run-as-root", "--oversubscribe", "--bind-to", "none", "-x", "OMP_NUM_THREADS=1"]
def launcher(np):
    return [] if np == 1 else MPIRUN + ["-np", str(np)]
os.makedirs(a.out, exist_ok=True)

R, RHO = 1e-3, 2000.0
KN, KT_RATIO = 1e4, 0.2
GAMMA_N_PER_MASS, GAMMA_T_PER_MASS = 2400.0, 480.0  # ~ Göncü's 1e-2 / 2e-3 kg/s over m_eff of two mean spheres
E, NU, REST = 5e7, 0.3, 0.7
VISCOUS = 1e-3  # kg/s

def sg_settings(law):
    s = [f"Spheres/Number of spheres={a.n}", "Spheres/Write LAMMPS data=true",
         f"Isotropic cycle/Half period={a.half_period}", f"Materials/Grain friction={a.friction}",
         f"DEM/Translational damping={VISCOUS}", "DEM/Rotational damping=0", "Output/Progress interval=0"]
    if law == "hooke":
        s += ["Contact laws/Law=linear spring-dashpot", "Contact laws/Linear spring-dashpot/Damping=effective mass",
              f"Contact laws/Linear spring-dashpot/Normal stiffness={KN}",
              f"Contact laws/Linear spring-dashpot/Tangential stiffness ratio={KT_RATIO}",
              f"Contact laws/Linear spring-dashpot/Normal damping={GAMMA_N_PER_MASS}",
              f"Contact laws/Linear spring-dashpot/Tangential damping={GAMMA_T_PER_MASS}"]
    else:
        s += ["Contact laws/Law=Hertz-Mindlin", f"Contact laws/Hertz-Mindlin/Young modulus={E}",
              f"Contact laws/Hertz-Mindlin/Poisson ratio={NU}", f"Contact laws/Hertz-Mindlin/Restitution coefficient={REST}",
              "Contact laws/Hertz-Mindlin/Restitution damping=tsuji", "Contact laws/Hertz-Mindlin/Tangential damping ratio=1",
              "Contact laws/Hertz-Mindlin/Reference impact velocity=1"]
    return s

def run_softgrains(law, d, np=1):
    cmd = launcher(np) + [a.softgrains, a.case, "--set", f"Output/Directory={d}", "--set", "Output/Plots=false"]
    for s in sg_settings(law):
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(d, "summary.json")) as f:
        return json.load(f)

def read_sg_curve(d):
    rows = []
    with open(os.path.join(d, "cycle.csv")) as f:
        head = f.readline().strip().split(",")
        for line in f:
            v = line.strip().split(",")
            r = dict(zip(head, v))
            if r["phase"] in ("compression", "decompression"):
                rows.append((r["phase"], float(r["volume_fraction"]), float(r["pressure"]), float(r["Z"])))
    return rows

def lammps_input(law, summary, d):
    dt, skin, Vs = summary["time_step"], summary["skin"], summary["solid_volume"]
    lines = ["units si", "atom_style sphere", "dimension 3", "boundary p p p", "newton off", "comm_modify vel yes",
             f"read_data {os.path.join(d, '..', 'softgrains', 'initial.data')}",
             f"neighbor {skin} bin", "neigh_modify delay 0 every 1 check yes",
             f"timestep {dt}"]
    if law == "hooke":
        lines.append(f"pair_style gran/hooke/history {KN} {KN * KT_RATIO} {GAMMA_N_PER_MASS} {GAMMA_T_PER_MASS} {a.friction} 1")
        lines.append("pair_coeff * *")
    else:
        lines.append("pair_style granular")
        lines.append(f"pair_coeff * * hertz/material {E} {REST} {NU} tangential mindlin NULL 1.0 {a.friction} damping tsuji")
    lines += ["fix integrate all nve/sphere", f"fix drag all viscous {VISCOUS}",
              "compute pv all pressure NULL virial", "compute cn all contact/atom", "compute nc all reduce sum c_cn",
              f"variable vf equal {Vs}/vol", "thermo_style custom step time v_vf c_pv c_nc", "thermo_modify norm no flush yes"]
    every = 0
    for leg in summary["legs"]:
        n, T = leg["steps"], leg["duration"]
        a0, a1 = leg["side_from"], leg["side_to"]
        recorded = leg["phase"] in ("compression", "decompression")
        every = max(1, n // 200) if recorded else max(1, n // 4)
        lines.append(f"thermo {every}")
        lines.append(f"print 'LEG {leg['phase']}'")
        if a1 != a0:
            lines.append(f"variable dL{len(lines)} equal ({a1}-{a0})*0.5*(1-cos(PI*elapsed*dt/{T}))")
            lines.append(f"variable rL{len(lines) - 1} equal ({a1}-{a0})*0.5*PI/{T}*sin(PI*elapsed*dt/{T})")
            k = len(lines) - 2
            lines.append(f"fix deform all deform 1 x variable v_dL{k} v_rL{k} y variable v_dL{k} v_rL{k} z variable v_dL{k} v_rL{k} remap x")
            lines.append(f"run {n}")
            lines.append("unfix deform")
        else:
            lines.append(f"run {n}")
    return "\n".join(lines) + "\n"

def run_lammps(law, summary, d, np=1):
    os.makedirs(d, exist_ok=True)
    inp = os.path.join(d, "in.cycle")
    with open(inp, "w") as f:
        f.write(lammps_input(law, summary, d))
    log = os.path.join(d, "log.lammps")
    subprocess.run(launcher(np) + [a.lmp, "-in", inp, "-log", log, "-screen", "none", "-nocite"], check=True, cwd=d)
    rows, loop, phase, reading = [], {}, None, False
    with open(log) as f:
        for line in f:
            m = re.match(r"^LEG (\w+)", line)
            if m:
                phase = m.group(1)
                continue
            if line.startswith("   Step") or line.startswith("Step"):
                reading = True
                continue
            m = re.match(r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps with (\d+) atoms", line)
            if m:
                reading = False
                loop[phase] = (float(m.group(1)), int(m.group(2)), int(m.group(3)))
                continue
            if reading and phase in ("compression", "decompression"):
                v = line.split()
                try:
                    rows.append((phase, float(v[2]), float(v[3]), 2.0 * float(v[4]) / summary["n_spheres"]))
                except (ValueError, IndexError):
                    pass
    return rows, loop

def interp(branch, v):
    """P at volume fraction v on a branch of (v, P) rows (monotone in v)."""
    pts = sorted((r[1], r[2]) for r in branch)
    for (v0, p0), (v1, p1) in zip(pts, pts[1:]):
        if v0 <= v <= v1 and v1 > v0:
            return p0 + (p1 - p0) * (v - v0) / (v1 - v0)
    return float("nan")

report = ["| law | spheres | processes | steps | softgrains us/particle-step | LAMMPS us/particle-step | LAMMPS / softgrains | "
          "decompression P, median abs. difference (P > 1 % of max) | v_c softgrains / LAMMPS |", "|" + "---|" * 9]
for law in a.laws.split(","):
  for np in [int(x) for x in a.np.split(",")]:
    base = os.path.join(a.out, law if np == 1 else "%s_np%d" % (law, np))
    sg_times, lmp_times = [], []
    for k in range(a.repeats):
        s = run_softgrains(law, os.path.join(base, "softgrains"), np)
        steps = sum(l["steps"] for l in s["legs"] if l["phase"] in ("compression", "decompression"))
        sg_times.append(s["wall_time"]["cycle"] / (steps * s["n_spheres"]))
        lr, loop = run_lammps(law, s, os.path.join(base, "lammps"), np)
        t = sum(loop[p][0] for p in ("compression", "decompression"))
        n = sum(loop[p][1] for p in ("compression", "decompression"))
        lmp_times.append(t / (n * s["n_spheres"]))
    sr = read_sg_curve(os.path.join(base, "softgrains"))
    with open(os.path.join(base, "lammps", "pv.csv"), "w") as f:
        f.write("phase,volume_fraction,pressure,Z\n" + "".join(f"{p},{v},{P},{z}\n" for p, v, P, z in lr))
    sd = [r for r in sr if r[0] == "decompression"]
    ld = [r for r in lr if r[0] == "decompression"]
    pmax = max(r[2] for r in sd)
    diffs = []
    for r in sd:
        if r[2] > 0.01 * pmax:
            q = interp(ld, r[1])
            if math.isfinite(q):
                diffs.append(abs(q - r[2]) / r[2])
    def vc(branch):  # the loosest decompression state with P above 1e-4 of the maximum
        jammed = [r[1] for r in branch if r[2] > 1e-4 * pmax]
        return min(jammed) if jammed else float("nan")
    ts, tl = statistics.median(sg_times), statistics.median(lmp_times)
    report.append(f"| {law} | {s['n_spheres']} | {np} | {steps} | {ts * 1e6:.3f} | {tl * 1e6:.3f} | {tl / ts:.1f} | "
                  f"{100 * statistics.median(diffs):.1f} % ({len(diffs)} states) | {vc(sd):.4f} / {vc(ld):.4f} |")
    print(report[-1], flush=True)
with open(os.path.join(a.out, "spheres_vs_lammps.md"), "w") as f:
    f.write("\n".join(report) + "\n")
print("\n".join(report))
