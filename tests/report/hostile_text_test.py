#!/usr/bin/env python3
"""Issue 34 items 7 and 9: hostile names reach neither the terminal nor the page raw; CSV text
cells cannot start a formula; a huge campaign name does not multiply the outputs.

usage: hostile_text_test.py ROUGHVIB WORKDIR

A campaign of four CSV recordings (numpy: a roughness tone at 800 F / v_s Hz and noise) whose
file names hold ESC [31m, BEL and U+202E (RIGHT-TO-LEFT OVERRIDE) and start with "=1+2", whose
channel heading holds ESC and BEL, and whose campaign name holds ESC, BEL, U+202E and U+2066.
(A NUL byte makes a CSV file binary: the importer refuses it, and that message is checked.)
Checked:
- `analyze` stdout and stderr, `info` stdout: valid UTF-8 with no C0 control but the newline, no
  DEL, no C1 control, no bidi control; the escaped forms \\x1b[31m, \\x07 and \\u202e shown;
- report.html: the same (the DOM would show the escapes: nothing acts or reorders);
- peaks.csv and series.csv: the file cells start with "'=" (OWASP's guard), read back by the csv
  module; every number column still a number (no quote added to "-0.5"-like cells);
- summary.json keeps the exact names (JSON escapes them; machine output keeps the user's text);
- a 5 MB campaign name: summary.json's name cut to at most 4096 bytes with a warning, and every
  output within 100 KB of the same campaign's outputs with a short name (before: each output held
  the name several times: 5 copies in summary.json, 9 in results.h5, 2 in report.html).
"""
import csv
import json
import os
import re
import shutil
import subprocess
import sys

import numpy as np

roughvib, work = sys.argv[1], sys.argv[2]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)

errors = []


def fail(msg):
    errors.append(msg)
    print("FAIL:", msg)


ESC_NAME = "\x1b[31m\x07\u202e"
fs, n = 10000.0, 20000
points = [(0.3, 16.0), (0.45, 16.0), (0.6, 16.0), (0.75, 16.0)]
rng = np.random.default_rng(34)
t = np.arange(n) / fs
files = [f"=1+2 rec{i} {ESC_NAME}.csv" for i in range(len(points))]
heading = b"acc\x1b[31m\x07x (m/s^2)"  # ESC and BEL in the channel's name
campaign_name = "lab \x1b[31mred\x07 \u202edrow \u2066iso"


def make_campaign(d, name):
    os.makedirs(d)
    for f, (F, v) in zip(files, points):
        x = 3 * np.sin(2 * np.pi * 800 * F / v * t) + 0.1 * rng.standard_normal(n)
        with open(os.path.join(d, f), "wb") as fh:
            fh.write(f"# load_N: {F}\n# speed_m_s: {v}\n# rate_Hz: {fs:g}\n".encode())
            fh.write(heading + b"\n")
            fh.write("".join(f"{val:.6f}\n" for val in x).encode())
    manifest = {"name": name, "slider": {"mass_kg": 0.002, "width_m": 0.0109, "kl": 0.2, "kr": 0.25},
                "recordings": [{"file": f} for f in files],
                "analysis": {"band_lo_Hz": 5, "band_hi_Hz": 100}, "simulate": {"enabled": False}}
    with open(os.path.join(d, "campaign.json"), "w") as fh:
        json.dump(manifest, fh)


def analyze(d):
    p = subprocess.run([roughvib, "analyze", d, "-o", os.path.join(d, "analysis")],
                       capture_output=True, timeout=600)
    if p.returncode != 0:
        print(p.stderr.decode(errors="replace")[:2000])
        sys.exit(f"FAIL: analyze {d} exited {p.returncode}")
    return p.stdout, p.stderr


# C0 controls but the newline, DEL, C1 controls, bidi controls and line/paragraph separators.
FORBIDDEN = re.compile("[\x00-\x09\x0b-\x1f\x7f\x80-\x9f\u061c\u200e\u200f\u202a-\u202e"
                       "\u2066-\u2069\u2028\u2029]")


def check_printable(what, data, escapes=("\\x1b[31m", "\\x07", "\\u202e")):
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        fail(f"{what}: not valid UTF-8 ({e})")
        return ""
    m = FORBIDDEN.search(text)
    if m:
        fail(f"{what}: raw U+{ord(m.group()):04X} at {m.start()}: {text[max(0, m.start() - 60):m.start() + 20]!r}")
    for e in escapes:
        if e not in text:
            fail(f"{what}: the escaped form {e} is not shown")
    return text


d = os.path.join(work, "hostile")
make_campaign(d, campaign_name)
out, err = analyze(d)
check_printable("analyze stdout", out)
check_printable("analyze stderr", err, escapes=())
out_dir = os.path.join(d, "analysis")
page = check_printable("report.html", open(os.path.join(out_dir, "report.html"), "rb").read(),
                       escapes=("\\x1b[31m", "\\x07", "\\u202e", "\\u2066"))
if "lab \\x1b[31mred\\x07 \\u202edrow \\u2066iso" not in page:
    fail("report.html: the campaign name's escaped form is not on the page")

p = subprocess.run([roughvib, "info", os.path.join(d, files[0])], capture_output=True, timeout=60)
if p.returncode != 0:
    fail(f"info exited {p.returncode}: {p.stderr[:300]!r}")
info = check_printable("info stdout", p.stdout, escapes=("\\x1b[31m", "\\x07"))
# A NUL in the heading: not a CSV file any more; the refusal names the file, escaped, on one line.
nul = os.path.join(work, f"nul {ESC_NAME}.csv")
with open(nul, "wb") as fh:
    fh.write(b"# rate_Hz: 10000\nacc\x00 (m/s^2)\n1\n2\n")
p = subprocess.run([roughvib, "info", nul], capture_output=True, timeout=60)
if p.returncode != 2 or p.stderr.count(b"\n") != 1:
    fail(f"info on a NUL heading: exit {p.returncode}, stderr {p.stderr[:300]!r} (want 2, one line)")
check_printable("info stderr (NUL heading)", p.stderr)

# The CSVs: the file cells guarded, the numbers numbers.
for name, text_cols in (("peaks.csv", {"file", "label", "unit", "quantity"}),
                        ("series.csv", {"series", "file"})):
    raw = open(os.path.join(out_dir, name), "rb").read()
    check_printable(name, raw, escapes=())
    rows = list(csv.DictReader(raw.decode("utf-8").splitlines()))
    if not rows:
        fail(f"{name}: no rows")
    for r in rows:
        if not r["file"].startswith("'=1+2 rec"):
            fail(f"{name}: file cell {r['file']!r} does not start with the guard \"'=\"")
        for k, v in r.items():
            if k in text_cols or v == "":
                continue
            if v.startswith("'"):
                fail(f"{name}: number column {k} = {v!r} got the text guard")
            try:
                float(v)
            except ValueError:
                fail(f"{name}: number column {k} = {v!r} is not a number")
        for k in text_cols - {"file"}:
            if r[k][:1] in ("=", "+", "-", "@"):
                fail(f"{name}: text cell {k} = {r[k]!r} starts a formula")
    if name == "peaks.csv" and not any(float(r["snr_dB"]) for r in rows):
        fail("peaks.csv: no snr_dB values")

summary = json.load(open(os.path.join(out_dir, "summary.json"), encoding="utf-8"))
if summary["campaign"]["name"] != campaign_name:
    fail(f"summary.json campaign.name {summary['campaign']['name']!r}: not the exact name")
got_files = sorted(os.path.basename(r["file"]) for r in summary["records"])
if got_files != sorted(files):
    fail(f"summary.json records[].file {got_files!r}: not the exact names {sorted(files)!r}")


def output_sizes(out_dir):
    return {f: os.path.getsize(os.path.join(out_dir, f))
            for f in ("report.html", "summary.json", "peaks.csv", "series.csv", "results.h5")}


# A 5 MB campaign name: the outputs stay within 100 KB of those of a short name.
short = output_sizes(out_dir)
d = os.path.join(work, "huge-name")
make_campaign(d, "N" * 5_000_000)
out, err = analyze(d)
big = output_sizes(os.path.join(d, "analysis"))
for f in short:
    if big[f] > short[f] + 100_000:
        fail(f"5 MB name: {f} is {big[f]} bytes, the short name's {short[f]}")
if len(out) + len(err) > 100_000:
    fail(f"5 MB name: analyze printed {len(out) + len(err)} bytes")
summary = json.load(open(os.path.join(d, "analysis", "summary.json"), encoding="utf-8"))
name = summary["campaign"]["name"]
if len(name.encode()) > 4096 or not name.startswith("N" * 4000) or not name.endswith("\u2026"):
    fail(f"5 MB name: summary.json's name is {len(name.encode())} bytes, ends {name[-5:]!r}")
if not any("name: 5000000 bytes long, cut" in w for w in summary["warnings"]):
    fail(f"5 MB name: no warning that the name was cut: {summary['warnings']}")
if b"name: 5000000 bytes long, cut" not in out:
    fail("5 MB name: the terminal does not say the name was cut")
print("sizes, short name:", short, "5 MB name:", big)

if errors:
    sys.exit(1)
print("OK")
