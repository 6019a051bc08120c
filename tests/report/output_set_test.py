#!/usr/bin/env python3
"""Issue 17: `analyze` replaces its five outputs as one set and never writes over an input.

usage: output_set_test.py ROUGHVIB SOURCE_DIR WORKDIR
1. A write failure half-way (the file-size limit, as a full disk fails a write: report.html, the
   largest output, cannot be written) leaves the previous five files byte-identical and no
   temporaries; before, series.csv, peaks.csv and results.h5 were already replaced.
2. `analyze C -o C` (the campaign folder itself, with a recording named results.h5) refuses
   before any work and changes nothing; `-o FILE` says the path is not a folder.
"""
import hashlib
import os
import resource
import shutil
import signal
import subprocess
import sys

roughvib, src, work = sys.argv[1], sys.argv[2], sys.argv[3]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
camp = os.path.join(work, "campaign")
shutil.copytree(os.path.join(src, "examples", "campaign-sp400"), camp,
                ignore=shutil.ignore_patterns("analysis"))
out = os.path.join(work, "out")
names = ["report.html", "summary.json", "series.csv", "peaks.csv", "results.h5"]


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def digest(folder):
    return {n: hashlib.sha256(open(os.path.join(folder, n), "rb").read()).hexdigest()
            for n in sorted(os.listdir(folder)) if not os.path.isdir(os.path.join(folder, n))}


p = subprocess.run([roughvib, "analyze", camp, "-o", out], capture_output=True, text=True, timeout=600)
if p.returncode != 0:
    fail(f"first analyze exited {p.returncode}: {p.stderr}")
for n in names:  # mark the previous set: a replaced file loses its mark
    with open(os.path.join(out, n), "ab") as f:
        f.write(b"\nprevious run\n")
before = digest(out)
limit = os.path.getsize(os.path.join(out, "report.html")) // 2


def limited():
    resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # a write past the limit fails with EFBIG


p = subprocess.run([roughvib, "analyze", camp, "-o", out], capture_output=True, text=True, timeout=600,
                   preexec_fn=limited)
if p.returncode == 0:
    fail(f"analyze under a {limit}-byte file limit succeeded")
if "report.html" not in p.stderr or "untouched" not in p.stderr:
    fail(f"the message does not name report.html and say the original is untouched: {p.stderr!r}")
after = digest(out)
if after != before:
    changed = [n for n in set(before) | set(after) if before.get(n) != after.get(n)]
    fail(f"a failed analyze changed the previous set: {changed}")
print("ok a failed write leaves the previous set byte-identical:", p.stderr.strip().splitlines()[-1][:200])

# The campaign folder as its own output, holding a recording named like an output.
rec = os.path.join(camp, "results.h5")
shutil.copy(os.path.join(camp, "rec-01-F0.3N-v16ms.h5"), rec)
manifest = os.path.join(camp, "campaign.json")
text = open(manifest).read()
open(manifest, "w").write(text.replace("rec-01-F0.3N-v16ms.h5", "results.h5", 1))
before = digest(camp)
p = subprocess.run([roughvib, "analyze", camp, "-o", camp], capture_output=True, text=True, timeout=600)
if p.returncode != 2 or "results.h5" not in p.stderr or "would be replaced" not in p.stderr:
    fail(f"analyze C -o C: exit {p.returncode}: {p.stderr!r}")
if digest(camp) != before or os.path.exists(os.path.join(camp, "cache")):
    fail("analyze C -o C changed the campaign folder")
print("ok analyze C -o C refuses:", p.stderr.strip())
a_file = os.path.join(work, "a-file")
open(a_file, "w").write("x")
p = subprocess.run([roughvib, "analyze", camp, "-o", a_file], capture_output=True, text=True, timeout=600)
if p.returncode != 2 or "exists and is not a folder" not in p.stderr or "internal error" in p.stderr:
    fail(f"analyze -o FILE: exit {p.returncode}: {p.stderr!r}")
print("ok -o FILE:", p.stderr.strip())
