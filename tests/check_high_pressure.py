#!/usr/bin/python3
"""high_pressure (issue #21): 50 frictional grains from P/E 1e-4 to 0.5 in four jumps
(tests/input/high_pressure_50.prm). Every level must end stable, without step cuts beyond
MAX_CUTS, with the contact stress balancing the applied pressure to 0.5 % (read from
compaction.csv, not from the run's own verdict), phi rising and below 1, and the run must end
with exit code 0 (an inverted element stops it with a message instead).
    /usr/bin/python3 tests/check_high_pressure.py EXE SRC OUTDIR"""
import csv
import json
import os
import subprocess
import sys

# Measured 0 cuts (2026-12-21, 15 s on the vm): the cut that the rotation mode of a pre-stressed
# grain forces (docs/design.md, "K^ must be positive definite") is what this guards against.
# Two are allowed for paths that differ in the last bits across compilers.
MAX_CUTS = 2

exe, src, out = sys.argv[1:4]
prm = os.path.join(src, "tests", "input", "high_pressure_50.prm")
r = subprocess.run([exe, prm, "--set", "Output/Directory=" + out, "--set", "Threads=1"],
                   stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def fail(msg):
    print(r.stdout[-3000:])
    print("check_high_pressure: " + msg)
    sys.exit(1)


if r.returncode != 0:
    fail("exit code %d" % r.returncode)
summary = json.load(open(os.path.join(out, "summary.json")))
rows = list(csv.DictReader(open(os.path.join(out, "compaction.csv"))))
if len(rows) != 5:
    fail("%d states, expected 5" % len(rows))
if summary["step_cuts"] > MAX_CUTS:
    fail("%d step cuts, at most %d expected" % (summary["step_cuts"], MAX_CUTS))
phi_prev = 0.
for row in rows:
    P, phi, ratio = float(row["P_over_E"]), float(row["phi"]), float(row["P_sigma_over_P"])
    if row["stable"] not in ("1", "true", "True"):
        fail("P/E %g not stable" % P)
    if abs(ratio - 1.) > 5e-3:
        fail("P/E %g: P_sigma/P = %.5f, not within 0.5 %%" % (P, ratio))
    if not phi_prev < phi < 1.:
        fail("P/E %g: phi %.5f after %.5f (must rise and stay below 1)" % (P, phi, phi_prev))
    phi_prev = phi
print("check_high_pressure: %d steps, %d step cuts, phi %s, P_sigma/P %s" % (
    summary["steps"], summary["step_cuts"], " ".join("%.4f" % float(x["phi"]) for x in rows),
    " ".join("%.4f" % float(x["P_sigma_over_P"]) for x in rows)))
