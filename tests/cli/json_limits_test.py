#!/usr/bin/env python3
"""Issue 34, items 1 and 8: every JSON input is read under one nesting limit (256) and refuses
numbers beyond a double; `fit` refuses sigmas that overflow its cost and prints no Ceres/glog
output. Each reproducer must end with exit 2 and a one-line message (never a signal, never
"internal error"), naming the file, the byte offset and the key.

usage: json_limits_test.py ROUGHVIB SOURCE_DIR WORK_DIR CHECK
  deep       100,000 '[' then ']' as campaign.json (analyze), inside a scene's "comment"
             (simulate), a fit spec's "comment" (fit), as --params (predict), as a --set value
             (simulate), and in a record's HDF5 attribute "attributes" (info)
  overflow   1e999 / -1e999 in the same inputs: the key path and the offset are named
  sigma      fit with frequency_sigma_Hz = 1e-300 (a row of a CSV series) and a prior sigma of
             1e-300: exit 2 naming the row and column, no glog lines
"""
import json
import os
import re
import shutil
import subprocess
import sys

rv, src, work, check = sys.argv[1:5]
N = 100_000  # the reproducer: a 200 KB file, nesting 100,000 deep
DEEP = "[" * N + "]" * N
SCENE = os.path.join(src, "examples/scenes/ball-ideal.json")
FIT_SPEC = os.path.join(src, "fits/paper-sec6-xi.json")
PARAMS = os.path.join(src, "examples/params/paper-experiment.json")
SLIDER = ["--mass-kg", "0.002", "--width-m", "0.0109", "--kl", "0.2", "--kr", "0.25"]


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def expect_error(args, patterns):
    """Exit 2, one line on stderr (roughvib: error: ...) matching every pattern, nothing else."""
    p = subprocess.run([rv] + args, capture_output=True, text=True, timeout=120)
    shown = [a if len(a) < 80 else a[:60] + "..." for a in args]
    if p.returncode != 2:
        fail(f"{shown}: exit {p.returncode} (a negative code is a signal), expected 2\n"
             f"stderr: {p.stderr[:2000]}")
    lines = p.stderr.splitlines()
    if len(lines) != 1 or not lines[0].startswith("roughvib: error: "):
        fail(f"{shown}: expected one line 'roughvib: error: ...' on stderr, got {len(lines)}:\n"
             f"{p.stderr[:3000]}")
    if len(lines[0]) > 600:
        fail(f"{shown}: message of {len(lines[0])} characters, expected a short one")
    for pat in patterns:
        if not re.search(pat, lines[0]):
            fail(f"{shown}: /{pat}/ not in: {lines[0]}")
    print("ok", shown, "->", lines[0])
    return p


def at(text, needle):
    """The regex LINE:COL \\(byte B\\) of the first `needle` in text (1-based line and
    column, 0-based byte), computed here independently of roughvib."""
    b = text.index(needle)
    line = text.count("\n", 0, b) + 1
    col = b - (text.rfind("\n", 0, b) + 1) + 1
    return rf"{line}:{col} \(byte {b}\)"


def write(name, text):
    path = os.path.join(work, name)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(text)
    return path


def inject(path, marker, replacement):
    """The shipped file's text with the first `marker` replaced (kept as text: no re-encoding)."""
    text = open(path).read()
    if marker not in text:
        fail(f"{path}: no {marker!r} to replace")
    return text.replace(marker, replacement, 1)


def record_h5(attr_text):
    """A record imported by roughvib, its root attribute "attributes" replaced by attr_text."""
    try:
        import h5py
    except ImportError:
        print("h5py missing: the HDF5 attribute case is skipped")
        return None
    h5 = os.path.join(work, "record.h5")
    p = subprocess.run([rv, "import", os.path.join(src, "tests/io/data/run.csv"), "-o", h5],
                       capture_output=True, text=True, timeout=120)
    if p.returncode != 0:
        fail(f"import failed: {p.stderr}")
    with h5py.File(h5, "r+") as f:
        if "attributes" not in f.attrs:
            fail(f"{h5}: no root attribute 'attributes' to replace")
        del f.attrs["attributes"]
        f.attrs.create("attributes", attr_text, dtype=h5py.string_dtype("utf-8", None))
    return h5


if os.path.isdir(work):
    shutil.rmtree(work)
os.makedirs(work)

if check == "deep":
    # The 257th '[' is the first one too many: byte 256, column 257 of a file that is all '['.
    limit = r"JSON nested deeper than 256 levels"
    camp = write("deep/campaign.json", DEEP)
    expect_error(["analyze", os.path.dirname(camp)], [r"campaign\.json:1:257 \(byte 256\)", limit])
    scene = write("scene-deep.json", inject(SCENE, '"comment": ', '"comment": ' + DEEP + ', "c": '))
    expect_error(["simulate", scene], [r"scene-deep\.json:3:", r": comment\[0\]\[0\]", limit])
    spec = write("fits/spec-deep.json", inject(FIT_SPEC, '"comment": ', '"comment": ' + DEEP +
                                               ', "c": '))
    expect_error(["fit", spec], [r"spec-deep\.json:3:", r": comment\[0\]", limit])
    params = write("params-deep.json", DEEP)
    expect_error(["predict", "--params", params], [r"params-deep\.json:1:257 \(byte 256\)", limit])
    # A --set value goes one key down: 255 levels of its own are one too many.
    expect_error(["simulate", SCENE, "--set", "comment=" + "[" * N],
                 [r"value:1:256 \(byte 255\): comment\[0\]", limit])
    h5 = record_h5(DEEP)
    if h5:
        expect_error(["info", h5], [r"record\.h5: /: attribute attributes \(JSON text\):1:257 "
                                    r"\(byte 256\)", limit])
elif check == "overflow":
    beyond = r"is beyond the range of a double .*expected a finite number"
    text = '{\n  "name": "x",\n  "recordings": [{"file": "a.csv", "load_N": 1e999}]\n}\n'
    camp = write("inf/campaign.json", text)
    expect_error(["analyze", os.path.dirname(camp)],
                 [r"campaign\.json:" + at(text, "1e999") +
                  r": recordings\[0\]\.load_N: number 1e999 ", beyond])
    text = inject(SCENE, '"load_N": 2.0', '"load_N": -1e999')
    scene = write("scene-inf.json", text)
    expect_error(["simulate", scene],
                 [r"scene-inf\.json:" + at(text, "-1e999") + r": load_N: number -1e999 ", beyond])
    text = inject(FIT_SPEC, '"eps": 0.1', '"eps": 1e999')
    spec = write("fits/spec-inf.json", text)
    expect_error(["fit", spec],
                 [r"spec-inf\.json:" + at(text, "1e999") + r": fixed\.eps: number 1e999 ", beyond])
    text = inject(PARAMS, '"load_N": 0.45', '"load_N": 1e999')
    params = write("params-inf.json", text)
    expect_error(["predict", "--params", params],
                 [r"params-inf\.json:" + at(text, "1e999") + r": load_N: number 1e999 ", beyond])
    expect_error(["simulate", SCENE, "--set", "load_N=1e999"],
                 [r"\(--set load_N=1e999\) value:1:1 \(byte 0\): load_N: number 1e999 ", beyond])
    # A 400-digit integer is as far beyond a double; the number is shown cut.
    expect_error(["simulate", SCENE, "--set", "speed_m_s=1" + "0" * 400],
                 [r": speed_m_s: number 1000000000000000000000000000000000000\.\.\. ", beyond])
    text = '{"load_N": 1e999}'
    h5 = record_h5(text)
    if h5:
        expect_error(["info", h5], [r"attribute attributes \(JSON text\):" + at(text, "1e999") +
                                    r": load_N: number 1e999 ", beyond])
elif check == "sigma":
    csv = write("tiny-sigma.csv", "load_N,speed_m_s,frequency_Hz,frequency_sigma_Hz\n"
                "0.3,16,96.5,1.5\n0.45,16,145,1e-300\n0.6,16,190.2,2.5\n")
    # 1e-15 x 145 Hz = 1.45e-13 Hz: the floor the message states, computed here.
    p = expect_error(["fit", "--series", csv] + SLIDER + ["--free", "xi", "--fix", "eps=0.1"],
                     [r"tiny-sigma\.csv:3: frequency_sigma_Hz = 1e-300 Hz is below 1e-15 x "
                      r"frequency_Hz \(1\.45e-13 Hz\)", r"overflows the fit's cost"])
    if p.stdout:
        fail(f"stdout not empty: {p.stdout[:2000]}")
    # A sigma at the floor is accepted (a fit runs, converged or not, with no glog output).
    ok = write("floor-sigma.csv", "load_N,speed_m_s,frequency_Hz,frequency_sigma_Hz\n"
               "0.3,16,96.5,1.5\n0.45,16,145,1e-12\n0.6,16,190.2,2.5\n")
    q = subprocess.run([rv, "fit", "--series", ok] + SLIDER + ["--free", "xi", "--fix", "eps=0.1"],
                       capture_output=True, text=True, timeout=120)
    if q.returncode not in (0, 2) or "Logging before InitGoogleLogging" in q.stderr or \
            re.search(r"^[EWIF]\d{8} ", q.stderr, re.M):
        fail(f"sigma 1e-12 Hz: exit {q.returncode}, stderr: {q.stderr[:2000]}")
    print("ok sigma 1e-12 Hz: exit", q.returncode, "stderr:", q.stderr.strip())
    expect_error(["fit", "--series", os.path.join(src, "tests/fit/data/bare.csv")] + SLIDER +
                 ["--free", "xi", "--prior", "eps=0.1:1e-300"],
                 [r"prior on eps: sigma 1e-300 is below 1e-15 x max\(\|mean\|, 1\) = 1e-15"])
else:
    fail(f"unknown check {check}")
