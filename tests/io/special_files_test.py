#!/usr/bin/env python3
"""Issue 34: a recording that is not a regular file, or whose name holds a NUL byte, is refused
in roughvib's words, on the command line and in a campaign, without blocking on a FIFO.

usage: special_files_test.py ROUGHVIB SOURCE_DIR WORKDIR
Before: a FIFO or device named in campaign.json was "no such file"; a NUL in a file name cut the
message at the NUL ("a" instead of "a\\x00b.csv").
"""
import json
import os
import shutil
import stat
import subprocess
import sys

roughvib, src, work = sys.argv[1], sys.argv[2], sys.argv[3]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
failures = []
fifo = os.path.join(work, "pipe.csv")
os.mkfifo(fifo)


def check(label, args, wanted):
    """Exit 2 within 10 s (a FIFO opened for reading would block for ever), one line holding
    every string of `wanted`, no "no such file"."""
    try:
        p = subprocess.run([roughvib] + args, capture_output=True, text=True, timeout=10)
    except subprocess.TimeoutExpired:
        failures.append(f"{label}: blocked (no end in 10 s)")
        return
    lines = p.stderr.strip().splitlines()
    if p.returncode != 2 or len(lines) != 1:
        failures.append(f"{label}: exit {p.returncode}, {len(lines)} lines: {p.stderr[-300:]!r}")
        return
    missing = [w for w in wanted if w not in lines[0]]
    if missing or "no such file" in lines[0]:
        failures.append(f"{label}: {missing} not in {lines[0]!r}")
    else:
        print(f"ok {label}: {lines[0]}")


# On the command line.
check("info FIFO", ["info", fifo], [fifo, "is a FIFO (named pipe), not a regular file"])
check("import FIFO", ["import", fifo, "-o", os.path.join(work, "x.h5")], [fifo, "is a FIFO"])
check("info /dev/null", ["info", "/dev/null"], ["/dev/null", "is a character device, not a regular file"])

# In a campaign: the first recording replaced by each, named inside the campaign folder (so
# that no rule about paths outside it comes first).
camp = os.path.join(work, "campaign")
shutil.copytree(os.path.join(src, "examples", "campaign-sp400"), camp,
                ignore=shutil.ignore_patterns("analysis", "cache"))
os.mkfifo(os.path.join(camp, "pipe.csv"))
cases = [("campaign FIFO", "pipe.csv", ["recordings[0].file", "pipe.csv",
                                         "is a FIFO (named pipe), not a regular file"]),
         # json.dump writes the NUL as \u0000; the message shows it escaped, and what follows.
         ("campaign NUL in a name", "a\u0000b.csv", ["recordings[0].file", "a\\x00b.csv", "NUL byte"])]
try:  # a character device like /dev/null inside the folder: root only
    os.mknod(os.path.join(camp, "null.csv"), 0o666 | stat.S_IFCHR, os.makedev(1, 3))
    cases.append(("campaign character device", "null.csv",
                  ["recordings[0].file", "null.csv", "is a character device, not a regular file"]))
except PermissionError:
    print("skip the campaign's character device: mknod needs root (/dev/null above is the same check)")
manifest = os.path.join(camp, "campaign.json")
original = json.load(open(manifest))
for label, name, wanted in cases:
    m = json.loads(json.dumps(original))
    m["recordings"][0]["file"] = name
    json.dump(m, open(manifest, "w"), indent=2)
    check(label, ["analyze", camp, "-o", os.path.join(work, "out"), "--no-cache"], wanted)

if failures:
    print("FAIL:\n  " + "\n  ".join(failures))
    sys.exit(1)
