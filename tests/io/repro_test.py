#!/usr/bin/env python3
"""Issue 17's reproducers: damaged files that crashed or hung an importer end quickly with a
clear one-line error.

usage: repro_test.py ROUGHVIB SHARED_DIR WORKDIR
Each case runs `info` and `import` under a 5 s limit: exit code 2, one line on stderr naming the
file as the user gave it, no library error stack (HDF5-DIAG, "#000"), nothing written. The seven
MAT mutants are rebuilt from the peer files with the repro folder's apply_patches.py. Exits 77
(skip) when ../shared/data/repro is absent.
"""
import os
import shutil
import subprocess
import sys

roughvib, shared, work = sys.argv[1], sys.argv[2], sys.argv[3]
repro = os.path.join(shared, "data", "repro")
if not os.path.isdir(repro):
    print(f"skip: {repro} is absent")
    sys.exit(77)
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
failures = []


def check(path, args, expect):
    out = os.path.join(work, "out.h5")
    cmd = [roughvib] + args[:1] + [path] + args[1:] + (["-o", out] if args[0] == "import" else [])
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=5)
    except subprocess.TimeoutExpired:
        failures.append(f"{cmd}: still running after 5 s")
        return
    lines = p.stderr.strip().splitlines()
    bad = []
    if p.returncode != 2:
        bad.append(f"exit {p.returncode} (signal {-p.returncode})" if p.returncode < 0 else f"exit {p.returncode}")
    if len(lines) != 1 or not lines[0].startswith("roughvib: error: " + path + ":"):
        bad.append(f"stderr is not one line naming {path}: {p.stderr[:400]!r}")
    if "HDF5-DIAG" in p.stderr or "#000" in p.stderr or "matio:" in p.stderr:
        bad.append("a library error stack in the message")
    if expect not in p.stderr:
        bad.append(f"message lacks {expect!r}: {p.stderr[:300]!r}")
    if os.path.exists(out):
        bad.append("an output was written")
        os.remove(out)
    if bad:
        failures.append(f"{' '.join(cmd)}: " + "; ".join(bad))
    else:
        print("ok", " ".join(cmd[1:3]), "->", lines[0][:160])


gcol = os.path.join(repro, "hdf5-record-gcol-segv.h5")
tdms = os.path.join(repro, "tdms-denormal-wf_increment-inf-rate.tdms")
for verb in (["info"], ["import"]):
    check(gcol, verb, "global heap collection at byte 22809: object 1: size 18446744069414584332")
    check(tdms, verb, "property 'wf_increment'")
# The one-column CSV headed "displacement [um]" now imports (it failed with "expected 2 fields").
csv = os.path.join(repro, "csv-one-column-unit-heading.csv")
p = subprocess.run([roughvib, "info", csv], capture_output=True, text=True, timeout=5)
if p.returncode != 0 or "displacement" not in p.stdout:
    failures.append(f"info {csv}: exit {p.returncode}: {p.stderr}")
# The MAT mutants: thousands of variables become more channels than a record holds.
mats = os.path.join(work, "mat")
subprocess.run([sys.executable, os.path.join(repro, "apply_patches.py"), os.path.join(shared, "data", "peers"), mats],
               check=True, capture_output=True)
for name in sorted(os.listdir(mats)):
    check(os.path.join(mats, name), ["import", "--rate-Hz", "1000"], "a record holds at most 1024")
# asammdf's ASAP2 demo: one -Inf in a channel nobody asked for no longer blocks the file; asked
# for, that channel says why it cannot be read.
asap = os.path.join(shared, "data", "peers", "danielhrisca-asammdf", "ASAP2_Demo_V171.mf4")
if os.path.exists(asap):
    out = os.path.join(work, "asap.h5")
    p = subprocess.run([roughvib, "import", asap, "-o", out], capture_output=True, text=True, timeout=30)
    if p.returncode != 0 or "ASAM.M.SCALAR.UBYTE.HYPERBOLIC\": sample 2120 is -Inf" not in p.stderr \
            or "that channel is left out, the others are read" not in p.stderr:
        failures.append(f"import {asap}: exit {p.returncode}: {p.stderr[-400:]!r}")
    p = subprocess.run([roughvib, "import", asap, "-o", out, "--channel", "ASAM.M.SCALAR.UBYTE.HYPERBOLIC"],
                       capture_output=True, text=True, timeout=30)
    if p.returncode != 2 or "sample 2120 is -Inf" not in p.stderr:
        failures.append(f"import {asap} --channel HYPERBOLIC: exit {p.returncode}: {p.stderr[-300:]!r}")
    print("ok", asap)
# A FIFO is refused at once (it blocked the import forever).
fifo = os.path.join(work, "fifo.csv")
os.mkfifo(fifo)
for args in (["info", fifo], ["import", fifo, "-o", os.path.join(work, "f.h5"), "--format", "csv"]):
    try:
        p = subprocess.run([roughvib] + args, capture_output=True, text=True, timeout=5)
        if p.returncode != 2 or "is a FIFO (named pipe), not a regular file" not in p.stderr:
            failures.append(f"{args}: exit {p.returncode}: {p.stderr!r}")
    except subprocess.TimeoutExpired:
        failures.append(f"{args}: blocked on the FIFO")
if failures:
    print("FAIL:\n  " + "\n  ".join(failures))
    sys.exit(1)
