#!/usr/bin/python3
"""A SIGTERM or SIGINT at any moment of a run, from its first milliseconds (while the libraries are
still loading) on, stops it cleanly: exit code 130 and a message, never a silent kill by the
signal (issue #22: before, the first ~0.5 s killed the run without a word). Also: the log file
is written as the run goes (its header is there two seconds in).
usage: check_early_signal.py SOFTGRAINS CASE.prm WORK_DIR"""
import os
import shutil
import signal
import subprocess
import sys
import time

exe, case, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
fail = []
for sig in (signal.SIGTERM, signal.SIGINT):
    # From 5 ms after the start: earlier, the signal reaches the launcher itself while the system
    # loader maps it (about 1 ms), before any code of ours runs.
    for delay in (0.005, 0.02, 0.05, 0.1, 0.2, 0.4, 0.8):
        out = os.path.join(work, "%s_%g" % (sig.name, delay))
        p = subprocess.Popen([exe, case, "--set", "Output/Directory=" + out, "--set", "Output/Plots=false"],
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        time.sleep(delay)
        p.send_signal(sig)
        try:
            _, err = p.communicate(timeout=60)
        except subprocess.TimeoutExpired:
            p.kill()
            fail.append("%s after %g s: no exit within 60 s" % (sig.name, delay))
            continue
        last = err.strip().splitlines()[0] if err.strip() else ""
        print("%s after %g s: exit %d: %s" % (sig.name, delay, p.returncode, last[:110]))
        if p.returncode != 130 or "interrupted" not in err:
            fail.append("%s after %g s: exit %d, stderr %r" % (sig.name, delay, p.returncode, err[-300:]))
# The log is written line by line: two seconds into a run its header is in the file (it stayed
# empty for minutes when buffered).
out = os.path.join(work, "log_now")
p = subprocess.Popen([exe, case, "--set", "Output/Directory=" + out, "--set", "Output/Plots=false"],
                     stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
time.sleep(2.0)
log = open(os.path.join(out, "log")).read() if os.path.exists(os.path.join(out, "log")) else ""
p.send_signal(signal.SIGTERM)
p.communicate(timeout=60)
print("log after 2 s: %d lines" % len(log.splitlines()))
if "output: " + out not in log:
    fail.append("the log holds no header 2 s into the run: %r" % log)
if fail:
    print("\n".join(fail))
    sys.exit(1)
print("every signal stopped the run cleanly (exit 130)")
