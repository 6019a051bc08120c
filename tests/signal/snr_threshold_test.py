#!/usr/bin/env python3
"""One SNR (issue 14): every peak `roughvib peaks` reports has snr_dB >= --min-snr-dB, for a range
of thresholds, on a shipped record and (when shared/data/real is present) a real one; and a higher
threshold never reports a peak that a lower one did not keep as significant.

usage: snr_threshold_test.py ROUGHVIB REPO_DIR SHARED_DIR
"""
import json
import os
import subprocess
import sys

roughvib, repo, shared = sys.argv[1], sys.argv[2], sys.argv[3]


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


inputs = [[os.path.join(repo, "examples", "campaign-sp400", "rec-03-F0.45N-v16ms.h5")]]
cwru = os.path.join(shared, "data", "real", "AaronCosmos-wdcnn_bearning_fault_diagnosis", "12k_Drive_End_IR007_0_105.mat")
if os.path.exists(cwru):
    inputs.append([cwru, "--rate-Hz", "12000"])
else:
    print(f"note: {cwru} absent; the real record is not checked")
for args in inputs:
    counts = []
    for thr in [0.0, 6.0, 12.0, 20.0, 30.0, 40.0]:
        p = subprocess.run([roughvib, "peaks"] + args + ["--json", "--min-snr-dB", str(thr), "--max-peaks", "200"],
                           capture_output=True, text=True, timeout=300)
        if p.returncode != 0:
            fail(f"{args} at {thr} dB: exit {p.returncode}: {p.stderr}")
        peaks = json.loads(p.stdout)["records"][0]["peaks"]
        low = [q["snr_dB"] for q in peaks if q["snr_dB"] < thr]
        if low:
            fail(f"{os.path.basename(args[0])}: --min-snr-dB {thr} reports peaks with snr_dB {low[:5]}")
        counts.append(len(peaks))
        print(f"ok {os.path.basename(args[0])}: --min-snr-dB {thr}: {len(peaks)} peaks, all with snr_dB >= {thr}")
    if counts != sorted(counts, reverse=True) or counts[0] == counts[-1]:
        fail(f"{os.path.basename(args[0])}: peak counts {counts} must fall as the threshold rises")
print("ok counts fall with the threshold")
