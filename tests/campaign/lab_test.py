#!/usr/bin/env python3
"""A lab's own recordings analysed end to end (issue 27): `roughvib analyze` on lab-style
records that `roughvib synth` wrote (MAT v5 structs with the tach first and CSV with a tach
column, mains hum, a structural mode, a campaign.json naming only the files and the slider),
checked against the generator's truth.json.

usage: lab_test.py ROUGHVIB SOURCE_DIR WORK_DIR VARIANT
  acceleration  the shipped examples/campaign-lab (accelerometer, m/s^2, tach pulses)
  velocity      a small campaign synthesised here: velocity probe in mm/s, rpm tach column
  displacement  the same with a displacement sensor in um and tach pulses

Every assertion is run and printed PASS / FAIL (so a report can say which fail); the test fails
when any does. The expected values come from truth.json and from Eq. (40) recomputed here.
"""
import html.parser
import json
import math
import os
import re
import shutil
import subprocess
import sys

import h5py
import numpy as np
import scipy.io

roughvib, src, work, variant = sys.argv[1:5]
failures = []


def check(ok, what):
    print(("PASS: " if ok else "FAIL: ") + what)
    if not ok:
        failures.append(what)
    return ok


def run(args, timeout=600):
    p = subprocess.run([roughvib] + args, capture_output=True, text=True, timeout=timeout)
    if p.returncode != 0:
        print(f"FAIL: {args} exited {p.returncode}\nstdout: {p.stdout}\nstderr: {p.stderr}")
        sys.exit(1)
    return p


# What each variant's sensor writes and how the outputs must name it. results.h5 keeps SI inside
# (data_schema/results.md: "channel unit" is the SI unit of the channel analysed); the report
# may use an engineering prefix of the same unit.
SENSORS = {
    "acceleration": {"si": "m/s^2", "axis_units": [r"m/s\^2", "m/s²", r"mm/s\^2", "mm/s²"],
                     "foreign": ["displacement", "velocity", "[um]", "[mm/s]", "[m/s]"]},
    "velocity": {"si": "m/s", "axis_units": [r"mm/s(?![\^²])", r"m/s(?![\^²])", r"um/s(?![\^²])"],
                 "foreign": ["displacement", "acceleration", "[um]", "m/s^2", "m/s²"]},
    "displacement": {"si": "m", "axis_units": [r"\bum\b", "µm", r"\bmm\b", r"\bnm\b"],
                     "foreign": ["velocity", "acceleration", "[m/s", "[mm/s", "m/s^2", "m/s²"]},
}
sensor = SENSORS[variant]

os.makedirs(work, exist_ok=True)
if variant == "acceleration":
    campaign = os.path.join(src, "examples", "campaign-lab")
else:
    # A small campaign (3 records, 1 s each, 10 kHz DAQ): one MAT file and two CSV files
    # (--format mixed), mains 50 Hz, a Q = 50 mode at 330 Hz.
    campaign = os.path.join(work, f"synth-{variant}")
    shutil.rmtree(campaign, ignore_errors=True)
    run(["synth", "-o", campaign, "--name", f"lab-{variant}", "--sensor", variant, "--format", "mixed",
         "--daq-rate-Hz", "10000", "--tach", "rpm" if variant == "velocity" else "pulse",
         "--mains-Hz", "50", "--mode-Hz", "330", "--duration-s", "1", "--loads-N", "0.3", "0.55",
         "--speeds-m-s", "12", "--seed", "27"])

truth = json.load(open(os.path.join(campaign, "truth.json")))
manifest = json.load(open(os.path.join(campaign, "campaign.json")))
files = truth["files"]
check(truth["sensor"] == variant, f"truth.json states the sensor {variant} (got {truth['sensor']})")

# ---- The generator's truth against Eq. (40) recomputed here from the stated parameters:
# K_eps = (1 - eps)/(1 + eps) by Eq. (5), v_v = v_s tan(xi) by Eq. (1), f_b = F K_eps / (2 m v_v)
# by Eq. (8), K_lr = (1 + k_l^2 + 12 k_r^2)/(1 + k_l^2) by Eq. (23), f_m = K_lr f_b / 2 by
# Eqs. (28) and (40).
sl = truth["slider"]
for t in files:
    K_eps = (1 - truth["eps"]) / (1 + truth["eps"])
    v_v = t["speed_m_s"] * math.tan(math.radians(truth["xi_deg"]))
    f_b = t["load_N"] * K_eps / (2 * sl["mass_kg"] * v_v)
    K_lr = (1 + sl["kl"] ** 2 + 12 * sl["kr"] ** 2) / (1 + sl["kl"] ** 2)
    f_m = K_lr * f_b / 2
    # 1e-12: the same closed form in double precision, a few roundings apart.
    check(abs(t["f_eq40_Hz"] - f_m) <= 1e-12 * f_m,
          f"{t['file']}: truth f_eq40_Hz {t['f_eq40_Hz']} = Eq. (40) recomputed {f_m}")

# ---- campaign.json lists only the files and the slider.
# As a lab writes it: the files and the slider (the fit takes its default, eps fixed at 0.1).
extra = set(manifest) - {"$schema", "name", "comment", "slider", "recordings"}
check(not extra, f"campaign.json has only name/comment/slider/recordings (extra: {sorted(extra)})")
check(all(set(r) == {"file"} for r in manifest["recordings"]),
      "campaign.json's recordings name only their file (no load/speed/rpm)")
formats = {t["format"] for t in files}
check(formats == {"mat", "csv"}, f"the campaign mixes MAT and CSV files (got {sorted(formats)})")

# ---- The files as a lab's DAQ writes them (read here with numpy / scipy, not roughvib).
UNITS = {"acceleration": ("accel", "m/s^2"), "velocity": ("vel", "mm/s"), "displacement": ("disp", "um")}
col, unit = UNITS[variant]


def hann_amplitude(x, fs, f0):
    """Amplitude of x at exactly f0: 2 |sum w_k x_k exp(-2 pi i f0 k / fs)| / sum w_k, w Hann
    (a sine of amplitude A at f0 gives A), as the generator measured its line."""
    w = np.hanning(len(x))
    k = np.arange(len(x))
    return 2 * abs(np.sum(w * (x - x.mean()) * np.exp(-2j * np.pi * f0 * k / fs))) / w.sum()


for t in files:
    path = os.path.join(campaign, t["file"])
    if t["format"] == "mat":
        order = [v[0] for v in scipy.io.whosmat(path)]
        check(order == ["tach", col, "info"], f"{t['file']}: MAT variables in order tach, {col}, info ({order})")
        m = scipy.io.loadmat(path, squeeze_me=True, struct_as_record=False)
        check(m[col].units == unit and m["tach"].units in ("V", "rpm"),
              f"{t['file']}: {col}.units {m[col].units!r} == {unit!r}, tach.units {m['tach'].units!r}")
        check(m["info"].load_N == t["load_N"] and m["info"].speed_m_s == t["speed_m_s"],
              f"{t['file']}: info.load_N {m['info'].load_N} N, info.speed_m_s {m['info'].speed_m_s} m/s")
        fs, x, tach, tach_unit = float(m[col].fs), np.asarray(m[col].data), np.asarray(m["tach"].data), m["tach"].units
    else:
        head = open(path).read(400).splitlines()
        want = [f"# load: {t['load_N'] * 1e3:g} mN", f"# speed: {t['speed_m_s']:g} m/s"]
        check(head[:2] == want, f"{t['file']}: header {head[:2]} == {want}")
        tach_unit = "rpm" if truth["tach"] == "rpm" else "V"
        cols = f"time [s],{col} [{unit}],tach [{tach_unit}]"
        check(head[3] == cols, f"{t['file']}: columns {head[3]!r} == {cols!r}")
        a = np.loadtxt(path, delimiter=",", comments="#", skiprows=4)
        fs = 1 / (a[1, 0] - a[0, 0])
        x, tach = a[:, 1], a[:, 2]
    # The tach: rpm from the column, or from the pulses' rising edges (one per revolution).
    if tach_unit == "rpm":
        rpm = tach.mean()
    else:
        edges = np.flatnonzero((tach[1:] > 2.5) & (tach[:-1] <= 2.5))
        rpm = 60 * fs / np.diff(edges).mean()
    # 0.5%: the pulse edges are quantised to 1 sample of the 167 (3600 rpm at 10 kHz) a turn,
    # averaged over the record.
    check(abs(rpm - t["spindle_rpm"]) <= 0.005 * t["spindle_rpm"], f"{t['file']}: tach gives {rpm:.1f} rpm")
    # The line truth.json states is in the file; 150 Hz hum stronger than it (issue 27's lab). 3%:
    # truth measured the clean signal; the noise floor (2% of the line, RMS, over the whole band)
    # and the hum's and mode's leakage add under 1% at the line (measured: 0.0-0.6%).
    a_line = hann_amplitude(x, fs, t["line_Hz"])
    check(abs(a_line - t["line_amplitude"]) <= 0.03 * t["line_amplitude"],
          f"{t['file']}: line at {t['line_Hz']:.2f} Hz has amplitude {a_line:.4g} {unit} (truth {t['line_amplitude']:.4g})")
    check(hann_amplitude(x, fs, 150) > a_line, f"{t['file']}: the 150 Hz hum is stronger than the roughness line")

out = os.path.join(work, f"out-{variant}")
shutil.rmtree(out, ignore_errors=True)
p = subprocess.run([roughvib, "analyze", campaign, "-o", out], capture_output=True, text=True,
                   timeout=600)
if not check(p.returncode == 0, f"analyze exits 0 (exit {p.returncode}: {p.stderr.strip()[-600:]})"):
    print("FAILED:", len(failures), "assertion(s)")
    sys.exit(1)
summary = json.load(open(os.path.join(out, "summary.json")))
by_file = {t["file"]: t for t in files}
ops = {o["file"]: o for o in summary["operating_points"]}
recs = {r["file"]: r for r in summary["records"]}

# ---- Main peaks against the truth. Tolerance: 4 sigma of the peak (its standard uncertainty)
# plus the simulator-vs-Eq. (40) difference of this very record (|line_Hz - f_eq40_Hz|: the
# generator's clean line against the closed form, 0.2-2.5% on these campaigns) plus half the
# generator's search grid (1/(8 T)).
for f, t in by_file.items():
    o = ops.get(f)
    main = o and o.get("main_peak_Hz")
    if not check(main is not None and math.isfinite(main), f"{f}: has a main peak"):
        continue
    sigma = o.get("main_peak_sigma_Hz") or 0
    tol = 4 * sigma + abs(t["line_Hz"] - t["f_eq40_Hz"]) + 1 / (16 * truth["duration_s"])
    check(abs(main - t["f_eq40_Hz"]) <= tol,
          f"{f}: main peak {main:.3f} Hz within {tol:.3f} Hz of Eq. (40)'s {t['f_eq40_Hz']:.3f} Hz")
    # Never a line of the hum the generator put in (its family, not every k x 50 Hz: a roughness
    # line may lie near an even multiple the hum does not have, as rec-05's 199.3 Hz does).
    hum = t["mains"]["harmonics_Hz"] if t.get("mains") else []
    check(all(abs(main - m) > 1.0 for m in hum),
          f"{f}: main peak {main:.2f} Hz is none of the hum's lines {hum}")
    check(abs(main - 330) > 3, f"{f}: main peak {main:.2f} Hz is not the 330 Hz mode")

# ---- Spindle from the tach for every record, within 0.5% of the truth.
for f, t in by_file.items():
    rpm = recs.get(f, {}).get("spindle_rpm")
    check(rpm is not None and abs(rpm - t["spindle_rpm"]) <= 0.005 * t["spindle_rpm"],
          f"{f}: spindle {rpm} rpm from the tach, truth {t['spindle_rpm']} rpm (0.5%)")

# ---- results.h5: units of the spectra and peak amplitudes; order labels at K rpm / 60.
with h5py.File(os.path.join(out, "results.h5"), "r") as h:
    names = [x.decode() if isinstance(x, bytes) else x for x in h["records"]["file"][()]]
    for k, f in enumerate(names):
        g = h["records"][f"r{k}"]
        u = g["spectrum_amplitude"].attrs.get("units")
        u = u.decode() if isinstance(u, bytes) else u
        check(u == sensor["si"], f"results.h5 /records/r{k} ({f}) spectrum @units {u!r} == {sensor['si']!r}")
    pk = h["peaks"]
    amp_units = pk["amplitude"].attrs.get("units")
    amp_units = amp_units.decode() if isinstance(amp_units, bytes) else amp_units
    if "amplitude_units" in pk:
        row_units = {x.decode() if isinstance(x, bytes) else x for x in pk["amplitude_units"][()]}
        check(row_units == {sensor["si"]}, f"results.h5 /peaks amplitude_units {sorted(row_units)}")
    else:
        check(amp_units == sensor["si"], f"results.h5 /peaks/amplitude @units {amp_units!r} == {sensor['si']!r}")
    rec_idx = pk["record"][()]
    freq = pk["frequency_Hz"][()]
    fsig = pk["frequency_sigma_Hz"][()]
    labels = [x.decode() if isinstance(x, bytes) else x for x in pk["label"][()]]
    orders = pk["order"][()]
n_order = 0
for i, lab in enumerate(labels):
    t = by_file[names[rec_idx[i]]]
    m = re.fullmatch(r"order-(\d+)", lab)
    near_mains = any(abs(freq[i] - 50.0 * k) <= 1.0 for k in (1, 3, 5, 7))
    if m:
        n_order += 1
        K = int(m.group(1))
        f_rot = t["spindle_rpm"] / 60
        # The labelling rule (signal/orders.h: max(2% of f_rot, 3 sigma)) plus 0.5% of K f_rot,
        # the error allowed to the rpm read from the tach.
        tol = max(0.02 * f_rot, 3 * fsig[i]) + 0.005 * K * f_rot
        check(K == orders[i] and abs(freq[i] - K * f_rot) <= tol,
              f"{t['file']}: peak {freq[i]:.2f} Hz labelled {lab} lies at K rpm/60 = {K * f_rot:.2f} Hz "
              f"(+-{tol:.2f})")
    # The roughness line is no spindle order (the campaigns are made with every line farther than
    # 2% of f_rot from K f_rot: truth.json's line_Hz): within half a Hz of it, no order label.
    if abs(freq[i] - t["line_Hz"]) <= 0.5:
        check(not m, f"{t['file']}: the roughness line {freq[i]:.2f} Hz is no spindle order (label {lab})")
    if near_mains:
        check(lab == "mains", f"{t['file']}: peak {freq[i]:.2f} Hz at a mains harmonic labelled "
                              f"mains (got {lab})")
check(n_order > 0, f"some peaks carry spindle-order labels ({n_order})")

# ---- Mains is one campaign-level family (summary.json `mains`): 50 Hz and 150, 250, 350 Hz.
mains = summary.get("mains")
fam = mains[0] if isinstance(mains, list) and mains else mains
if check(isinstance(fam, dict), f"summary.json has a mains family (got {json.dumps(mains)[:200]})"):
    base = fam.get("base_Hz", fam.get("frequency_Hz"))
    check(base is not None and abs(base - 50) <= 0.5, f"mains base {base} Hz == 50 Hz")
    harm = fam.get("harmonics_Hz") or [h.get("frequency_Hz") if isinstance(h, dict) else h
                                       for h in fam.get("harmonics", [])]
    for h in (150, 250, 350):
        check(any(x is not None and abs(x - h) <= 1.0 for x in harm), f"mains harmonics {harm} include {h} Hz")


# ---- report.html: every excerpt and spectrum names the sensor's quantity and unit.
class Figures(html.parser.HTMLParser):
    """Each <figure data-kind=...>: its SVG <text> elements (with their transform) and caption."""

    def __init__(self):
        super().__init__()
        self.figs, self.fig, self.text, self.cap = [], None, None, False

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "figure":
            self.fig = {"kind": a.get("data-kind", ""), "texts": [], "caption": ""}
            self.figs.append(self.fig)
        elif tag == "text" and self.fig is not None:
            self.text = [a.get("transform") or "", ""]
        elif tag == "figcaption":
            self.cap = True

    def handle_endtag(self, tag):
        if tag == "text" and self.text is not None:
            self.fig["texts"].append(tuple(self.text))
            self.text = None
        elif tag == "figcaption":
            self.cap = False
        elif tag == "figure":
            self.fig = None

    def handle_data(self, d):
        if self.text is not None:
            self.text[1] += d
        elif self.cap and self.fig is not None:
            self.fig["caption"] += d


parser = Figures()
parser.feed(open(os.path.join(out, "report.html"), encoding="utf-8").read())
spectra = [f for f in parser.figs if f["kind"] == "spectrum"]
excerpts = [f for f in parser.figs if f["caption"].startswith("First ") or
            f["kind"] in ("excerpt", "displacement", "velocity", "acceleration", "signal")]
check(len(spectra) == len(files), f"report.html: a spectrum per record ({len(spectra)} of {len(files)})")
check(len(excerpts) == len(files), f"report.html: an excerpt per record ({len(excerpts)} of {len(files)})")
unit_re = re.compile("|".join(sensor["axis_units"]))
for kind, figs in (("excerpt", excerpts), ("spectrum", spectra)):
    for n, fig in enumerate(figs):
        ylabels = [s for tr, s in fig["texts"] if "rotate(-90" in tr]
        ok = len(ylabels) == 1 and variant in ylabels[0].lower() and unit_re.search(ylabels[0])
        check(bool(ok), f"report.html {kind} {n}: y axis {ylabels} names {variant} and its unit")
        bad = [s for _, s in fig["texts"] if any(w in s for w in sensor["foreign"])]
        check(not bad, f"report.html {kind} {n}: no SVG text names another quantity/unit ({bad[:3]})")
        cap_bad = [w for w in sensor["foreign"] if w in fig["caption"]]
        check(not cap_bad, f"report.html {kind} {n}: caption names no other quantity ({cap_bad})")

print(f"{len(failures)} assertion(s) failed" if failures else "all assertions passed")
sys.exit(1 if failures else 0)
