#!/usr/bin/env python3
"""HDF5 records with damage the library reads without complaint (issue 17's mutation run):
a dataspace declaring far more samples than the file stores (std::bad_alloc before), and a
string attribute holding bytes that are not UTF-8 (an internal JSON error before); and a
fixed-length string that fills its size (its last byte was lost). Written with
h5py, independently of roughvib's writer.

usage: hdf5_damage_test.py ROUGHVIB WORKDIR
"""
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

roughvib, work = sys.argv[1], sys.argv[2]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
failures = []


def record(path, name=b"gap", n=None):
    with h5py.File(path, "w") as f:
        f.attrs["schema"] = "roughvib.record"
        f.attrs["schema_version"] = "1.0"
        g = f.create_group("channels/ch0000")
        g.attrs.create("name", name, dtype=h5py.string_dtype("ascii", len(name)))
        g.attrs["unit"] = "m"
        if n is None:
            g.create_dataset("data", data=np.linspace(0, 1e-6, 1000))
        else:  # chunked and never written: the file stores no sample of it
            g.create_dataset("data", shape=(n,), maxshape=(None,), chunks=(1024,), dtype="<i2")
        st = g.create_dataset("starting_time", data=0.0)
        st.attrs["rate"] = 1e5


def run(args):
    return subprocess.run([roughvib] + args, capture_output=True, text=True, timeout=20, errors="replace")


huge = os.path.join(work, "huge-extent.h5")
record(huge, n=160528697855296)
p = run(["info", huge, "--json"])
want = "/channels/ch0000/data: the dataset declares 160528697855296 elements of 2 bytes but the file stores 0 bytes"
if p.returncode != 2 or want not in p.stderr or len(p.stderr.strip().splitlines()) != 1:
    failures.append(f"info {huge}: exit {p.returncode}: {p.stderr[:300]!r} (expected exit 2 and {want!r})")
p = run(["peaks", huge, "--json"])  # the streaming reader checks the same
if p.returncode != 2 or "declares 160528697855296 elements" not in p.stderr:
    failures.append(f"peaks {huge}: exit {p.returncode}: {p.stderr[:300]!r}")

latin = os.path.join(work, "latin1-name.h5")
record(latin, name=b"gap \xff\xb0")
p = run(["info", latin, "--json"])
if p.returncode != 0:
    failures.append(f"info {latin}: exit {p.returncode}: {p.stderr[:300]!r}")
else:
    import json
    names = [c["name"] for c in json.loads(p.stdout)["channels"]]
    if names != ["gap \ufffd\ufffd"]:
        failures.append(f"info {latin}: channel names {names!r}, expected the bad bytes as U+FFFD")

# A fixed-length string that fills its size (h5py's NULLPAD) keeps its last character.
exact = os.path.join(work, "fixed-name.h5")
record(exact, name=b"displacement")
p = run(["info", exact, "--json"])
if p.returncode != 0 or '"name": "displacement"' not in p.stdout:
    failures.append(f"info {exact}: exit {p.returncode}: the 12-byte fixed-length name did not read whole")

for f in failures:
    print("FAIL:", f)
print("ok" if not failures else f"{len(failures)} failure(s)")
sys.exit(1 if failures else 0)
