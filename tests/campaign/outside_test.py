#!/usr/bin/env python3
"""Recordings outside the campaign folder (issue 34, data_schema/campaign.md): refused with exit 2
and a message naming the manifest entry, the path as written, where it resolves and both fixes;
read with "allow_outside": true or `--allow-outside`.

usage: outside_test.py ROUGHVIB SOURCE_DIR WORK_DIR

Cases: "../" leaving the folder, an absolute path elsewhere, a symbolic link inside the folder
leading out (lexically inside), the campaign folder itself reached through a link (inside: both
sides are resolved), an absolute path into the folder (inside).
"""
import json
import os
import shutil
import subprocess
import sys

roughvib, src, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
camp, other = os.path.join(work, "camp"), os.path.join(work, "other")
os.makedirs(camp)
os.makedirs(other)
record = os.path.join(src, "tests", "io", "data", "run.csv")  # 0.45 N, 16 m/s in its header
shutil.copy(record, os.path.join(other, "run.csv"))
shutil.copy(record, os.path.join(camp, "in.csv"))
os.symlink(other, os.path.join(camp, "link"))
os.symlink(camp, os.path.join(work, "camp-link"))


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def analyze(folder, file, extra=(), manifest_extra=None):
    m = {"slider": {"mass_kg": 0.002, "kl": 0.2, "kr": 0.25}, "recordings": [{"file": file}],
         "simulate": {"enabled": False}}
    m.update(manifest_extra or {})
    with open(os.path.join(camp, "campaign.json"), "w") as f:
        json.dump(m, f)
    out = os.path.join(work, "out")
    shutil.rmtree(out, ignore_errors=True)
    return subprocess.run([roughvib, "analyze", folder, "-o", out, "--no-cache"] + list(extra),
                          capture_output=True, text=True, timeout=300)


fix = ('a recording outside it is read only when asked; move it into the folder, or add '
       '"allow_outside": true at the top level of campaign.json, or run `roughvib analyze --allow-outside`')
real_camp = os.path.realpath(camp)
cases = [
    ("../other/run.csv", f'resolves to {os.path.join(os.path.abspath(work), "other", "run.csv")}, '
                         f'outside the campaign folder {os.path.abspath(camp)}'),
    ("../../etc/passwd", "resolves to "),
    (os.path.join(other, "run.csv"), "resolves to "),
    ("/nonexistent/rec.csv", "resolves to /nonexistent/rec.csv, outside the campaign folder"),
    ("link/run.csv", f"leads through a symbolic link to {os.path.join(os.path.realpath(other), 'run.csv')}, "
                     f"outside the campaign folder"),
]
for file, why in cases:
    p = analyze(camp, file)
    msg = p.stderr.strip().splitlines()[-1] if p.stderr.strip() else ""
    want = f'campaign.json: recordings[0].file: "{file}" '
    if p.returncode != 2 or want not in msg or why not in msg or not msg.endswith(fix):
        fail(f"{file}: exit {p.returncode}, {msg!r}; expected exit 2 with {want!r}, {why!r} and the fix")
    if len(p.stderr.strip().splitlines()) != 1:
        fail(f"{file}: the message is not one line: {p.stderr!r}")
    print(f"ok {file}: refused:", msg)

# The fixes: the manifest's key, the flag. The record is read and analysed.
for label, extra, key in (("allow_outside", (), {"allow_outside": True}), ("--allow-outside", ("--allow-outside",), None)):
    for file in ("../other/run.csv", "link/run.csv"):
        p = analyze(camp, file, extra, key)
        if p.returncode != 0:
            fail(f"{file} with {label}: exit {p.returncode}: {p.stderr.strip()[-300:]}")
        with open(os.path.join(work, "out", "summary.json")) as f:
            s = json.load(f)
        if [op["file"] for op in s["operating_points"]] != [file]:
            fail(f"{file} with {label}: operating points {s['operating_points']}")
        print(f"ok {file} with {label}: analysed")

# Inside: a relative path, an absolute path into the folder, the folder reached through a link.
for folder, file in ((camp, "in.csv"), (camp, os.path.join(os.path.abspath(camp), "in.csv")),
                     (os.path.join(work, "camp-link"), "in.csv")):
    p = analyze(folder, file)
    if p.returncode != 0:
        fail(f"{folder} {file}: exit {p.returncode}: {p.stderr.strip()[-300:]}")
    print(f"ok {file} in {folder}: analysed")

# A wrong type for the key is the manifest reader's error, naming it.
p = analyze(camp, "in.csv", (), {"allow_outside": "yes"})
if p.returncode != 2 or "allow_outside" not in p.stderr:
    fail(f'"allow_outside": "yes": exit {p.returncode}: {p.stderr!r}')
print("ok a string for allow_outside:", p.stderr.strip().splitlines()[-1])
print("ok")
