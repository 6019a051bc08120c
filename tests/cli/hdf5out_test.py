#!/usr/bin/env python3
"""HDF5 outputs of the CLI, read back with h5py (independent of roughvib's reader).

usage: hdf5out_test.py ROUGHVIB CHECK [args]
  simulate-h5 SCENE            RUN.h5 layout (data_schema/run.md) against --json and the CSV output
  spectrum-h5 WORKDIR          SPECTRUM.h5 (data_schema/spectrum.md) equals the CSV output
  spectrum-stream WORKDIR      Welch streamed from a 16 Mi-sample record: peak RSS well below the
                               record's size, PSD equal to scipy.signal.welch
  sweep-mpi SWEEP WORKDIR      sweep under `mpirun -np 2` equals the threaded runs (data_schema/sweep.md)
  import-rate WORKDIR           `import --rate-Hz` for CSV and MAT records without a time base
  schema SCHEMA FILE... [--invalid FILE...]  FILEs validate against the JSON schema, the others do not
"""
import json
import os
import resource
import shutil
import subprocess
import sys

import h5py
import numpy as np

roughvib = sys.argv[1]
check = sys.argv[2]
args = sys.argv[3:]


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def run(cli, env=None, prefix=()):
    p = subprocess.run(list(prefix) + [roughvib] + cli, capture_output=True, text=True, timeout=300, env=env)
    if p.returncode != 0:
        fail(f"{' '.join(list(prefix) + cli)} exited {p.returncode}\nstdout: {p.stdout}\nstderr: {p.stderr}")
    return p.stdout


def attr(obj, name):
    v = obj.attrs[name]
    return v.decode() if isinstance(v, bytes) else v


def read_csv(path):
    """Columns by header name of a roughvib CSV ('#' comment lines first), as float64 arrays."""
    lines = [l for l in open(path) if not l.startswith("#")]
    names = lines[0].strip().split(",")
    data = np.array([[float(v) for v in l.split(",")] for l in lines[1:] if l.strip()])
    return {n: data[:, k] for k, n in enumerate(names)}, names


def workdir(path):
    shutil.rmtree(path, ignore_errors=True)
    os.makedirs(path)
    return path


if check == "simulate-h5":
    scene = args[0]
    wd = workdir(args[1])
    h5, csv = os.path.join(wd, "run.h5"), os.path.join(wd, "run.csv")
    sets = ["--set", "duration_s=0.002"]
    j = json.loads(run(["simulate", scene, "--json", "-o", h5] + sets))
    run(["simulate", scene, "-o", csv] + sets)
    with h5py.File(h5, "r") as f:
        if attr(f, "schema") != "roughvib.record" or attr(f["simulation"], "schema") != "roughvib.run":
            fail("schema attributes")
        names = [attr(f["channels"][g], "name") for g in sorted(f["channels"])]
        if names != j["scene"]["output"]["channels"]:
            fail(f"channels {names}, scene asks {j['scene']['output']['channels']}")
        units = {"x": "m", "phi": "rad", "xdot": "m/s", "phidot": "rad/s"}
        table, _ = read_csv(csv)
        rate = j["scene"]["output"]["sample_rate_Hz"]
        for g in sorted(f["channels"]):
            ch = f["channels"][g]
            name = attr(ch, "name")
            if attr(ch, "unit") != units[name] or attr(ch["data"], "units") != units[name]:
                fail(f"{name}: unit {attr(ch, 'unit')}")
            if ch["starting_time"].attrs["dt_s"] != 1.0 / rate:
                fail(f"{name}: dt_s {ch['starting_time'].attrs['dt_s']} != 1/{rate}")
            col = name + "_" + units[name].replace("/", "_")
            if not np.array_equal(ch["data"][:], table[col]):
                fail(f"{name}: HDF5 series differs from the CSV output")
        print("ok channels", names, "samples", len(table["time_s"]))
        sim = f["simulation"]
        prov = json.loads(attr(sim, "provenance"))
        for k in ["version", "git", "command", "scene_file", "overrides", "seeds", "wall_s", "simulated_s"]:
            if k not in prov:
                fail(f"provenance lacks {k}: {prov}")
        if prov["overrides"] != ["duration_s=0.002"] or json.loads(attr(sim, "scene"))["duration_s"] != 0.002:
            fail("overrides / scene not recorded")
        s = sim["summary"]
        if s["impacts"][()] != j["impacts"] or s["regime"][()].decode() != j["regime"]:
            fail("summary impacts/regime differ from --json")
        for key in ["peaks_xdot_Hz", "peaks_phidot_Hz"]:
            if list(s[key][:]) != j[key] or attr(s[key], "units") != "Hz":
                fail(f"{key}: {list(s[key][:])} vs {j[key]}")
        if j["impact_period_s"] is not None and s["impact_period_s"][()] != j["impact_period_s"]:
            fail("impact_period_s differs")
        if json.loads(attr(s, "json"))["max_penetration_m"] != j["max_penetration_m"]:
            fail("summary @json differs")
        im = sim["impacts"]
        n = im.attrs["count"]
        if im.attrs["recorded"] == 1 and n != j["impacts"]:
            fail(f"impact log has {n} rows, summary says {j['impacts']}")
        off = im["contact_offset"][:]
        t = im["t_s"][:]
        if len(off) != n + 1 or off[0] != 0 or off[-1] != len(im["contact"]) or np.any(np.diff(off) < 1):
            fail("contact_offset is not a CSR row pointer with >= 1 contact per impact")
        if n > 1 and np.any(np.diff(t) <= 0):
            fail("impact times not increasing")
        if np.any(im["normal_N_s"][:] < 0) or attr(im["normal_N_s"], "units") != "N s":
            fail("normal impulses negative or unit missing")
        gap = im["gap_m"][:]
        if len(gap) != len(im["contact"]) or attr(im["gap_m"], "units") != "m" or (n and np.max(gap) > 1e-12):
            fail(f"gap_m: one per contact, in m, none above the 1e-12 m contact tolerance (max {np.max(gap) if n else None})")
        if len(im["x_m"][:]) != n or len(im["phi_rad"][:]) != n:
            fail("x_m / phi_rad: one per impact")
        lcp = im["lcp_size"][:]
        sizes = {int(k): v for k, v in j["lcp_sizes"].items()}
        print("ok impacts", n, "lcp sizes used", sizes, "in log", sorted(set(lcp.tolist())))
    run(["validate", h5])
    print("ok validate")
elif check == "spectrum-h5":
    wd = workdir(args[0])
    rec = os.path.join(wd, "rec.csv")
    fs, n = 10000.0, 8192
    tt = np.arange(n) / fs
    rng = np.random.default_rng(7)
    x = 2e-6 * np.sin(2 * np.pi * 1234.5 * tt) + 1e-8 * rng.standard_normal(n)
    np.savetxt(rec, np.column_stack([tt, x]), delimiter=",", header="time_s,displacement_m", comments="", fmt="%.17g")
    for mode, extra in [("amplitude", ["--window", "flattop"]), ("welch-psd", ["--welch", "1024,512", "--confidence", "0.95"])]:
        h5, csv = os.path.join(wd, mode + ".h5"), os.path.join(wd, mode + ".csv")
        run(["spectrum", rec, "-o", h5] + extra)
        run(["spectrum", rec, "-o", csv] + extra)
        table, cols = read_csv(csv)
        with h5py.File(h5, "r") as f:
            if attr(f, "schema") != "roughvib.spectrum" or attr(f, "kind") != mode:
                fail(f"{mode}: schema/kind")
            json.loads(attr(f, "provenance"))
            if not np.array_equal(f["frequency_Hz"][:], table["frequency_Hz"]):
                fail(f"{mode}: frequencies differ from CSV")
            for name, col in zip(["amplitude"] if mode == "amplitude" else ["psd", "lower", "upper"], cols[1:]):
                # Two processes: FFTW_MEASURE may pick another algorithm in each (rounding
                # ~1e-15 per FFT, summed over 15 segments), so the runs agree to 1e-12, not bitwise.
                got, want = f[name][:], table[col]
                rel = np.max(np.abs(got - want) / np.maximum(np.abs(want), 1e-300))
                if rel > 1e-12:
                    fail(f"{mode}: {name} differs from CSV column {col} by {rel} relative")
            if mode == "amplitude":
                a = f["amplitude"][:]
                # Flat-top: amplitude within 1% at any frequency offset (issue 4).
                if abs(a.max() - 2e-6) > 0.01 * 2e-6:
                    fail(f"flat-top peak {a.max()} vs 2e-6")
                print("ok amplitude peak", a.max(), "at", f["frequency_Hz"][int(a.argmax())], "Hz")
            else:
                if f.attrs["segments"] != 15 or f.attrs["confidence_level"] != 0.95 or attr(f, "streaming") != "null":
                    fail("welch attributes")
                print("ok welch", f.attrs["segments"], "segments, dof", f.attrs["dof"])
elif check == "spectrum-stream":
    import scipy.signal
    wd = workdir(args[0])
    rec = os.path.join(wd, "big.h5")
    n, fs = 1 << 24, 1.0e6   # 16 Mi samples: 128 MiB of doubles
    rng = np.random.default_rng(11)
    x = rng.standard_normal(n) + np.sin(2 * np.pi * 12345.0 * np.arange(n) / fs)
    with h5py.File(rec, "w") as f:   # the record layout (data_schema/record.md), written by h5py
        f.attrs.update({"schema": "roughvib.record", "schema_version": "1.0", "source_file": "h5py",
                        "source_format": "hdf5", "provenance": "{}", "attributes": "{}", "warnings": "[]"})
        ch = f.create_group("channels/ch0000")
        ch.attrs.update({"name": "displacement", "unit": "m", "original_unit": "m", "si_scale": 1.0,
                         "si_offset": 0.0, "attributes": "{}"})
        d = ch.create_dataset("data", data=x, chunks=(1 << 16,))
        d.attrs.update({"unit": "m", "units": "m", "conversion": 1.0, "offset": 0.0, "resolution": -1.0})
        st = ch.create_dataset("starting_time", data=0.0)
        st.attrs.update({"rate": fs, "dt_s": 1.0 / fs, "unit": "seconds", "units": "s"})
        f.create_group("metadata/operating_point")
    out = os.path.join(wd, "psd.h5")
    # Peak RSS of the roughvib process alone: measured by a small wrapper process (a child forked
    # from this big python process would report this process's pages as its own peak).
    wrapper = ("import resource, subprocess, sys; p = subprocess.run(sys.argv[1:]); "
               "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss); sys.exit(p.returncode)")
    del x
    p = subprocess.run([sys.executable, "-c", wrapper, roughvib, "spectrum", rec, "--welch", "4096,2048", "--window", "hann",
                        "--chunk-samples", "65536", "-o", out], capture_output=True, text=True, timeout=300)
    if p.returncode != 0:
        fail(f"spectrum exited {p.returncode}: {p.stdout} {p.stderr}")
    peak_kib = int(p.stdout.strip().splitlines()[-1])
    data_kib = n * 8 // 1024
    # Reading the record into memory would need >= 128 MiB; the stream holds one 64 Ki-sample
    # buffer plus one segment (plus the binary's ~20-40 MiB of code, FFTW plans and HDF5 cache).
    if peak_kib > data_kib // 2:
        fail(f"peak RSS {peak_kib} KiB is not well below the record's {data_kib} KiB")
    with h5py.File(out, "r") as f:
        psd = f["psd"][:]
        info = json.loads(attr(f, "streaming"))
        if info is None or info["buffer_samples"] != 65536 or info["reads"] != n // 65536:
            fail(f"not streamed as asked: {info}")
    x = np.random.default_rng(11).standard_normal(n) + np.sin(2 * np.pi * 12345.0 * np.arange(n) / fs)
    fr, ref = scipy.signal.welch(x, fs=fs, window="hann", nperseg=4096, noverlap=2048, detrend="constant")
    rel = np.max(np.abs(psd - ref) / np.abs(ref))
    # scipy sums in another order (and another FFT): agreement to ~1e-12 of each bin.
    if rel > 1e-9:
        fail(f"streamed PSD differs from scipy.signal.welch by {rel} relative")
    print(f"ok streamed 16 Mi samples ({data_kib} KiB) with peak RSS {peak_kib} KiB; max rel diff vs scipy {rel:.2e}")
    # The other read path: a contiguous dataset of raw int16 ADC counts (NWB conversion/offset),
    # read by H5Dread hyperslabs instead of raw chunks.
    small = os.path.join(wd, "adc.h5")
    counts = np.round(3000 * np.sin(2 * np.pi * 777.0 * np.arange(100000) / fs) + rng.normal(0, 50, 100000)).astype(np.int16)
    with h5py.File(small, "w") as f:
        f.attrs.update({"schema": "roughvib.record", "schema_version": "1.0", "source_file": "h5py",
                        "source_format": "hdf5", "provenance": "{}", "attributes": "{}", "warnings": "[]"})
        ch = f.create_group("channels/ch0000")
        ch.attrs.update({"name": "displacement", "unit": "m", "original_unit": "m", "si_scale": 1.0,
                         "si_offset": 0.0, "attributes": "{}"})
        d = ch.create_dataset("data", data=counts)
        d.attrs.update({"unit": "m", "units": "m", "conversion": 1e-9, "offset": 2e-6, "resolution": 1e-9})
        st = ch.create_dataset("starting_time", data=0.0)
        st.attrs.update({"rate": fs, "dt_s": 1.0 / fs, "unit": "seconds", "units": "s"})
        f.create_group("metadata/operating_point")
    out2 = os.path.join(wd, "adc-psd.h5")
    run(["spectrum", small, "--welch", "1000,500", "--chunk-samples", "7000", "-o", out2])
    _, ref2 = scipy.signal.welch(counts * 1e-9 + 2e-6, fs=fs, window="hann", nperseg=1000, noverlap=500)
    with h5py.File(out2, "r") as f:
        rel2 = np.max(np.abs(f["psd"][:] - ref2) / np.abs(ref2))
        if rel2 > 1e-9 or json.loads(attr(f, "streaming"))["reads"] != 15:
            fail(f"contiguous int16 record: rel diff {rel2}, streaming {attr(f, 'streaming')}")
    print(f"ok contiguous int16 record streamed in 7000-sample hyperslabs: max rel diff vs scipy {rel2:.2e}")
elif check == "sweep-mpi":
    sweep = args[0]
    wd = workdir(args[1])
    mpirun = shutil.which("mpirun")
    t1, t2, m2 = (os.path.join(wd, n) for n in ["threads1.h5", "threads2.h5", "mpi2.h5"])
    j = json.loads(run(["sweep", sweep, "-o", t2, "--threads", "2", "--json"]))
    run(["sweep", sweep, "-o", t1, "--threads", "1"])
    runs = [t1]
    if mpirun is None:
        print("SKIP mpirun part: mpirun not found (Debian: apt-get install openmpi-bin libopenmpi-dev)")
    else:
        env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
                   OMPI_MCA_btl_vader_single_copy_mechanism="none", OMPI_MCA_rmaps_base_oversubscribe="1")
        run(["sweep", sweep, "-o", m2, "--threads", "1"], env=env,
            prefix=[mpirun, "-np", "2", "--oversubscribe", "--mca", "btl", "self,vader", "--mca", "plm_rsh_agent", "false"])
        runs.append(m2)

    def content(path):
        items = {}
        with h5py.File(path, "r") as f:
            def visit(name, obj):
                if name.startswith("timing"):
                    return
                for k, v in obj.attrs.items():
                    if not (name == "" and k == "provenance"):
                        items[(name, "@" + k)] = v
                if isinstance(obj, h5py.Dataset):
                    items[(name, "data")] = obj[()]
            visit("", f)
            f.visititems(visit)
            return items, f["timing/rank"][:]

    ref, _ = content(t2)
    if ref[("", "@points")] != j["points"] or j["points"] != 8:
        fail("points")
    for other in runs:
        got, ranks = content(other)
        if set(got) != set(ref):
            fail(f"{other}: objects differ: {set(got) ^ set(ref)}")
        for k in ref:
            a, b = ref[k], got[k]
            same = np.array_equal(a, b, equal_nan=True) if isinstance(a, np.ndarray) and a.dtype.kind == "f" else np.array_equal(a, b)
            if not same:
                fail(f"{other}: {k} differs: {a} vs {b}")
        print("ok", os.path.basename(other), "equals threads2.h5 on", len(ref), "datasets/attributes; ranks used", sorted(set(ranks.tolist())))
        if other == m2 and sorted(set(ranks.tolist())) != [0, 1]:
            fail("the MPI run did not spread points over both ranks")
    # One grid point against `simulate` with the same overrides.
    with h5py.File(t2, "r") as f:
        i = 5
        overrides = json.loads(f["points/overrides"][i])
        scene = attr(f, "scene_file")
        sj = json.loads(run(["simulate", scene, "--json"] + sum([["--set", o] for o in overrides], [])))
        got = f["points/peaks_xdot_Hz"][i][: f["points/peaks_xdot_count"][i]]
        # simulate's spectra use all cores, the sweep's one FFTW thread: rounding may differ.
        if f["points/impacts"][i] != sj["impacts"] or len(got) != len(sj["peaks_xdot_Hz"]) or \
                not np.allclose(got, sj["peaks_xdot_Hz"], rtol=1e-9, atol=0):
            fail(f"grid point {i} differs from simulate {overrides}: {list(got)} vs {sj['peaks_xdot_Hz']}")
        if f["points/regime"][i].decode() != sj["regime"]:
            fail("regime differs")
        print("ok grid point", i, overrides, "equals simulate --json:", sj["impacts"], "impacts, peaks", sj["peaks_xdot_Hz"][:2])
elif check == "import-rate":
    # --rate-Hz for records without a time base: a CSV without time column, a MAT file without a
    # time vector or fs variable (ImportOptions::rate_Hz and ::sample_rate_Hz).
    import scipy.io
    wd = workdir(args[0])
    x = np.sin(np.arange(1000) * 0.1)
    csv, mat = os.path.join(wd, "notime.csv"), os.path.join(wd, "notime.mat")
    np.savetxt(csv, x, header="displacement_m", comments="", fmt="%.17g")
    scipy.io.savemat(mat, {"displacement": x.reshape(-1, 1)})
    for src in [csv, mat]:
        p = subprocess.run([roughvib, "import", src, "-o", os.path.join(wd, "r.h5")], capture_output=True, text=True)
        if p.returncode != 2 or "rate" not in (p.stdout + p.stderr):
            fail(f"{src} without --rate-Hz: exit {p.returncode}, {p.stdout + p.stderr}")
        out = os.path.join(wd, os.path.basename(src) + ".h5")
        run(["import", src, "-o", out, "--rate-Hz", "2500"])
        with h5py.File(out, "r") as f:
            st = f["channels/ch0000/starting_time"]
            if st.attrs["dt_s"] != 1 / 2500 or len(f["channels/ch0000/data"]) != 1000:
                fail(f"{src}: dt_s {st.attrs['dt_s']}, {len(f['channels/ch0000/data'])} samples")
            if not np.array_equal(f["channels/ch0000/data"][:], x):
                fail(f"{src}: samples differ")
        print("ok", os.path.basename(src), "imported at 2500 Hz with --rate-Hz; without it exit 2")
elif check == "schema":
    import jsonschema
    schema = json.load(open(args[0]))
    # FILEs after --invalid must be rejected (the parser rejects them too: cli.sweep.bad_key),
    # so schema and the hand-written parser (report::SweepFromJson) cannot drift apart silently.
    files = args[1:]
    bad = files[files.index("--invalid") + 1:] if "--invalid" in files else []
    good = files[: files.index("--invalid")] if "--invalid" in files else files
    for p in good:
        jsonschema.validate(json.load(open(p)), schema)
        print("ok valid", p)
    for p in bad:
        try:
            jsonschema.validate(json.load(open(p)), schema)
        except jsonschema.ValidationError as e:
            print("ok invalid", p, ":", e.message)
            continue
        fail(f"{p} passes the schema but the parser rejects it")
else:
    fail("unknown check " + check)
