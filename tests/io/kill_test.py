#!/usr/bin/env python3
"""Issue 17's kill tests: an interrupted `import` leaves no temporary file and the previous
output as it was; a temporary left by a SIGKILL is removed by the next run.

usage: kill_test.py ROUGHVIB WORKDIR
"""
import os
import shutil
import signal
import subprocess
import sys
import time

roughvib, work = sys.argv[1], sys.argv[2]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
src = os.path.join(work, "big.csv")
with open(src, "w") as f:  # 4e6 samples: about a second of import, long enough to interrupt
    f.write("# rate_Hz: 100000\ndisplacement [um]\n")
    f.writelines(f"{(k * 7919) % 1000 / 10:.2f}\n" for k in range(4_000_000))
out = os.path.join(work, "big.h5")
with open(out, "wb") as f:
    f.write(b"the previous output")  # must survive every interruption byte for byte


def temporaries():
    return [n for n in os.listdir(work) if n.startswith(".big.h5.tmp")]


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


for sig in (signal.SIGTERM, signal.SIGINT, signal.SIGKILL):
    p = subprocess.Popen([roughvib, "import", src, "-o", out], stderr=subprocess.PIPE, text=True)
    t0 = time.monotonic()
    while not temporaries():  # interrupt while the temporary is being written
        if p.poll() is not None or time.monotonic() - t0 > 30:
            fail(f"{sig.name}: import ended before its temporary appeared (exit {p.returncode})")
        time.sleep(0.002)
    p.send_signal(sig)
    _, err = p.communicate(timeout=30)
    if p.returncode != -sig:
        fail(f"{sig.name}: exit {p.returncode}, expected death by the signal; stderr {err!r}")
    if open(out, "rb").read() != b"the previous output":
        fail(f"{sig.name}: the previous output changed")
    left = temporaries()
    if sig == signal.SIGKILL:
        if not left:
            fail("SIGKILL: no temporary left to test the next run's clean-up with")
        # The next run removes the dead process's temporary (its pid no longer exists).
        q = subprocess.run([roughvib, "import", src, "-o", out], capture_output=True, text=True, timeout=60)
        if q.returncode != 0 or temporaries():
            fail(f"after SIGKILL the next run left {temporaries()} (exit {q.returncode}: {q.stderr})")
        print("ok SIGKILL: the next run removed", left)
    else:
        if left:
            fail(f"{sig.name}: left {left}")
        if "temporary files removed" not in err:
            fail(f"{sig.name}: no message on stderr: {err!r}")
        print(f"ok {sig.name}: {err.strip()}")
