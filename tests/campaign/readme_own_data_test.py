#!/usr/bin/env python3
"""The README's "Analyse your own recordings" section, run as written: its campaign.json, its
CSV header keys, its command and its h5py snippet, on CSV recordings made here with numpy.

usage: readme_own_data_test.py ROUGHVIB README WORKDIR
The recordings are a bounce at f = K F / v_s (K = 4533 Hz m/s / N, about the shipped example's
85 Hz at 0.3 N and 16 m/s) with its second harmonic and white noise, at 20 kHz for 2 s. The
test checks that every operating point is read from the files' headers, that each main peak is
the generator's frequency within 0.5% (a 2 s record resolves 0.5 Hz; the peak is refined well
below that; the tolerance only has to tell a misread header from a right one), that the fit
passes its own test, and that the snippet prints one line per recording.
"""
import json
import os
import re
import shutil
import subprocess
import sys

import numpy as np

roughvib, readme, work = os.path.abspath(sys.argv[1]), sys.argv[2], sys.argv[3]
text = open(readme, encoding="utf-8").read()
failures = []


def block(marker):
    """The fenced block that follows the HTML comment `<!-- own-data:marker -->`."""
    m = re.search(r"<!-- own-data:" + re.escape(marker) + r" -->\s*```[a-z]*\n(.*?)```", text, re.S)
    if not m:
        sys.exit(f"README has no block after <!-- own-data:{marker} -->")
    return m.group(1)


manifest = json.loads(block("campaign.json"))
command = block("command").strip().splitlines()[0].split("#")[0].split()
snippet = block("h5py")
# The header keys the README documents, in the order shown.
header_keys = re.findall(r"^# (\w+): ", text.split("## Analyse your own recordings")[1].split("## ")[0], re.M)
assert header_keys[:3] == ["load_N", "speed_m_s", "spindle_rpm"], header_keys

shutil.rmtree(work, ignore_errors=True)
camp = os.path.join(work, manifest["name"])
os.makedirs(camp)
with open(os.path.join(camp, "campaign.json"), "w") as f:
    json.dump(manifest, f, indent=2)

K, rate, duration = 4533.0, 20000.0, 2.0
rng = np.random.default_rng(16)
truth = {}
for rec in manifest["recordings"]:
    m = re.match(r"run-([0-9.]+)N-([0-9.]+)ms\.csv", rec["file"])
    load, speed = float(m.group(1)), float(m.group(2))
    f0 = K * load / speed
    truth[rec["file"]] = (load, speed, f0)
    t = np.arange(int(rate * duration)) / rate
    x_um = 5.0 * np.sin(2 * np.pi * f0 * t) + 1.5 * np.sin(4 * np.pi * f0 * t + 0.4) + 0.2 * rng.standard_normal(t.size)
    with open(os.path.join(camp, rec["file"]), "w") as f:
        f.write(f"# load_N: {load}\n# speed_m_s: {speed}\n")  # spindle_rpm is optional
        f.write("time_s,displacement [um]\n")
        np.savetxt(f, np.column_stack([t, x_um]), delimiter=",", fmt=["%.8g", "%.5f"])

assert command[0] == "build/bin/roughvib", command
p = subprocess.run([roughvib] + command[1:], cwd=work, capture_output=True, text=True, timeout=600)
if p.returncode != 0:
    sys.exit(f"{' '.join(command)}: exit {p.returncode}\n{p.stderr[-2000:]}")
out = os.path.join(camp, "analysis")
for name in ("report.html", "summary.json", "series.csv", "peaks.csv", "results.h5"):
    if not os.path.isfile(os.path.join(out, name)):
        failures.append(f"{name} not written")
summary = json.load(open(os.path.join(out, "summary.json")))
for op in summary["operating_points"]:
    load, speed, f0 = truth[op["file"]]
    if op["load_N"] != load or op["speed_m_s"] != speed:
        failures.append(f"{op['file']}: read {op['load_N']} N, {op['speed_m_s']} m/s; the header says {load}, {speed}")
    hz = op.get("main_peak_Hz")
    if not isinstance(hz, (int, float)) or abs(hz / f0 - 1) > 0.005:
        failures.append(f"{op['file']}: main peak {hz} Hz, generated at {f0:.3f} Hz")
    else:
        print(f"ok {op['file']}: {load} N, {speed} m/s, main peak {hz:.3f} Hz (generated {f0:.3f} Hz)")
if len(summary["operating_points"]) != len(truth):
    failures.append(f"{len(summary['operating_points'])} operating points, {len(truth)} recordings")

# The law the data were made with is Eq. (40)'s, so the fit must take it: converged, passing its
# own goodness-of-fit test, xi off its bounds.
fit = summary["fit"]
xi = fit["parameters"]["xi_deg"]
if fit["status"] != "converged" or not fit["p_value"] > 0.01 or xi["at_bound"]:
    failures.append(f"fit: {fit['status']}, p = {fit['p_value']}, xi = {xi['value']} deg: {fit['message']}")
else:
    print(f"ok fit: xi = {xi['value']:.4f} deg, p = {fit['p_value']:.2f}")

s = subprocess.run([sys.executable, "-c", snippet], cwd=work, capture_output=True, text=True, timeout=60)
lines = [l for l in s.stdout.splitlines() if "main peak" in l]
if s.returncode != 0 or len(lines) != len(truth):
    failures.append(f"the h5py snippet: exit {s.returncode}, {len(lines)} recording lines\n{s.stdout}{s.stderr}")
else:
    print("ok the h5py snippet:", lines[0], "...")

for f in failures:
    print("FAIL:", f)
sys.exit(1 if failures else 0)
