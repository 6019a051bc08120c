#!/usr/bin/env python3
"""A DAQ's own metadata as labs write it (issue 27), through the CLI. Test files are written here
with numpy / scipy.io.savemat (nothing binary is committed); expected values are computed here.

usage: daq_metadata_test.py ROUGHVIB CHECK
  mat-struct      NI-style MAT v5 structs: per-channel `units`/`unit` fields convert the arrays to
                  SI; nested info.load_N / meta.load = '450 mN' fill the operating point, with
                  `*_from`; a conflict with a top-level load_N warns and sets nothing; an unknown
                  unit and a refused `meta.load` warn naming file, variable and value
  csv-load-unit   `# load: 450` (no unit) on a two-file campaign: `analyze` names the line and
                  `info`'s reason; `# load: 450 mN` imports as load_N = 0.45
  foreign-format  .npy, .npz, .xlsx, .xls, .parquet, .pkl, .json: the error names the format and
                  says how to convert it
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import zipfile

import numpy as np

from real_common import fail, need

roughvib, check = sys.argv[1], sys.argv[2]


def run(args, code=0, cwd=None):
    p = subprocess.run([roughvib] + args, capture_output=True, text=True, timeout=300, cwd=cwd)
    if p.returncode != code:
        fail(f"{args}: exit {p.returncode}, expected {code}\nstdout: {p.stdout}\nstderr: {p.stderr}")
    return p.stdout + p.stderr


def info(path):
    return json.loads(run(["info", path, "--json"]))


def samples(path, tmp, channel):
    """The SI samples of `channel` as roughvib imports them (record file read with h5py)."""
    import h5py
    out = os.path.join(tmp, "rec.h5")
    run(["import", path, "-o", out])
    with h5py.File(out, "r") as f:
        for g in f["channels"].values():
            if g.attrs["name"] == channel:
                return g["data"][()]
    fail(f"{path}: no channel {channel} in the record")


tmp = tempfile.mkdtemp(prefix="roughvib-daq-")
try:
    if check == "mat-struct":
        from scipy.io import savemat
        fs = 5000.0
        t = np.arange(2000) / fs
        acc = np.sin(2 * np.pi * 200 * t)            # [m/s^2]
        vel_mm_s = 3.0 * np.cos(2 * np.pi * 200 * t)  # [mm/s]
        a = os.path.join(tmp, "a.mat")
        savemat(a, {
            "accel": {"data": acc.reshape(-1, 1), "units": "m/s^2", "name": "Accel X", "fs": fs},
            "vel": {"data": vel_mm_s.reshape(-1, 1), "Unit": "mm/s", "fs": fs},
            "info": {"load_N": 0.45, "speed_m_s": 16.0, "mass_kg": 2e-3, "surface": "SP400"},
        })
        j = info(a)
        ch = {c["name"]: c for c in j["channels"]}
        need(ch["accel.data"]["unit"] == "m/s^2" and ch["accel.data"]["original_unit"] == "m/s^2",
             f"accel.data unit from accel.units: {ch['accel.data']}")
        need(ch["vel.data"]["unit"] == "m/s" and ch["vel.data"]["original_unit"] == "mm/s",
             f"vel.data unit from vel.Unit: {ch['vel.data']}")
        m = j["metadata"]
        need(m["operating_point"].get("load_N") == 0.45 and m["operating_point"].get("speed_m_s") == 16,
             f"operating point from info.*: {m['operating_point']}")
        need(m["slider"].get("mass_kg") == 2e-3 and m.get("surface") == "SP400",
             f"slider mass and surface from info.*: {m['slider']}, {m.get('surface')}")
        need(m["attributes"].get("load_N_from") == "variable info.load_N",
             f"load_N_from: {m['attributes'].get('load_N_from')}")
        need(not m["warnings"], f"no warnings: {m['warnings']}")
        human = run(["info", a])
        need("load_N_from = \"variable info.load_N\"" in human, f"info shows where load_N came from:\n{human}")
        # mm/s -> m/s is a division by 1000 (io::SiScaler: one rounding), so exact to the last bit.
        got = samples(a, tmp, "vel.data")
        need(np.array_equal(got, vel_mm_s / 1000.0), "vel.data samples = mm/s values / 1000 exactly")
        need(np.array_equal(samples(a, tmp, "accel.data"), acc), "accel.data samples as stored (already SI)")

        # A value with its unit in a string; a looser spelling (`load`, `speed`) needs one.
        b = os.path.join(tmp, "b.mat")
        savemat(b, {"accel": {"data": acc, "units": "g", "fs": fs},
                    "meta": {"load": "450 mN", "speed": "16 m/s"}})
        j = info(b)
        op = j["metadata"]["operating_point"]
        # 450 mN = 450 / 1000 N: one rounding, so within one ulp of 0.45.
        need(abs(op.get("load_N", 0) - 0.45) <= 1e-16 and op.get("speed_m_s") == 16, f"meta.load/speed: {op}")
        need(j["metadata"]["attributes"].get("speed_m_s_from") == "variable meta.speed", "speed_m_s_from")
        # g = 9.80665 m/s^2 exactly (CGPM 1901): one multiplication per sample.
        need(np.allclose(samples(b, tmp, "accel.data"), acc * 9.80665, rtol=1e-15, atol=0), "g -> m/s^2")

        # Conflict: top-level load_N vs info.load_N -> a warning, neither used.
        c = os.path.join(tmp, "c.mat")
        savemat(c, {"x": acc, "fs": fs, "load_N": 0.5, "info": {"load_N": 0.45}})
        j = info(c)
        need("load_N" not in j["metadata"]["operating_point"], "conflicting load_N not set")
        w = " ".join(j["metadata"]["warnings"])
        need("variables for load_N disagree" in w and "info.load_N = 0.45 N" in w and "load_N = 0.5 N" in w,
             f"conflict warning: {w}")

        # Unknown unit; a refused looser spelling (a unit of another quantity).
        d = os.path.join(tmp, "d.mat")
        savemat(d, {"accel": {"data": acc, "units": "furlong/fortnight", "fs": fs},
                    "meta": {"load": "3 bar"}})
        j = info(d)
        ch = j["channels"][0]
        need(ch["unit"] == "" and ch["original_unit"] == "furlong/fortnight", f"unknown unit kept empty: {ch}")
        w = j["metadata"]["warnings"]
        need(any(d in x and "variable accel.units = \"furlong/fortnight\"" in x and "--units" in x for x in w),
             f"unknown unit warning names file, variable, value and the fix: {w}")
        need(any("variable meta.load = \"3 bar\"" in x and "is a unit of pressure, not of force" in x for x in w),
             f"meta.load refused: {w}")
        need("load_N" not in j["metadata"]["operating_point"], "3 bar not a load")
        nu = j["metadata"]["attributes"].get("metadata_not_used", [])
        need(len(nu) == 1 and nu[0]["key"] == "load_N", f"metadata_not_used: {nu}")
        print("ok mat-struct")
    elif check == "csv-load-unit":
        camp = os.path.join(tmp, "camp")
        os.makedirs(camp)
        rate, f0 = 10000.0, 150.0
        t = np.arange(int(rate * 1.0)) / rate
        x = 5.0 * np.sin(2 * np.pi * f0 * t)
        for name, load in (("a.csv", "450"), ("b.csv", "450 mN")):
            with open(os.path.join(camp, name), "w") as f:
                f.write(f"# speed_m_s: 16\n# load: {load}\n")
                f.write("time_s,displacement [um]\n")
                np.savetxt(f, np.column_stack([t, x]), delimiter=",", fmt=["%.8g", "%.5f"])
        j = info(os.path.join(camp, "b.csv"))
        need(abs(j["metadata"]["operating_point"].get("load_N", 0) - 0.45) <= 1e-16,
             f"# load: 450 mN -> load_N 0.45: {j['metadata']['operating_point']}")
        human = run(["info", os.path.join(camp, "a.csv")])
        need("a.csv:2: header line \"# load: 450\" looks like metadata but is not understood (no unit: write "
             "it after the number" in human, f"info gives the reason:\n{human}")
        manifest = {"name": "camp", "slider": {"mass_kg": 2e-3, "kl": 0.2, "kr": 0.25},
                    "analysis": {"band_lo_Hz": 50, "band_hi_Hz": 1000},
                    "recordings": [{"file": "a.csv"}, {"file": "b.csv"}]}
        with open(os.path.join(camp, "campaign.json"), "w") as f:
            json.dump(manifest, f)
        out = run(["analyze", camp, "-o", os.path.join(tmp, "out")], code=2)
        want = ("load_N [N] is given neither in the manifest nor in the recording's metadata; the recording's "
                "header line \"# load: 450\" (line 2) was not used: no unit: write it after the number, e.g. "
                "\"450 N\"")
        need(want in out, f"analyze names the line and the reason:\n{out}\nwanted: {want}")
        need("add \"load_N\" to this recording or correct it in the file" in out, f"the fix:\n{out}")
        print("ok csv-load-unit")
    elif check == "foreign-format":
        arr = np.column_stack([np.arange(4) / 1000.0, np.ones(4)])
        files = {}
        np.save(os.path.join(tmp, "x.npy"), arr)
        files["x.npy"] = ("NumPy .npy array", "numpy.savetxt('x.csv', a, delimiter=','")
        np.savez(os.path.join(tmp, "x.npz"), a=arr)
        files["x.npz"] = ("NumPy .npz archive", "scipy.io.savemat('x.mat'")
        with zipfile.ZipFile(os.path.join(tmp, "book.xlsx"), "w") as z:  # the members an .xlsx opens with
            z.writestr("[Content_Types].xml", "<Types/>")
            z.writestr("xl/workbook.xml", "<workbook/>")
        files["book.xlsx"] = ("Excel workbook (.xlsx)", "Save As > CSV")
        with open(os.path.join(tmp, "old.xls"), "wb") as f:  # OLE2 compound file signature
            f.write(bytes.fromhex("D0CF11E0A1B11AE1") + bytes(504))
        files["old.xls"] = ("Excel 97-2003 workbook", "Save As > CSV")
        with open(os.path.join(tmp, "t.parquet"), "wb") as f:  # Parquet opens and ends with PAR1
            f.write(b"PAR1" + bytes(64) + b"PAR1")
        files["t.parquet"] = ("Apache Parquet table", "to_csv('t.csv', index=False)")
        import pickle
        with open(os.path.join(tmp, "p.pkl"), "wb") as f:
            pickle.dump({"a": [1.0, 2.0]}, f, protocol=4)
        files["p.pkl"] = ("Python pickle", "numpy.savetxt('p.csv'")
        with open(os.path.join(tmp, "d.json"), "w") as f:
            json.dump({"accel": [1, 2, 3], "fs": 1000}, f)
        files["d.json"] = ("JSON document", "CSV table with a time column")
        for name, (fmt, how) in files.items():
            out = run(["info", os.path.join(tmp, name)], code=2)
            need(f"{name}: recognised as {fmt}" in out and how in out and "roughvib reads CSV/TSV" in out,
                 f"{name}: error names {fmt!r} and says {how!r}:\n{out}")
            print(f"ok {name}: {out.strip().splitlines()[-1][:160]}")
    else:
        fail(f"unknown check {check}")
finally:
    shutil.rmtree(tmp, ignore_errors=True)
