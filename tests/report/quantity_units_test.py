#!/usr/bin/env python3
"""Issue 27: every vibration quantity first class in analyze's outputs; warnings given once.

usage: quantity_units_test.py ROUGHVIB WORKDIR

Three campaigns of the same four CSV recordings (the same numbers, numpy), differing only in the
unit of the column heading: an accelerometer's "acc (m/s^2)", a velocity probe's "vel (mm/s)"
(read as m/s) and a gauge's "gap (um)" (read as m). Each recording: a 3-unit roughness tone at
800 F / v_s Hz and a 6-unit structural line at 70 Hz in every recording (so each record's
strongest line is re-labelled structural: one warning per record, to be grouped).
Checked:
- report.html: the SVG <text> of every record's excerpt and spectrum names the quantity and a unit
  of its SI unit, with ticks that fit (no axis at +-5e+06); no "displacement"/"um" outside the
  displacement campaign; the excerpt figure's kind and the records' heading name the quantity.
- results.h5: /records/unit and /records/quantity, @units of /peaks/amplitude and every
  /records/rN/spectrum_amplitude; the amplitudes themselves in SI: the velocity campaign's are
  1e-3 and the displacement campaign's 1e-6 times the accelerometer's (same numbers in the files).
- summary.json records[].unit / quantity; peaks.csv's unit and quantity columns.
- the gauge range (here 0.05 m in every file's header) is kept for the displacement records only
  (cache entries' gauge_range_m).
- the per-record "strongest line ... is structural" warning: one grouped line on the terminal and
  in report.html's warnings box ("in 4 of 4 recordings (...)"), summary.json keeping all four.
"""
import csv
import html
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


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


try:
    import h5py
except ImportError:
    print("SKIP: h5py not installed (/usr/bin/python3 has it)")
    sys.exit(0)

fs, n = 10000.0, 20000
points = [(0.3, 16.0), (0.45, 16.0), (0.6, 16.0), (0.75, 16.0)]
rng = np.random.default_rng(27)
t = np.arange(n) / fs
signals = [3 * np.sin(2 * np.pi * 800 * F / v * t) + 6 * np.sin(2 * np.pi * 70 * t + 0.3)
           + 0.1 * rng.standard_normal(n) for F, v in points]

# variant: (heading, SI unit, SI value per number in the file, quantity, what the axes must say)
# The display units follow from the numbers: |x| <= 9.4 in the file's unit and a spectrum maximum
# near 6 (the structural line's amplitude, within a factor 2 for any window normalisation), both
# at least 2 in the file's own unit and below 1000, so the file's unit is the one that fits.
variants = {
    "acceleration": ("acc (m/s^2)", "m/s^2", 1.0, "m/s^2"),
    "velocity": ("vel (mm/s)", "m/s", 1e-3, "mm/s"),
    "displacement": ("gap (um)", "m", 1e-6, "um"),
}


def campaign(name, heading):
    d = os.path.join(work, name)
    os.makedirs(d)
    recs = []
    for i, ((F, v), x) in enumerate(zip(points, signals)):
        with open(os.path.join(d, f"rec{i}.csv"), "w") as fh:
            fh.write(f"# load_N: {F}\n# speed_m_s: {v}\n# rate_Hz: {fs:g}\n# gauge_range_m: 0.05\n{heading}\n")
            fh.writelines(f"{val:.6f}\n" for val in x)
        recs.append({"file": f"rec{i}.csv"})
    manifest = {"slider": {"mass_kg": 0.002, "width_m": 0.0109, "kl": 0.2, "kr": 0.25},
                "recordings": recs, "analysis": {"band_lo_Hz": 5, "band_hi_Hz": 100},
                "simulate": {"enabled": False}}
    with open(os.path.join(d, "campaign.json"), "w") as fh:
        json.dump(manifest, fh)
    out = os.path.join(d, "analysis")
    p = subprocess.run([roughvib, "analyze", d, "-o", out], capture_output=True, text=True, timeout=600)
    if p.returncode != 0:
        fail(f"{name}: analyze exited {p.returncode}: {p.stderr[:500]}")
    return out, p.stdout


def svg_texts(svg):
    return [html.unescape(re.sub(r"<[^>]+>", "", m)).strip()
            for m in re.findall(r"<text\b[^>]*>(.*?)</text>", svg, re.S)]


def numbers(texts):
    out = []
    for s in texts:
        try:
            out.append(float(s.replace("\u2212", "-")))
        except ValueError:
            pass
    return out


amplitudes = {}
for name, (heading, si, scale, shown) in variants.items():
    out, terminal = campaign(name, heading)
    page = open(os.path.join(out, "report.html")).read()
    figures = re.findall(r'<figure class="plot" data-kind="([^"]+)">(.*?)</figure>', page, re.S)
    excerpts = [body for kind, body in figures if kind == name]
    spectra = [body for kind, body in figures if kind == "spectrum"]
    if len(excerpts) != 4 or len(spectra) != 4:
        fail(f"{name}: {len(excerpts)} excerpt and {len(spectra)} spectrum figures, want 4 each "
             f"(kinds {sorted({k for k, _ in figures})})")
    for body in excerpts:
        texts = svg_texts(body)
        if f"{name} [{shown}]" not in texts or "time [ms]" not in texts:
            fail(f"{name}: excerpt axis labels {texts}")
        ticks = [abs(v) for v in numbers(texts)]
        # y ticks span the data, |x| <= 9.4 (plus 5% padding); time ticks 0..50 ms
        if not ticks or max(ticks) > 60:
            fail(f"{name}: excerpt ticks {sorted(ticks)[-5:]} do not fit {shown}")
        cap = re.search(r"<figcaption>(.*?)</figcaption>", body, re.S).group(1)
        if not cap.startswith(f"First 50 ms of the {name}."):
            fail(f"{name}: excerpt caption {cap[:80]!r}")
    for body in spectra:
        texts = svg_texts(body)
        if f"{name} amplitude [{shown}]" not in texts:
            fail(f"{name}: spectrum axis labels {texts}")
    if f"<h2>Records: {name} and amplitude spectrum</h2>" not in page:
        fail(f"{name}: no records heading naming the quantity")
    if name != "displacement":
        for bad in ["displacement", "[um]"]:
            if bad in page:
                fail(f"{name}: report.html says {bad!r}: {page[page.index(bad) - 100:page.index(bad) + 50]!r}")
    # The grouped warning: once on the terminal and once in the report, all four in summary.json.
    want = re.compile(r"in 4 of 4 recordings \(rec0\.csv, rec1\.csv, rec2\.csv, rec3\.csv\): the strongest "
                      r"line, [0-9.]+( to [0-9.]+)? Hz, is structural")
    lines = [ln for ln in terminal.splitlines() if "is structural" in ln]
    if len(lines) != 1 or not want.search(lines[0]) or not lines[0].startswith("warning: "):
        fail(f"{name}: terminal structural warnings {lines}")
    box = re.search(r'<div class="warn">(.*?)</div>', page, re.S)
    items = re.findall(r"<li>(.*?)</li>", box.group(1) if box else "", re.S)
    if len([i for i in items if "is structural" in i]) != 1 or not any(want.search(html.unescape(i)) for i in items):
        fail(f"{name}: report warnings {items}")
    summary = json.load(open(os.path.join(out, "summary.json")))
    kept = [w for w in summary["warnings"] if "is structural" in w]
    if len(kept) != 4:
        fail(f"{name}: summary.json warnings keep {len(kept)} of the 4 structural ones: {summary['warnings']}")
    for r in summary["records"]:
        if r.get("unit") != si or r.get("quantity") != name:
            fail(f"{name}: summary.json record {r['file']}: unit {r.get('unit')!r}, quantity {r.get('quantity')!r}")
    with open(os.path.join(out, "peaks.csv")) as fh:
        rows = list(csv.DictReader(fh))
    if not rows or any(r["unit"] != si or r["quantity"] != name for r in rows):
        fail(f"{name}: peaks.csv unit/quantity columns {set((r.get('unit'), r.get('quantity')) for r in rows)}")
    with h5py.File(os.path.join(out, "results.h5"), "r") as h:
        text = lambda x: x.decode() if isinstance(x, bytes) else x
        if {text(u) for u in h["records/unit"][()]} != {si} or \
                {text(q) for q in h["records/quantity"][()]} != {name}:
            fail(f"{name}: results.h5 /records/unit, /records/quantity")
        if text(h["peaks/amplitude"].attrs["units"]) != si:
            fail(f"{name}: /peaks/amplitude @units {h['peaks/amplitude'].attrs['units']!r}")
        for i in range(4):
            got = text(h[f"records/r{i}/spectrum_amplitude"].attrs["units"])
            if got != si:
                fail(f"{name}: /records/r{i}/spectrum_amplitude @units {got!r}")
        amplitudes[name] = np.array(h["peaks/amplitude"][()]) / scale
    for entry in os.listdir(os.path.join(out, "cache")):
        e = json.load(open(os.path.join(out, "cache", entry)))
        want_range = 0.05 if name == "displacement" else None
        if e.get("gauge_range_m") != want_range:
            fail(f"{name}: cache {e['file']} gauge_range_m {e.get('gauge_range_m')!r}, want {want_range!r}")
    print(f"ok {name}: axes '{name} [{shown}]', '{name} amplitude [{shown}]'; results.h5, summary.json, "
          f"peaks.csv in {si}; one grouped structural warning")

# The same numbers in three units: the SI amplitudes differ by the units' factors only. rtol: the
# files hold 6 decimals of each number, so any amplitude agrees to ~1e-6 relative.
a = amplitudes["acceleration"]
for name in ("velocity", "displacement"):
    b = amplitudes[name]
    if a.shape != b.shape or not np.allclose(a, b, rtol=1e-5):
        fail(f"{name}: amplitudes / unit factor differ from the accelerometer's: {a[:4]} vs {b[:4]}")
print(f"ok {a.size} peak amplitudes: m/s^2 = m/s x 1e3 = m x 1e6 for the same numbers")
