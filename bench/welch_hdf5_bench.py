#!/usr/bin/python3
"""Welch PSD of a large HDF5 record: `roughvib spectrum REC.h5 --welch` (streamed by hyperslabs,
bounded memory) against scipy.signal.welch on the same samples loaded into memory (h5py), same
run, each in its own process so peak RSS is its own. Reports wall time (including reading the
file; roughvib's also includes writing the spectrum), throughput, peak RSS, their ratios and the
largest relative difference per bin.

    /usr/bin/python3 bench/welch_hdf5_bench.py --exe build/bin/roughvib [--samples 1e8]
        [--segment 4096] [--chunk-samples 1048576] [--deflate] [--json out.json]
"""
import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np

PEER = r"""
import json, resource, sys, time
import h5py, numpy as np, scipy.signal as ss
src, dst, seg = sys.argv[1], sys.argv[2], int(sys.argv[3])
t0 = time.perf_counter()
with h5py.File(src, "r") as f:
    x = f["channels/ch0000/data"][:]
    fs = 1.0 / f["channels/ch0000/starting_time"].attrs["dt_s"]
f_, p = ss.welch(x, fs=fs, window="hann", nperseg=seg, noverlap=seg // 2, detrend="constant")
wall = time.perf_counter() - t0
np.save(dst, p)
print(json.dumps({"wall_s": wall, "peak_rss_MiB": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}))
"""


def write_record(path, n, fs, deflate):
    rng = np.random.default_rng(1)
    with h5py.File(path, "w") as f:
        f.attrs.update({"schema": "roughvib.record", "schema_version": "1.0", "source_file": "bench",
                        "source_format": "hdf5", "provenance": "{}", "attributes": "{}", "warnings": "[]"})
        ch = f.create_group("channels/ch0000")
        ch.attrs.update({"name": "displacement", "unit": "m", "original_unit": "m", "si_scale": 1.0,
                         "si_offset": 0.0, "attributes": "{}"})
        kw = {"compression": "gzip", "compression_opts": 1, "shuffle": True} if deflate else {}
        d = ch.create_dataset("data", shape=(n,), dtype="f8", chunks=(1 << 16,), **kw)
        block = 1 << 22
        for at in range(0, n, block):
            m = min(block, n - at)
            t = (at + np.arange(m)) / fs
            d[at:at + m] = 1e-6 * np.sin(2 * np.pi * 12345.0 * t) + 1e-7 * rng.standard_normal(m)
        d.attrs.update({"unit": "m", "units": "m", "conversion": 1.0, "offset": 0.0, "resolution": -1.0})
        st = ch.create_dataset("starting_time", data=0.0)
        st.attrs.update({"rate": fs, "dt_s": 1.0 / fs, "unit": "seconds", "units": "s"})
        f.create_group("metadata/operating_point")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--exe", default="build/bin/roughvib")
    ap.add_argument("--samples", type=float, default=1e8)
    ap.add_argument("--segment", type=int, default=4096)
    ap.add_argument("--chunk-samples", type=int, default=1 << 20)
    ap.add_argument("--deflate", action="store_true", help="shuffle+deflate the record's chunks")
    ap.add_argument("--json")
    a = ap.parse_args()
    n, fs = int(a.samples), 1.0e6
    with tempfile.TemporaryDirectory(dir=os.environ.get("TMPDIR", "/tmp")) as wd:
        rec = os.path.join(wd, "rec.h5")
        write_record(rec, n, fs, a.deflate)
        out = os.path.join(wd, "psd.h5")
        # Peak RSS of roughvib alone, measured by a small wrapper (not a fork of this process).
        wrapper = ("import resource, subprocess, sys; p = subprocess.run(sys.argv[1:]); "
                   "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss, file=sys.stderr); sys.exit(p.returncode)")
        cmd = [sys.executable, "-c", wrapper, a.exe, "spectrum", rec, "--welch", f"{a.segment},{a.segment // 2}",
               "--window", "hann", "--chunk-samples", str(a.chunk_samples), "-o", out]
        t0 = time.perf_counter()
        p = subprocess.run(cmd, capture_output=True, text=True)
        ours_wall = time.perf_counter() - t0
        if p.returncode != 0:
            sys.exit(p.stderr)
        ours_rss = int(p.stderr.strip().splitlines()[-1]) / 1024
        with h5py.File(out, "r") as f:
            ours = f["psd"][:]
            streaming = json.loads(f.attrs["streaming"])
        peer_out = os.path.join(wd, "peer.npy")
        q = subprocess.run([sys.executable, "-c", PEER, rec, peer_out, str(a.segment)], capture_output=True, text=True)
        if q.returncode != 0:
            sys.exit(q.stderr)
        peer = json.loads(q.stdout)
        ref = np.load(peer_out)
        rel = float(np.max(np.abs(ours - ref) / np.abs(ref)))
    mib = n * 8 / 2**20
    res = {"samples": n, "record_MiB": mib, "deflate": a.deflate, "segment": a.segment,
           "chunk_samples": a.chunk_samples, "cores": os.cpu_count(),
           "roughvib_streamed": {"wall_s": ours_wall, "MiB_per_s": mib / ours_wall, "peak_rss_MiB": ours_rss,
                                 "read_s": streaming["read_s"], "compute_s": streaming["compute_s"]},
           "scipy_in_memory": {"wall_s": peer["wall_s"], "MiB_per_s": mib / peer["wall_s"],
                               "peak_rss_MiB": peer["peak_rss_MiB"]},
           "speedup_vs_scipy": peer["wall_s"] / ours_wall,
           "rss_ratio_scipy_over_roughvib": peer["peak_rss_MiB"] / ours_rss,
           "max_rel_diff": rel}
    print(json.dumps(res, indent=2))
    if a.json:
        with open(a.json, "w") as f:
            json.dump(res, f, indent=2)


if __name__ == "__main__":
    main()
