#!/usr/bin/env python3
"""Mutants that the sanitizer form of issue 17's mutation run found, rebuilt from the peer files
with scripts/mutation_run.py's own deterministic generator (seed 17), each read as a user would.

usage: mutant_regression_test.py ROUGHVIB SHARED_DIR WORKDIR      (exit 77 when the peers are absent)
- scipy's little_endian.mat, mutant 25 (a bit flip inside a zlib stream): a char array whose data
  holds fewer bytes than its dimensions need was read past its end (AddressSanitizer); now that
  variable is skipped with a warning and the rest imports.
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
