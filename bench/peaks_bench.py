#!/usr/bin/python3
"""`roughvib peaks` on the real recordings beside the numpy/scipy path a user would write (issue 14):
a Hann FFT of the whole record, scipy.signal.find_peaks, the 24 most prominent peaks refined by
parabolic interpolation of the log-amplitude. Same data, same run, each in its own process.

Two timings per record, both the median of --repeat runs:
  compute  the analysis of the samples in memory: build/bin/signal_bench peaks (signal::AnalysePeaks,
           the record analysis `roughvib peaks` runs) against the numpy path (reading excluded);
  command  the whole command, start to exit: `roughvib peaks FILE --json` against a Python script
           that imports numpy/scipy, reads the file and runs the numpy path.
What roughvib does beyond the numpy path is in the ratio: maximum-likelihood refinement of the
coherent lines, the line-stability test (8 segment spectra, one phase pass per line), leakage
rejection, order labels, the main peak.

    /usr/bin/python3 bench/peaks_bench.py [--roughvib build/bin/roughvib] [--signal-bench build/bin/signal_bench]
        [--shared ../shared] [--repeat 5] [--json results.json]
"""
import argparse
import datetime
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time

PY = "/usr/bin/python3"

NUMPY_PATH = r"""
import sys, time, json
import numpy as np, scipy.signal as ss
def analyse(x, fs):
    x = x - x.mean()
    w = ss.get_window("hann", len(x))
    a = np.abs(np.fft.rfft(x * w)) * 2 / w.sum()
    p, props = ss.find_peaks(a, prominence=0)
    top = p[np.argsort(props["prominences"])[::-1][:24]]
    la = np.log(np.maximum(a, 1e-300))
    d = 0.5 * (la[top - 1] - la[top + 1]) / (la[top - 1] - 2 * la[top] + la[top + 1])
    return np.sort((top + d) * fs / len(x))
"""

COMPUTE = NUMPY_PATH + r"""
x = np.fromfile(sys.argv[1], dtype=np.float64); fs = float(sys.argv[2])
analyse(x, fs)  # warm (first-call costs)
t0 = time.perf_counter(); f = analyse(x, fs); dt = time.perf_counter() - t0
print(json.dumps({"compute_s": dt, "peaks": len(f)}))
"""

COMMAND = r"""
import sys
""" + NUMPY_PATH + r"""
import scipy.io
path, key, fs = sys.argv[1], sys.argv[2], float(sys.argv[3])
m = scipy.io.loadmat(path)
x = (m[key] if "." not in key else m[key.split(".")[0]][0, 0][key.split(".")[1]]).ravel().astype(float)
print(len(analyse(x, fs)))
"""

# (label, path under data/real, variable, rate or None (stored in the file), rpm for labels)
RECORDS = [
    ("CWRU 105, 12 kHz, 10 s", "AaronCosmos-wdcnn_bearning_fault_diagnosis/12k_Drive_End_IR007_0_105.mat",
     "X105_DE_time", 12000.0, 1797.0),
    ("CWRU 109, 48 kHz, 5 s", "XiongMeijing-CWRU-1/IR007_0.mat", "X109_DE_time", 48000.0, 1796.0),
    ("MFPT IS bearing, 48.8 kHz, 10 s", "Tan-Qiyu-Mechanical_Fault_Diagnosis_Dataset/IntermediateSpeedBearing.mat",
     "bearing.gs", None, None),
]


def median_time(cmd, repeat):
    ts = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True)
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--roughvib", default="build/bin/roughvib")
    ap.add_argument("--signal-bench", default="build/bin/signal_bench")
    ap.add_argument("--shared", default="../shared")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--json")
    a = ap.parse_args()
    import numpy as np
    import scipy.io
    rows = []
    tmp = tempfile.mkdtemp(prefix="roughvib-peaks-bench-")
    for label, rel, key, rate, rpm in RECORDS:
        path = os.path.join(a.shared, "data", "real", rel)
        if not os.path.exists(path):
            print(f"skip {label}: {path} absent")
            continue
        m = scipy.io.loadmat(path, mat_dtype=True)
        if "." in key:
            s = m[key.split(".")[0]][0, 0]
            x = s[key.split(".")[1]].ravel().astype(np.float64)
            fs = float(s["sr"].ravel()[0])
        else:
            x, fs = m[key].ravel().astype(np.float64), rate
        raw = os.path.join(tmp, "x.f64")
        x.tofile(raw)
        ours, theirs = [], []
        for _ in range(a.repeat):
            cmd = [a.signal_bench, "peaks", raw, os.path.join(tmp, "o.f64"), "--fs", repr(fs), "--threads", "1"]
            if rpm:
                cmd += ["--rpm", repr(rpm)]
            ours.append(json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)["compute_s"])
            theirs.append(json.loads(subprocess.run([PY, "-c", COMPUTE, raw, repr(fs)], check=True, capture_output=True,
                                                    text=True).stdout)["compute_s"])
        rv = [a.roughvib, "peaks", path, "--json"] + (["--rate-Hz", repr(fs)] if rate else [])
        cmd_ours = median_time(rv, a.repeat)
        cmd_theirs = median_time([PY, "-c", COMMAND, path, key, repr(fs)], a.repeat)
        row = {"record": label, "samples": len(x), "compute_roughvib_s": statistics.median(ours),
               "compute_numpy_s": statistics.median(theirs), "command_roughvib_s": cmd_ours,
               "command_python_s": cmd_theirs}
        row["compute_ratio"] = row["compute_roughvib_s"] / row["compute_numpy_s"]
        row["command_ratio"] = cmd_ours / cmd_theirs
        rows.append(row)
        print(f"{label:34s} N={len(x):7d}  compute {row['compute_roughvib_s']:.3f} s vs numpy {row['compute_numpy_s']:.3f} s "
              f"({row['compute_ratio']:.1f}x)  command {cmd_ours:.3f} s vs python {cmd_theirs:.3f} s ({row['command_ratio']:.2f}x)")
    out = {"date_utc": datetime.datetime.utcnow().isoformat(timespec="seconds"), "host": platform.node(),
           "cpus": os.cpu_count(), "repeat": a.repeat, "rows": rows}
    if a.json:
        with open(a.json, "w") as f:
            json.dump(out, f, indent=1)


if __name__ == "__main__":
    sys.exit(main())
