#!/usr/bin/env python3
"""The real headerless text table of shared/data/real (MANIFEST.md #7, the NASA/IMS bearing
snapshot 2003.10.22.12.06.24: no extension, no heading, tab-separated, 8 columns, 20,480 rows)
imported by `roughvib import FILE -o X.h5 --rate-Hz 20480` and checked against numpy.loadtxt
(run with /usr/bin/python3: numpy, h5py).

usage: real_csv_test.py ROUGHVIB SHARED_DIR
Skips (exit 77 with a message) when the file is absent.
"""
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

REL = "Charlie5DH-PredictiveMaintenance-and-Vibration-Resources/2003.10.22.12.06.24"
# MANIFEST.md: documented "20 kHz" is inconsistent with 20,480 points per snapshot; the file
# states no rate, so the test gives one, as a user must.
RATE_HZ = 20480

roughvib, shared = sys.argv[1], sys.argv[2]
path = os.path.join(shared, "data", "real", REL)
if not os.path.exists(path):
    print(f"SKIP: {path} absent (shared/data/real not available; set ROUGHVIB_SHARED_DIR)")
    sys.exit(77)  # ctest's SKIP_RETURN_CODE


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def need(cond, msg):
    if not cond:
        fail(msg)


ref = np.loadtxt(path)
need(ref.shape == (20480, 8), f"numpy.loadtxt gives {ref.shape}, the manifest says 20480 x 8")

with tempfile.TemporaryDirectory() as d:
    out = os.path.join(d, "ims.h5")
    # Without a rate: an error naming the file, what is missing and the flag / campaign key.
    p = subprocess.run([roughvib, "import", path, "-o", out], capture_output=True, text=True, timeout=120)
    need(p.returncode == 2, f"import without --rate-Hz: exit {p.returncode}, expected 2\n{p.stderr}")
    need(REL.split("/")[1] in p.stderr and "no sample rate" in p.stderr and "--rate-Hz" in p.stderr
         and '"rate_Hz"' in p.stderr, f"message should name the file, the missing rate and --rate-Hz: {p.stderr}")
    need(not os.path.exists(out), "a failed import left a record behind")

    p = subprocess.run([roughvib, "import", path, "-o", out, "--rate-Hz", str(RATE_HZ)],
                       capture_output=True, text=True, timeout=120)
    need(p.returncode == 0, f"import: exit {p.returncode}\n{p.stderr}")
    with h5py.File(out, "r") as f:
        need(f.attrs["source_format"] == "csv", f"source_format {f.attrs['source_format']}")
        chans = f["channels"]
        need(len(chans) == 8, f"{len(chans)} channels, expected 8")
        for j, key in enumerate(sorted(chans)):
            c = chans[key]
            name = c.attrs["name"]
            need(name == f"col{j + 1}", f"channel {j}: name {name!r}, expected col{j + 1}")
            need(c.attrs["unit"] == "" and c.attrs["original_unit"] == "", f"{name}: units not empty (file states none)")
            data = c["data"][()]
            need(data.shape == (20480,), f"{name}: {data.shape} samples")
            # Three decimals parsed by from_chars and by numpy: the same doubles.
            need(np.array_equal(data, ref[:, j]), f"{name}: values differ from numpy.loadtxt "
                 f"(first {data[:3]} vs {ref[:3, j]})")
            st = c["starting_time"]
            need(st[()] == 0.0 and st.attrs["rate"] == RATE_HZ and st.attrs["dt_s"] == 1.0 / RATE_HZ,
                 f"{name}: t0 {st[()]}, rate {st.attrs['rate']}, dt {st.attrs['dt_s']}")
print("PASS: IMS 2003.10.22.12.06.24 imports as col1..col8, 20480 samples at 20480 Hz, values = numpy.loadtxt")
