#!/usr/bin/env python3
"""The real non-MAT recordings of shared/data/real (MANIFEST.md #8-#10: UFF 58b, LVM, TDMS)
imported by roughvib with no flags, checked against what the MANIFEST states of them (written by
someone reading the bytes, not by roughvib), plus the three largest spectral lines from
`roughvib peaks` against the numpy/scipy reading in real_common.lines. The IMS table (#7) is in
tests/io/csv tests, the MAT files (#1-#6) in real_mat_test.py.

usage: real_files_test.py ROUGHVIB SHARED_DIR KEY     KEY: uff | lvm | tdms
Skips (exit 77 with a message) when SHARED_DIR/data/real is absent. /usr/bin/python3 (numpy,
scipy, h5py).
"""
import json
import os
import sys
import tempfile

import h5py
import numpy as np

import real_common
from real_common import need

# key: (path, channel the spectral check reads, band [Hz] of the check, extra peaks flags). The
# TDMS carriage was idle: its lines sit ~30 dB under what the default --min-snr-dB 12 keeps
# (which, as issue 14 notes, is not the reported snr_dB), so the check lowers the threshold.
FILES = {
    "uff": ("ladisk-pyuff/MPSTD#Set001_2024_10_08_10_27_07.uff", "MPS set1 Dof1", (20.0, 1000.0), []),
    "lvm": ("ladisk-lvm_read/long_single_header_multi_ch.lvm", "m_1", (5.0, 400.0), []),
    "tdms": ("dnvgl-qats/data.tdms", "Slot 14 AI36-AI44", (0.5, 40.0), ["--min-snr-dB", "0"]),
}
# As in real_mat_test.py: both estimators maximise a windowed spectrum, 0.02 Hz apart at most on
# stationary lines (UFF bins 0.0144 Hz, TDMS 0.0046 Hz). The LVM is a hammer test: two impacts
# whose modes decay, not tones; there the single-tone ML frequency and the DTFT maximum differ by
# up to a third of its 0.0625 Hz bin (0.0202 Hz measured on the 235.8 Hz mode): 0.025 Hz.
FREQ_TOL_HZ = {"uff": 0.02, "lvm": 0.025, "tdms": 0.02}

roughvib, shared, key = sys.argv[1], sys.argv[2], sys.argv[3]
rel, check_channel, band, peaks_flags = FILES[key]
path = os.path.join(shared, "data", "real", rel)
if not os.path.exists(path):
    print(f"SKIP: {path} absent (shared/data/real not available; set ROUGHVIB_SHARED_DIR)")
    sys.exit(77)

tmp = tempfile.mkdtemp(prefix="roughvib-real-")
h5 = os.path.join(tmp, key + ".h5")
real_common.run(roughvib, ["import", path, "-o", h5])  # no flag: each file states its time base
with h5py.File(h5, "r") as f:
    ch = {g.attrs["name"]: g for g in (f["channels"][k] for k in sorted(f["channels"]))}
    names = list(ch)
    data = {n: ch[n]["data"][()] for n in names}
    rate = {n: ch[n]["starting_time"].attrs["rate"] for n in names}
    unit = {n: ch[n].attrs["unit"] for n in names}
    attrs = {n: json.loads(ch[n].attrs.get("attributes", "{}")) for n in names}

if key == "uff":
    # MANIFEST #8: 4 acceleration histories (m/s^2), IDs "MPS set1 Dof1..Dof4", dx 3.125e-4 s, 222,400 each.
    need(names == [f"MPS set1 Dof{i}" for i in range(1, 5)], f"uff: channels {names}")
    need(all(len(data[n]) == 222400 for n in names), "uff: 222,400 samples each (69.5 s)")
    need(all(abs(rate[n] - 3200) < 1e-9 for n in names), "uff: 3200 Hz")
    need(all(unit[n] == "m/s^2" for n in names), "uff: m/s^2")
    need(min(np.mean(data[n]) for n in names) < -0.3, "uff: the large DC offset the MANIFEST notes (-0.317 m/s^2)")
elif key == "lvm":
    # MANIFEST #9: channels F [g], m_1, m_2 [m/s^2], Delta_X 0.000977 s, 16,384 rows (two 8192-sample
    # records under one header).
    need(names == ["F", "m_1", "m_2"], f"lvm: channels {names}")
    need(all(len(data[n]) == 16384 for n in names), "lvm: 16,384 rows each")
    need(all(abs(rate[n] - 1 / 0.000977) < 1e-6 for n in names), "lvm: 1 / Delta_X = 1023.54 Hz")
    need(all(unit[n] == "m/s^2" for n in names), "lvm: g and m/s^2 both in m/s^2")
    # First values from the file's own text, parsed here (after the second End_of_Header).
    text = open(path, encoding="latin-1").read().split("***End_of_Header***")[-1].strip().splitlines()
    rows = [r.split("\t") for r in text[1:4]]  # text[0]: the column headings
    for i, n in enumerate(["F", "m_1", "m_2"]):
        scale = 9.80665 if n == "F" else 1.0
        want = [float(r[1 + i]) * scale for r in rows]
        need(np.allclose(data[n][:3], want, rtol=1e-12, atol=0), f"lvm: first values of {n} {want}")
else:
    # MANIFEST #10: group Wagon 55: Time (timestamps from 2019-12-27 13:09:42.66 UTC over 215.586 s,
    # dt 0.008-0.012 s), Wagon Master Position (constant 7.0086), two Slot 14 channels (~0.092,
    # ~0.096), Load Cell 4040. 1 (integer counts 364-395); 21,560 samples each.
    need(names == ["Wagon Master Position", "Slot 14 AI36-AI44", "Slot 14 AI38-AI56", "Load Cell 4040. 1"],
         f"tdms: channels {names} (Time is the time base, not a channel)")
    need(all(len(data[n]) == 21560 for n in names), "tdms: 21,560 samples each")
    n0 = names[0]
    span = (21560 - 1) / rate[n0]
    need(abs(span - 215.586) < 0.01, f"tdms: {span:.3f} s spanned, as the timestamps (215.586 s)")
    a = attrs[n0]
    need(a["time_base_from"] == "timestamp channel /'Wagon 55'/'Time'", "tdms: time base from the Time channel")
    need(a["start_time"].startswith("2019-12-27T13:09:42.6"), f"tdms: starts {a['start_time']}")
    dt = 1 / rate[n0]
    need(0.5e-3 < a["time_jitter_max_s"] < 0.25 * dt, f"tdms: stamps within {a['time_jitter_max_s']:.2e} s of the grid")
    need(np.allclose(data[n0], 7.0086, atol=1e-4), "tdms: Wagon Master Position constant 7.0086")
    lc = data["Load Cell 4040. 1"]
    need(np.all(lc == np.round(lc)) and lc.min() >= 364 and lc.max() <= 395, "tdms: load cell counts 364..395")
    need(abs(np.mean(data["Slot 14 AI36-AI44"]) - 0.092) < 0.005, "tdms: Slot 14 AI36-AI44 ~0.092")

# The three largest lines: roughvib peaks on the file itself, no flags but the channel and band.
j = json.loads(real_common.run(roughvib, ["peaks", path, "--json", "--channel", check_channel, "--band",
                                          f"{band[0]}:{band[1]}"] + peaks_flags).stdout)
peaks = sorted(j["records"][0]["peaks"], key=lambda p: -p["amplitude"])[:3]
got = [p["frequency_Hz"] for p in peaks]
want = real_common.lines(data[check_channel], rate[check_channel], band)
need(len(got) == 3 and all(abs(g - w) <= FREQ_TOL_HZ[key] for g, w in zip(got, want)),
     f"{key}: {check_channel} three largest lines {np.round(got, 4).tolist()} Hz vs numpy {np.round(want, 4).tolist()} Hz")
