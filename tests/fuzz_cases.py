#!/usr/bin/python3
"""Fuzz test of the parameter-file path (issue #22): seeded mutations of the shipped cases
(deleted, duplicated and truncated lines, misspelt names, swapped values, extreme numbers,
garbage bytes, includes of the file itself, of missing files, of devices and folders), each run
with a time limit. A run that is still going at the limit gets SIGTERM and must then stop
cleanly (exit 130) within a grace period.

It fails on: any signal (a crash), a hang past the grace period, an exit code other than
0, 1, 3 (or 130 after our SIGTERM), a NaN or infinity in any CSV, JSON or HDF5 output, an input
error (exit 1) whose message does not name the file, and a stop (exit 3) without its message.

usage: fuzz_cases.py SOFTGRAINS SOURCE_DIR WORK_DIR [COUNT [SEED [SECONDS]]]
"""
import concurrent.futures
import glob
import json
import os
import random
import re
import shutil
import signal
import subprocess
import sys

exe, src, work = [os.path.abspath(a) for a in sys.argv[1:4]]
count = int(sys.argv[4]) if len(sys.argv) > 4 else 300
seed = int(sys.argv[5]) if len(sys.argv) > 5 else 22
limit = float(sys.argv[6]) if len(sys.argv) > 6 else 2.0
grace = 20.0

shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
cases = sorted(glob.glob(os.path.join(src, "cases", "**", "*.prm"), recursive=True))
texts = {c: open(c, "rb").read() for c in cases}

EXTREME = ["0", "-1", "-0", "1e308", "1e309", "-1e308", "1e-320", "4.9e-324", "2.2e-308", "nan", "inf", "-inf",
           "2147483647", "2147483648", "4294967296", "99999999999999999999", "1e9", "", " ", "abc", "1,2,3",
           "0x10", "1e", "--1", "0.5, 0.4", "1e-5, 1e-5", "true", "3.", ".5", "1 2", "\\", "#", "=", "é",
           "x" * 3000]


def lines_of(b):
    return b.split(b"\n")


def mutate(rng, text, path):
    ls = lines_of(text)
    kind = rng.choice(["delete", "duplicate", "misspell", "swap", "extreme", "garbage", "include", "truncate",
                       "end", "selection"])
    sets = [i for i, l in enumerate(ls) if l.strip().startswith(b"set ")]
    if kind == "delete" and ls:
        del ls[rng.randrange(len(ls))]
    elif kind == "duplicate" and ls:
        i = rng.randrange(len(ls))
        ls.insert(rng.randrange(len(ls) + 1), ls[i])
    elif kind == "misspell":
        named = [i for i, l in enumerate(ls) if l.strip().startswith((b"set ", b"subsection "))]
        if named:
            i = rng.choice(named)
            l = bytearray(ls[i])
            start = l.index(b"set ") + 4 if b"set " in l else l.index(b"subsection ") + 11
            end = l.find(b"=") if b"=" in l else len(l)
            if end - start > 2:
                j = rng.randrange(start, end - 1)
                op = rng.randrange(3)
                if op == 0:
                    l[j], l[j + 1] = l[j + 1], l[j]
                elif op == 1:
                    del l[j]
                else:
                    l.insert(j, rng.choice(b"aeiouxz"))
            ls[i] = bytes(l)
    elif kind == "swap" and len(sets) > 1:
        i, j = rng.sample(sets, 2)
        vi, vj = ls[i].split(b"=", 1)[1], ls[j].split(b"=", 1)[1]
        ls[i] = ls[i].split(b"=", 1)[0] + b"=" + vj
        ls[j] = ls[j].split(b"=", 1)[0] + b"=" + vi
    elif kind == "extreme" and sets:
        i = rng.choice(sets)
        ls[i] = ls[i].split(b"=", 1)[0] + b"= " + rng.choice(EXTREME).encode()
    elif kind == "garbage":
        b = bytearray(b"\n".join(ls))
        for _ in range(rng.randint(1, 4)):
            b.insert(rng.randrange(len(b) + 1), rng.randrange(256))
        return bytes(b)
    elif kind == "include":
        target = rng.choice([os.path.basename(path), path, "missing.prm", "/dev/zero", "/dev/null", "/etc",
                             "/proc/self/mem", os.path.join(src, "cases", "quickstart.prm"), "x" * 300])
        ls.insert(rng.randrange(len(ls) + 1), b"include " + target.encode())
    elif kind == "truncate":
        b = b"\n".join(ls)
        return b[: rng.randrange(len(b) + 1)]
    elif kind == "end":
        ends = [i for i, l in enumerate(ls) if l.strip() in (b"end", b"END")]
        if ends:
            del ls[rng.choice(ends)]
        else:
            ls.insert(rng.randrange(len(ls) + 1), b"end")
    elif kind == "selection":
        sel = [i for i in sets if re.search(rb"(Driver|Grain model|Control|Size distribution|Preparation|Iteration matrix)", ls[i])]
        if sel:
            i = rng.choice(sel)
            ls[i] = ls[i].split(b"=", 1)[0] + b"= " + rng.choice([b"rigid", b"deformable", b"compaction", b"calibration",
                                                                  b"strain", b"pressure", b"bidisperse", b"none", b"x"])
    return b"\n".join(ls)


def nonfinite_in(folder):
    bad = []
    for f in glob.glob(os.path.join(folder, "**", "*"), recursive=True):
        if f.endswith((".csv", ".json")) and os.path.isfile(f):
            text = open(f, errors="replace").read()
            if re.search(r"(?i)(?<![a-z_])(nan|inf|infinity)(?![a-z_])", text):
                bad.append(f)
            if f.endswith(".json"):
                try:
                    json.loads(text)
                except ValueError as e:
                    bad.append("%s: not JSON: %s" % (f, e))
        elif f.endswith(".h5"):
            import h5py
            import numpy as np
            try:
                with h5py.File(f, "r") as h5:
                    def visit(name, obj):
                        if isinstance(obj, h5py.Dataset) and obj.dtype.kind == "f" and not np.all(np.isfinite(obj[()])):
                            bad.append("%s:%s" % (f, name))
                    h5.visititems(visit)
            except OSError as e:
                bad.append("%s: unreadable: %s" % (f, e))
    return bad


def one(k):
    rng = random.Random(seed * 100003 + k)
    case = rng.choice(cases)
    d = os.path.join(work, "m%03d" % k)
    os.makedirs(d)
    for data in glob.glob(os.path.join(os.path.dirname(case), "*.txt")):  # a case's positions file
        shutil.copy(data, d)
    prm = os.path.join(d, "case.prm")
    text = texts[case]
    for _ in range(rng.randint(1, 3)):
        text = mutate(rng, text, prm)
    with open(prm, "wb") as f:
        f.write(text)
    out = os.path.join(d, "run")
    p = subprocess.Popen([exe, prm, "--set", "Output/Directory=" + out, "--set", "Output/Plots=false"],
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, cwd=d)
    terminated = False
    try:
        _, err = p.communicate(timeout=limit)
    except subprocess.TimeoutExpired:
        terminated = True
        p.send_signal(signal.SIGTERM)
        try:
            _, err = p.communicate(timeout=grace)
        except subprocess.TimeoutExpired:
            p.kill()
            p.communicate()
            return "m%03d (%s): hangs: no exit %.0f s after SIGTERM" % (k, os.path.basename(case), grace)
    err = err.decode(errors="replace")
    rc = p.returncode
    name = "m%03d (%s, exit %d)" % (k, os.path.relpath(case, src), rc)
    problems = []
    if rc < 0:
        problems.append("killed by signal %d" % -rc)
    elif rc not in (0, 1, 3) and not (terminated and rc == 130):
        problems.append("exit code %d" % rc)
    if rc == 1 and not re.search(r"\.prm\b", err):
        problems.append("the message does not name the file")
    if rc == 3 and "softgrains: stopped:" not in err:
        problems.append("exit 3 without a 'stopped:' message")
    problems += ["not finite or unreadable: " + b for b in nonfinite_in(out)]
    shutil.rmtree(d, ignore_errors=True)
    codes[rc] = codes.get(rc, 0) + 1
    if problems:
        return name + ": " + "; ".join(problems) + "\n    stderr: " + err.strip()[-600:]
    return None


codes = {}
with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
    results = list(pool.map(one, range(count)))
failures = [r for r in results if r]
print("%d mutations of %d cases (seed %d, %.1f s each at most): %d failures; exit codes %s" % (
    count, len(cases), seed, limit, len(failures), ", ".join("%d: %d runs" % kv for kv in sorted(codes.items()))))
for f in failures:
    print(f)
sys.exit(1 if failures else 0)
