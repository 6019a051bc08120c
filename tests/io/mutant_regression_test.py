#!/usr/bin/env python3
"""Mutants that the sanitizer form of issue 17's mutation run found, rebuilt from the peer files
with scripts/mutation_run.py's own deterministic generator (seed 17), each read as a user would.

usage: mutant_regression_test.py ROUGHVIB SHARED_DIR WORKDIR      (exit 77 when the peers are absent)
- scipy's little_endian.mat, mutant 25 (a bit flip inside a zlib stream): a char array whose data
  holds fewer bytes than its dimensions need was read past its end (AddressSanitizer); now that
  variable is skipped with a warning and the rest imports.
- the shipped examples/campaign-sp400/rec-03-F0.45N-v16ms.h5 with 0xfffffffe written at byte
  10966 (its mutant 0): the dataspace size of the "schema_version" attribute message becomes
  65534 in a 72-byte message, and libhdf5 read past its buffer (SIGSEGV under AddressSanitizer;
  in release where the read meets unmapped memory). Now an error in one line naming the file
  (exit 2), whether the library's probe crashes or the reader finds the damage.
- the shipped rec-06-F0.45N-v10ms.h5, mutant 26 (five bit flips): libhdf5's walk of its structure
  in the probe never ended (roughvib's own reading gives an error), and the probe outlived a
  roughvib killed by the run's time limit. Now the probe's 5 s limit ends it with exit 2 and one
  line, and no probe is left running after roughvib is killed.
"""
import os
import subprocess
import sys

roughvib, shared, work = sys.argv[1], sys.argv[2], sys.argv[3]
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
import mutation_run  # noqa: E402
import random  # noqa: E402

src = os.path.join(shared, "data", "peers", "scipy-scipy", "little_endian.mat")
if not os.path.exists(src):
    print(f"skip: {src} is absent")
    sys.exit(77)
os.makedirs(work, exist_ok=True)
mutant, how = mutation_run.mutate(open(src, "rb").read(), random.Random("17:little_endian.mat:25"))
path = os.path.join(work, "little_endian-m25.mat")
open(path, "wb").write(mutant)
p = subprocess.run([roughvib, "info", path, "--rate-Hz", "100"], capture_output=True, text=True, timeout=30)
want = "variable strings{2}: its data holds 5 bytes, its dimensions need 10245 elements of 1 bytes; skipped"
print(how)
if p.returncode != 0 or want not in p.stdout + p.stderr:
    print(f"FAIL: exit {p.returncode}: {p.stderr[:400]!r}; expected exit 0 and {want!r}")
    sys.exit(1)
print("ok:", want)

rec = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "examples", "campaign-sp400",
                   "rec-03-F0.45N-v16ms.h5")
b = bytearray(open(rec, "rb").read())
if b[10960:10968] != bytes([1, 0, 15, 0, 20, 0, 8, 0]):  # attribute message v1: name 15, type 20, space 8 bytes
    print("FAIL: the shipped rec-03 changed: byte 10966 is no longer schema_version's dataspace size; "
          "find the new offset (h5dump -p, or this test's history) and update the patch")
    sys.exit(1)
b[10966:10970] = b"\xfe\xff\xff\xff"
path = os.path.join(work, "rec-03-attribute-dataspace-size.h5")
open(path, "wb").write(b)
for command in (["info", path], ["import", path, "-o", os.path.join(work, "never.h5")]):
    p = subprocess.run([roughvib] + command, capture_output=True, text=True, timeout=30)
    lines = p.stderr.strip().splitlines()
    if p.returncode != 2 or len(lines) != 1 or path not in lines[0]:
        print(f"FAIL: {command[0]}: exit {p.returncode}, stderr {p.stderr[:600]!r}; expected exit 2 and one line naming {path}")
        sys.exit(1)
    print(f"ok: {command[0]}: {lines[0]}")

import time  # noqa: E402
rec6 = os.path.join(os.path.dirname(rec), "rec-06-F0.45N-v10ms.h5")
mutant, how = mutation_run.mutate(open(rec6, "rb").read(), random.Random("17:rec-06-F0.45N-v10ms.h5:26"))
path = os.path.join(work, "rec-06-m26.h5")
open(path, "wb").write(mutant)
t0 = time.monotonic()
p = subprocess.run([roughvib, "info", "--json", path], capture_output=True, text=True, timeout=60)
took = time.monotonic() - t0
lines = p.stderr.strip().splitlines()
print(how)
# 5 s is the probe's own limit: the bound checked here, with room for a busy machine.
if p.returncode != 2 or len(lines) != 1 or path not in lines[0] or took > 20:
    print(f"FAIL: info: exit {p.returncode} after {took:.1f} s, stderr {p.stderr[:600]!r}; expected exit 2 and one line")
    sys.exit(1)
print(f"ok: info in {took:.1f} s: {lines[0]}")
# Killed while its probe runs, roughvib leaves no probe behind (PR_SET_PDEATHSIG).
q = subprocess.Popen([roughvib, "info", path], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
time.sleep(1.0)
q.kill()
q.wait()
time.sleep(0.5)
left = []
for pid in filter(str.isdigit, os.listdir("/proc")):  # no pgrep: procps is not in every Debian
    try:
        argv = open(f"/proc/{pid}/cmdline", "rb").read().split(b"\0")
    except OSError:
        continue
    if argv[0].endswith(b"roughvib-hdf5-probe") and path.encode() in argv:
        left.append(int(pid))
if left:
    for pid in left:
        os.kill(pid, 9)
    print(f"FAIL: a probe outlived the killed roughvib: pids {left}")
    sys.exit(1)
print("ok: no probe left after roughvib was killed")
