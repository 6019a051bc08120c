#!/usr/bin/python3
"""Amplitude spectrum and Welch PSD: roughvib (FFTW) against numpy / scipy.signal.welch.

Same data, same run, each computation in its own process (so that peak memory is its own).
Reports compute time (reading and writing excluded), peak RSS, the speed ratio and the largest
relative difference per bin. Run with Debian's python3 (numpy, scipy):

    /usr/bin/python3 bench/signal_bench.py --exe build/bin/signal_bench [--sizes 1e7,1e8]
        [--segment 4096] [--overlap 2048] [--json results.json]
"""
import argparse
import datetime
import json
import os
import platform
import subprocess
import sys
import tempfile

PY = "/usr/bin/python3"

# The references, run in a child process: x from the raw file, result to a raw file.
REFERENCE = r"""
import json, resource, sys, time
import numpy as np, scipy, scipy.signal as ss
mode, src, dst, seg, ov = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4]), int(sys.argv[5])
x = np.fromfile(src, dtype=np.float64)
t0 = time.perf_counter()
if mode == "amplitude":
    # periodic Hann (get_window's default sym=False), one-sided, coherent gain corrected
    w = ss.get_window("hann", x.size)
    a = np.abs(np.fft.rfft(x * w)) * (2.0 / w.sum())
    a[0] /= 2
    if x.size % 2 == 0:
        a[-1] /= 2
    out, extra = a, {}
else:
    f, p = ss.welch(x, fs=1.0, window="hann", nperseg=seg, noverlap=ov)  # detrend='constant', density
    out, extra = p, {"segments": (x.size - ov) // (seg - ov)}
t1 = time.perf_counter()
out.tofile(dst)
r = dict(tool="numpy %s / scipy %s" % (np.__version__, scipy.__version__), mode=mode, samples=x.size,
         threads=1, compute_s=t1 - t0, max_rss_MiB=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0)
r.update(extra)
print(json.dumps(r))
"""


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit("failed: %s\n%s" % (" ".join(cmd), p.stderr))
    return json.loads(p.stdout.strip().splitlines()[-1])


GENERATE = r"""
import sys, numpy as np
path, n = sys.argv[1], int(sys.argv[2])
x = np.random.default_rng(20261212).standard_normal(n)
x += 0.5 * np.cos(2 * np.pi * 0.1234 * np.arange(n))
x.tofile(path)
"""

COMPARE = r"""
import json, sys, numpy as np
a = np.fromfile(sys.argv[1], dtype=np.float64)
b = np.fromfile(sys.argv[2], dtype=np.float64)
if a.size != b.size:
    print(json.dumps(dict(bins=int(a.size), ref_bins=int(b.size), max_rel_diff=float("inf"))))
else:
    rel = np.abs(a - b) / np.maximum(np.abs(b), np.finfo(float).tiny)
    print(json.dumps(dict(bins=int(a.size), max_rel_diff=float(rel.max()),
                          max_abs_diff_over_max=float(np.abs(a - b).max() / np.abs(b).max()))))
"""


def compare(a_path, b_path):
    return run([PY, "-c", COMPARE, a_path, b_path])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", required=True, help="build/bin/signal_bench")
    ap.add_argument("--sizes", default="1e7,1e8")
    ap.add_argument("--segment", type=int, default=4096)
    ap.add_argument("--overlap", type=int, default=2048)
    ap.add_argument("--threads", default="1,2", help="roughvib thread counts to run")
    ap.add_argument("--json", help="write all results here")
    ap.add_argument("--tmp", default=tempfile.gettempdir())
    args = ap.parse_args()
    sizes = [int(float(s)) for s in args.sizes.split(",")]
    threads = [int(t) for t in args.threads.split(",")]
    context = dict(date=datetime.datetime.utcnow().isoformat() + "Z", host=platform.node(),
                   cpus=os.cpu_count(), executable=os.path.abspath(args.exe),
                   segment=args.segment, overlap=args.overlap, window="hann (periodic)",
                   data="N(0,1) white noise + 0.5 cos(2 pi 0.1234 n), seed 20261212")
    ref_script = os.path.join(args.tmp, "roughvib_signal_bench_ref.py")
    with open(ref_script, "w") as f:
        f.write(REFERENCE)
    rows = []
    for n in sizes:
        data = os.path.join(args.tmp, "roughvib_signal_bench_%d.bin" % n)
        # Heavy numpy work runs in child processes: Linux carries a process's peak RSS across
        # fork+exec into the child's ru_maxrss, so a big runner would inflate every figure.
        subprocess.run([PY, "-c", GENERATE, data, str(n)], check=True)
        for mode in ("amplitude", "welch"):
            ref_out = data + ".%s.ref" % mode
            ref = run([PY, ref_script, mode, data, ref_out, str(args.segment), str(args.overlap)])
            for t in threads:
                out = data + ".%s.t%d" % (mode, t)
                cmd = [args.exe, mode, data, out, "--segment", str(args.segment), "--overlap", str(args.overlap),
                       "--window", "hann", "--threads", str(t),
                       "--detrend", "none" if mode == "amplitude" else "constant"]
                ours = run(cmd)
                cmp = compare(out, ref_out)
                rows.append(dict(samples=n, mode=mode, threads=t, roughvib=ours, reference=ref,
                                 speedup=ref["compute_s"] / ours["compute_s"], **cmp))
                os.remove(out)
                r = rows[-1]
                r["speedup_cold"] = ref["compute_s"] / ours["cold_s"]
                print("%-9s N=%.0e  roughvib %d thr %8.3f s (cold %7.3f) %7.0f MiB | numpy/scipy %8.3f s %7.0f MiB"
                      " | x%5.2f (cold x%5.2f) | max rel diff %.2e"
                      % (mode, n, t, ours["compute_s"], ours["cold_s"], ours["max_rss_MiB"], ref["compute_s"],
                         ref["max_rss_MiB"], r["speedup"], r["speedup_cold"], r["max_rel_diff"]), flush=True)
            os.remove(ref_out)
        os.remove(data)
    os.remove(ref_script)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(dict(context=context, schema_version=1, results=rows), f, indent=2)


if __name__ == "__main__":
    main()
