#!/usr/bin/python3
"""A SIGTERM or SIGINT at any moment of a run, from 20 ms after its start (while the libraries are
still loading) on, stops it cleanly: exit code 130 and a message, never a silent kill by the
signal (issue #22: before, the first ~0.5 s killed the run without a word). Also: the log file
is written as the run goes (its header is there while the run is still going).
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
    # From 20 ms after the start: earlier, the signal may reach the launcher while the system
    # loader maps it (about 1 ms idle, more on a loaded test machine), before any code of ours.
    for delay in (0.02, 0.05, 0.1, 0.2, 0.4, 0.8):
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
# The log is written line by line: its header is in the file while the run goes on (it stayed
# empty for minutes when buffered). A compaction of 1000 disks runs for about a minute; the
# header must appear within 30 s (the libraries load in under 1 s, more on a loaded machine).
out = os.path.join(work, "log_now")
quick = os.path.join(os.path.dirname(case), "quickstart.prm")
p = subprocess.Popen([exe, quick, "--set", "Output/Directory=" + out, "--set", "Output/Plots=false"],
                     stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
log, waited = "", 0.
while waited < 30. and p.poll() is None and "output: " + out not in log:
    time.sleep(0.25)
    waited += 0.25
    log = open(os.path.join(out, "log")).read() if os.path.exists(os.path.join(out, "log")) else ""
running = p.poll() is None
p.send_signal(signal.SIGTERM)
p.communicate(timeout=60)
print("log header after %.2f s, run still going: %s" % (waited, running))
if "output: " + out not in log or not running:
    fail.append("the log holds no header while the run goes on (%.1f s): %r" % (waited, log))
if fail:
    print("\n".join(fail))
    sys.exit(1)
print("every signal stopped the run cleanly (exit 130)")
