#!/usr/bin/env python3
"""CLI checks of info/import/validate/export that need h5py or h5dump (run with /usr/bin/python3).

usage: cli_io_test.py ROUGHVIB CHECK DATA_DIR [SHARED_DIR]
  info-json        `info --json` contract on CSV, LVM and UFF inputs
  round-trip       import (metadata flags) -> validate -> h5py/h5dump read -> export -> exact values
  raw-integers     an NWB-style int16 dataset with conversion/offset, written by h5py, reads scaled
  validate-broken  h5py removes a required attribute: validate exits 2 naming object and attribute
  atomic           a failed import leaves neither output nor temporary file
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

from real_common import fail, need

roughvib, check, data = sys.argv[1], sys.argv[2], sys.argv[3]
shared = sys.argv[4] if len(sys.argv) > 4 else ""


def run(args, code=0):
    p = subprocess.run([roughvib] + args, capture_output=True, text=True, timeout=120)
    if p.returncode != code:
        fail(f"{args}: exit {p.returncode}, expected {code}\nstdout: {p.stdout}\nstderr: {p.stderr}")
    return p.stdout + p.stderr


tmp = tempfile.mkdtemp(prefix="roughvib-cli-io-")
try:
    if check == "info-json":
        inputs = [os.path.join(data, "run.csv")]
        for rel in ["ladisk-lvm_read/short.lvm", "ladisk-pyuff/Sample_UFF58b_bin.uff"]:
            p = os.path.join(shared, "data/peers", rel)
            if os.path.exists(p):
                inputs.append(p)
            else:
                print("skip (absent):", p)
        for f in inputs:
            j = json.loads(run(["info", f, "--json"]))
            need(set(["format", "channels", "metadata"]) <= set(j), f"{f}: format/channels/metadata keys")
            for c in j["channels"]:
                need(set(["name", "samples", "rate_Hz", "unit", "t0_s"]) <= set(c), f"{f}: channel {c['name']} keys")
        j = json.loads(run(["info", inputs[0], "--json"]))
        need(j["format"] == "csv", "csv format")
        need([c["name"] for c in j["channels"]] == ["gap", "force"], "csv channel names")
        need(j["channels"][0]["unit"] == "m" and j["channels"][1]["unit"] == "N", "SI units")
        need(abs(j["channels"][0]["rate_Hz"] - 25000) < 1e-6, "rate 25 kHz from the time column")
        m = j["metadata"]
        need(m["operating_point"] == {"load_N": 0.45, "speed_m_s": 16, "spindle_rpm": 3600}, "operating point")
        need(m["surface"] == "SP400" and m["gauge"]["model"] == "ADE 3046", "surface and gauge")
        if len(inputs) > 2:
            u = json.loads(run(["info", inputs[2], "--json"]))
            need(u["format"] == "uff58" and u["channels"][0]["samples"] == 79292, "uff58b info")
    elif check == "round-trip":
        import h5py
        import numpy as np
        src = os.path.join(data, "run.csv")
        h5 = os.path.join(tmp, "run.h5")
        run(["import", src, "--load-N", "0.45", "--set", "slider_mass_kg=4e-5", "-o", h5])
        run(["validate", h5])
        v = json.loads(run(["validate", h5, "--json"]))
        need(v["valid"] and v["problems"] == [], "validate --json")
        with h5py.File(h5, "r") as f:
            need(f.attrs["schema"] == "roughvib.record", "root schema attribute via h5py")
            prov = json.loads(f.attrs["provenance"])
            need(prov.get("tool") == "roughvib" and "roughvib import" in prov.get("command", ""), "provenance")
            g = f["channels/ch0000"]
            need(g.attrs["name"] == "gap" and g.attrs["original_unit"] == "um", "channel attrs")
            d = g["data"]
            need(d.chunks is not None and d.compression == "gzip", "chunked + deflate")
            need(d.attrs["unit"] == "m" and d.attrs["conversion"] == 1.0, "NWB unit/conversion")
            st = g["starting_time"]
            need(abs(st.attrs["rate"] - 25000) < 1e-6 and st.attrs["unit"] == "seconds", "starting_time rate")
            want = np.array([1.25, -2.5, 3.125, 0.1, -0.30000000000000004, 12.75]) / 1e6
            need(np.array_equal(d[()], want), "samples = um / 1e6, bit-identical")
            need(f["metadata/operating_point/load_N"][()] == 0.45, "load_N dataset")
            need(f["metadata/operating_point/load_N"].attrs["units"] == "N", "NeXus @units")
            need(f["metadata/slider/mass_kg"][()] == 4e-5, "--set slider_mass_kg")
            need(f["metadata/surface"][()].decode() == "SP400", "surface")
        if shutil.which("h5dump"):
            p = subprocess.run(["h5dump", "-H", h5], capture_output=True, text=True)
            need(p.returncode == 0 and "starting_time" in p.stdout, "h5dump reads the layout")
        else:
            print("skip: h5dump absent")
        out = os.path.join(tmp, "out.csv")
        run(["export", h5, "-o", out])
        lines = open(out).read().splitlines()
        need(lines[0] == "time_s,gap_m,force_N", "export heading time_s,<channel>_<unit>")
        vals = [float(x.split(",")[1]) for x in lines[1:]]
        need(np.array_equal(np.array(vals), want), "export values round-trip exactly (%.17g)")
        # Re-import the export: same samples again.
        h5b = os.path.join(tmp, "again.h5")
        run(["import", out, "-o", h5b])
        with h5py.File(h5b, "r") as f:
            need(np.array_equal(f["channels/ch0000/data"][()], want), "export -> import is exact")
        run(["export", h5, "--channel", "force", "-o", out])
        need(open(out).readline().strip() == "time_s,force_N", "export --channel")
    elif check == "raw-integers":
        import h5py
        import numpy as np
        h5 = os.path.join(tmp, "raw.h5")
        out = os.path.join(tmp, "w.h5")
        run(["import", os.path.join(data, "run.csv"), "--channel", "gap", "-o", out])
        shutil.copy(out, h5)
        with h5py.File(h5, "r+") as f:
            g = f["channels/ch0000"]
            attrs = dict(g["data"].attrs)
            del g["data"]
            raw = np.array([-32768, -1, 0, 1, 12345, 32767], dtype=np.int16)
            d = g.create_dataset("data", data=raw, chunks=(6,), compression="gzip")
            for k, v in attrs.items():
                d.attrs[k] = v
            d.attrs["conversion"] = 50e-6 / 32768
            d.attrs["offset"] = 1e-6
        run(["validate", h5])
        run(["export", h5, "-o", os.path.join(tmp, "raw.csv")])
        vals = [float(l.split(",")[1]) for l in open(os.path.join(tmp, "raw.csv")).read().splitlines()[1:]]
        want = raw.astype(np.float64) * (50e-6 / 32768) + 1e-6
        need(np.array_equal(np.array(vals), want), "int16 * conversion + offset")
    elif check == "validate-broken":
        import h5py
        h5 = os.path.join(tmp, "b.h5")
        run(["import", os.path.join(data, "run.csv"), "-o", h5])
        with h5py.File(h5, "r+") as f:
            del f["channels/ch0001/starting_time"].attrs["rate"]
            f["channels/ch0000"].create_dataset("stray", data=[1, 2])
        msg = run(["validate", h5], code=2)
        need("/channels/ch0001/starting_time: attribute rate missing" in msg, "names object and attribute")
        need("/channels/ch0000/stray: unexpected dataset" in msg, "names the unexpected object")
    elif check == "atomic":
        out = os.path.join(tmp, "x.h5")
        msg = run(["import", os.path.join(data, "nan.csv"), "-o", out], code=2)
        need("nan.csv:4: column 2 (\"gap\"): value \"nan\" is not finite" in msg, "NaN named with line")
        need(os.listdir(tmp) == [], "no output and no temporary file")
    else:
        fail("unknown check " + check)
finally:
    shutil.rmtree(tmp, ignore_errors=True)
