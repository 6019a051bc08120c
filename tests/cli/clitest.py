#!/usr/bin/env python3
"""Runs the roughvib CLI and checks its exit code, output and JSON contract.

usage: clitest.py ROUGHVIB CHECK [args]
  expect CODE REGEX -- ARGS...     exit code CODE and REGEX found in stdout+stderr
  predict-table1                   the issue's acceptance values for --preset paper-table1
  predict-experiment               f_m for --preset paper-experiment
  reproduce                        every required row of `reproduce --json`
  schema SCHEMA_FILE               `schema params` equals the committed schema
  reference FILE                   `schema all --markdown` equals the committed key reference
  results-reference FILE           `schema results --markdown` equals data_schema/results.md
  validate-examples SCHEMA DIR     every DIR/*.json validates (python3-jsonschema) and predicts
"""
import glob
import json
import os
import re
import subprocess
import sys

roughvib = sys.argv[1]
check = sys.argv[2]
args = sys.argv[3:]


def run(cli_args):
    p = subprocess.run([roughvib] + cli_args, capture_output=True, text=True, timeout=120)
    return p.returncode, p.stdout, p.stderr


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def run_json(cli_args):
    code, out, err = run(cli_args)
    if code != 0:
        fail(f"{cli_args} exited {code}: {err}")
    return json.loads(out)


def near(name, got, want, rel):
    if got is None or abs(got - want) > rel * abs(want):
        fail(f"{name} = {got}, expected {want} within {rel} relative")
    print(f"ok {name} = {got} (expected {want}, rel tol {rel})")


if check == "expect":
    code, regex = int(args[0]), args[1]
    cli_args = args[3:] if args[2] == "--" else fail("missing --")
    got, out, err = run(cli_args)
    if got != code:
        fail(f"exit code {got}, expected {code}\nstdout: {out}\nstderr: {err}")
    if not re.search(regex, out + err, re.S):
        fail(f"/{regex}/ not found in\nstdout: {out}\nstderr: {err}")
    print("ok", cli_args)
elif check == "predict-table1":
    j = run_json(["predict", "--preset", "paper-table1", "--json"])
    contract = ["v_v_m_s", "K_eps", "K_lr", "xdot_E_m_s", "bounce_height_m", "f_b_Hz",
                "phi_E_rad", "phi_E_small_angle_rad", "xdot_E_rocking_m_s", "phidot_E_rad_s",
                "f_c_Hz", "f_m_Hz", "inputs"]
    missing = [k for k in contract if k not in j]
    if missing:
        fail(f"missing keys {missing}")
    # The acceptance values, 1e-4 relative.
    near("f_b_Hz", j["f_b_Hz"], 23834.44, 1e-4)
    near("f_c_Hz", j["f_c_Hz"], 41022.7, 1e-4)
    near("f_m_Hz", j["f_m_Hz"], 20511.4, 1e-4)
    near("inputs.mass_kg", j["inputs"]["mass_kg"], 2e-5, 1e-15)
elif check == "predict-experiment":
    j = run_json(["predict", "--preset", "paper-experiment", "--json"])
    near("f_m_Hz", j["f_m_Hz"], 141.77, 1e-4)
elif check == "reproduce":
    j = run_json(["reproduce", "--json"])
    rows = j["rows"]
    for r in rows:
        for k in ["quantity", "where", "paper", "printed", "corrected", "unit"]:
            if k not in r:
                fail(f"row {r} lacks {k}")
    wheres = [r["where"] for r in rows]
    required = ["Sec. 4.2, Eq. (8)", "Sec. 4.2, Eq. (4)", "Sec. 4.3, Eq. (28)",
                "Sec. 4.3, r sin(phi_E)", "Sec. 4.3, Eq. (22)", "Sec. 4.3, Eq. (24)",
                "Sec. 4.3, Eq. (25)", "Table 1 parameters", "v_v/2", "2v_v", "k_l = 0.5",
                "eps = 0.20", "eps = 0.25", "xi = 2 deg", "Sec. 6"]
    for req in required:
        if not any(req in w for w in wheres):
            fail(f"no row for {req}")
    by = {r["where"]: r for r in rows}
    # Under the corrected reading every simulation-section number agrees with the paper's
    # printed digits, except Table 2's two misprinted 23.8 kHz rows (physics notes) and one
    # chaotic Section 4.3 reading: at mu = 0.5 the |Phidot| hump of the 8-phase mean spectrum
    # sits at 6.8 kHz (6.6 +- 0.1 kHz over 32 phases, numpy on the simulated series) against the
    # paper's "6 kHz". It agreed (6.5 kHz) only while 3% of the impacts were phantom ramp
    # impacts 4 um above the sawtooth (issue 15); it is reported as disagreeing, and must stay
    # within 20%.
    known = ("Sec. 4.3, mu = 0.5", "|Phidot| peak (simulated)")
    for r in rows:
        if "reduced ensemble" in r["where"]:
            continue  # Section 4.4's stochastic rows: reported beside the paper, checked below
        if (r["where"], r["quantity"]) == known:
            if not abs(r["corrected_rel_diff"]) <= 0.2:
                fail(f"row {known}: {r['corrected']} Hz is {r['corrected_rel_diff']:.0%} from the paper")
            continue
        misprint = "eps = 0.20" in r["where"] or "xi = 2 deg" in r["where"]
        if r["agrees_corrected"] == misprint:
            fail(f"row {r['where']}: agrees_corrected = {r['agrees_corrected']}")
    near("Sec. 6 f_m", [r for r in rows if "Sec. 6" in r["where"]][0]["corrected"], 141.77, 1e-4)
    near("Sec. 4.2 f_b printed", by["Sec. 4.2, Eq. (8)"]["printed"], 23834.44, 1e-6)
    near("Sec. 4.2 f_b corrected", by["Sec. 4.2, Eq. (8)"]["corrected"], 11917.2, 1e-5)
    s44 = [r for r in rows if "Sec. 4.4" in r["where"]]
    t2r = [r for r in rows if "random surface" in r["where"]]
    if len(s44) != 10 or len(t2r) != 12:
        fail(f"Section 4.4 rows: {len(s44)} Fig. 11, {len(t2r)} Table 2 (expected 10, 12)")
    for r in s44 + t2r:
        for reading in ("printed", "corrected"):
            if "local peak" in r["quantity"] and r[reading] is None:
                continue  # no local peak below the |Xdot| peak: a finding, reported as null
            if r[reading] is None or not (r[reading] > 0):
                fail(f"row {r['quantity']} {r['where']}: {reading} = {r[reading]}")
    claims = j["section_4_4_claims"]
    for reading in ("printed", "corrected"):
        for k in ("xdot_peak_grows", "phidot_peak_grows", "xdot_peak_narrows",
                  "phidot_peak_narrows", "edges_wear_most"):
            if not isinstance(claims[reading][k], bool):
                fail(f"claim {k} ({reading}) is not a boolean")
    print(f"ok {len(rows)} rows")
elif check == "rough-ensemble":
    # rough-ensemble SCENE: a small ensemble; the JSON contract; identical for 1 and 2 threads.
    base = ["ensemble", args[0], "--realisations", "2", "--wear-cycles", "1", "--json",
            "--set", "duration_s=0.002", "--set", "contacts.profile.points=100",
            "--set", "contacts.profile.spacing_m=1e-4", "--set", "surface.profile.points=2000"]
    a = run_json(base + ["--threads", "1"])
    b = run_json(base + ["--threads", "2"])
    for k in ["initial", "worn", "wall_s", "realisations", "wear_cycles", "provenance", "seed"]:
        if k not in a:
            fail(f"ensemble --json lacks {k}")
    for shape in ("initial", "worn"):
        for k in ("xdot_peak_Hz", "xdot_peak_m_s", "phidot_peak_Hz", "phidot_peak_rad_s"):
            if a[shape][k] is None or not a[shape][k] > 0:
                fail(f"{shape}.{k} = {a[shape][k]}")
            if a[shape][k] != b[shape][k]:
                fail(f"{shape}.{k} differs between 1 and 2 threads: {a[shape][k]} vs {b[shape][k]}")
        # The second |Phidot| statistic (issue 15): present, below 0.9 x the |Xdot| peak when found.
        loc = a[shape]["phidot_local_peak_below_xdot_Hz"]
        if "phidot_local_peak_below_xdot_rad_s" not in a[shape] or "phidot_peak_statistic" not in a[shape]:
            fail(f"{shape} lacks the local |Phidot| peak keys")
        if loc is not None and not (0 < loc <= 0.9 * a[shape]["xdot_peak_Hz"]):
            fail(f"{shape}.phidot_local_peak_below_xdot_Hz = {loc}, |Xdot| peak {a[shape]['xdot_peak_Hz']}")
    if a["realisations"] != 2 or a["wear_cycles"] != 1:
        fail(f"realisations/wear_cycles {a['realisations']}/{a['wear_cycles']}")
    if a["realisation"] != b["realisation"][:] and \
            [r["impacts"] for r in a["realisation"]] != [r["impacts"] for r in b["realisation"]]:
        fail("per-realisation impacts differ between thread counts")
    st = a["profiles"]["slider"]
    for k in ("height_min_m", "height_max_m", "slope_std_deg", "histogram_counts"):
        if k not in st:
            fail(f"profile statistics lack {k}")
    print("ok", a["initial"], a["worn"])
elif check == "rough-built":
    # rough-built SCENE: a rough scene builds only what it uses and reports its profiles.
    short = ["--set", "duration_s=0.001", "--json"]
    j = run_json(["simulate", args[0]] + short)
    for part in ("contacts:profile-400", "surface:rough-10000-periodic", "events:exact-envelope-pruned",
                 "impact:lcp-lemke-normal+friction", "tangential-unknowns", "energy:per-point"):
        if part not in j["built"]:
            fail(f"built {j['built']} lacks {part}")
    if j["regime"] != "bouncing":
        fail(f"regime {j['regime']}: {j['message']}")
    # Sustained contact may penetrate by at most K t_min^2 / 2 (~2.5e-10 m at F/m = 5e4).
    if j["max_penetration_m"] > 1e-9:
        fail(f"max_penetration_m = {j['max_penetration_m']}")
    p = j["profiles"]
    if not (-1e-6 <= p["slider"]["height_min_m"] and p["slider"]["height_max_m"] <= 1e-6
            and -2e-6 <= p["counter"]["height_min_m"] and p["counter"]["height_max_m"] <= 2e-6):
        fail(f"profile ranges {p['slider']}, {p['counter']}")
    j = run_json(["simulate", args[0], "--set", "wear.cycles=0", "--set", "friction=0"] + short)
    for part in ("energy:per-point", "tangential-unknowns", "impact:lcp-lemke-normal+friction"):
        if part in j["built"]:
            fail(f"without wear and friction, built {j['built']} should not contain {part}")
    if "impact:lcp-lemke-normal" not in j["built"]:
        fail(f"built {j['built']} lacks impact:lcp-lemke-normal")
    print("ok", j["built"])
elif check == "rough-profile-errors":
    # rough-profile-errors SCENE TMPDIR: measured profiles (CSV and HDF5) and their bad-input errors.
    import h5py
    import numpy as np
    scene, tmp = args[0], args[1]
    os.makedirs(tmp, exist_ok=True)
    common = ["--set", "duration_s=0.001", "--json"]
    def write_csv(name, rows):
        path = os.path.join(tmp, name)
        with open(path, "w") as f:
            f.write("position_m,height_m\n")
            for p, h in rows:
                f.write(f"{p},{h}\n")
        return path
    rng = np.random.default_rng(5)
    good = write_csv("counter.csv", [(k * 22e-6, h) for k, h in enumerate(rng.uniform(-2e-6, 2e-6, 3000))])
    j = run_json(["simulate", scene, "--set", "surface.kind=profile", "--set",
                  "surface.profile.generator=file", "--set", f"surface.profile.file={good}"] + common)
    if j["profiles"]["counter"]["points"] != 3000 or j["regime"] != "bouncing":
        fail(f"measured counter surface: {j['profiles']['counter']['points']} points, {j['regime']}")
    h5 = os.path.join(tmp, "slider.h5")
    with h5py.File(h5, "w") as f:
        f["position_m"] = np.arange(400) * 25e-6
        f["height_m"] = rng.uniform(-1e-6, 1e-6, 400)
    j = run_json(["simulate", scene, "--set", "contacts.profile.generator=file", "--set",
                  f"contacts.profile.file={h5}"] + common)
    if j["profiles"]["slider"]["points"] != 400:
        fail("HDF5 slider profile not used")
    bad = {
        "nan.csv": ([(0, 0), (22e-6, float("nan")), (44e-6, 0)], "line 3: height_m = nan"),
        "order.csv": ([(0, 0), (44e-6, 0), (22e-6, 0)], "line 4: position_m = 2.2e-05 does not increase"),
        "few.csv": ([(0, 0), (22e-6, 0)], "2 points; a profile needs at least 3"),
        "spacing.csv": ([(0, 0), (22e-6, 0), (66e-6, 0)], "line 3: spacing"),
    }
    for name, (rows_, want) in bad.items():
        path = write_csv(name, rows_)
        code, out, err = run(["simulate", scene, "--set", "surface.kind=profile", "--set",
                              "surface.profile.generator=file", "--set",
                              f"surface.profile.file={path}"] + common)
        if code != 2 or path not in err or want not in err:
            fail(f"{name}: exit {code}, stderr {err!r}, expected {want!r}")
    short = write_csv("short.csv", [(k * 22e-6, 0.0) for k in range(100)])
    code, out, err = run(["simulate", scene, "--set", "surface.kind=profile", "--set",
                          "surface.profile.generator=file", "--set", f"surface.profile.file={short}"] + common)
    if code != 2 or "not shorter than the periodic counter surface" not in err:
        fail(f"slider longer than counter: exit {code}, {err!r}")
    print("ok measured profiles and their errors")
elif check == "schema":
    # schema FILE [NAME]: NAME defaults to "params"
    name = args[1] if len(args) > 1 else "params"
    code, out, err = run(["schema", name])
    if code != 0:
        fail(err)
    with open(args[0]) as f:
        committed = json.load(f)
    if json.loads(out) != committed:
        fail(f"{args[0]} differs from `roughvib schema {name}`; regenerate it with "
             f"`build/bin/roughvib schema {name} > {args[0]}`")
    print("ok schema up to date")
elif check == "reference":
    # reference FILE: the committed key reference equals `roughvib schema all --markdown`
    code, out, err = run(["schema", "all", "--markdown"])
    if code != 0:
        fail(err)
    with open(args[0]) as f:
        if f.read() != out:
            fail(f"{args[0]} differs from `roughvib schema all --markdown`; regenerate it with "
                 f"`build/bin/roughvib schema all --markdown > {args[0]}`")
    if out.count("\n### `") != 6:
        fail("the reference should hold the six file layouts")
    print("ok key reference up to date")
elif check == "results-reference":
    # results-reference FILE: the committed layout of analyze's outputs equals the one generated
    # from the descriptions that write them (src/campaign/results.h, outputs.h)
    code, out, err = run(["schema", "results", "--markdown"])
    if code != 0:
        fail(err)
    with open(args[0]) as f:
        if f.read() != out:
            fail(f"{args[0]} differs from `roughvib schema results --markdown`; regenerate it with "
                 f"`build/bin/roughvib schema results --markdown > {args[0]}`")
    for group in ("/operating_points", "/peaks", "/records", "/fit", "summary.json", "cache"):
        if group not in out:
            fail(f"the results layout does not describe {group}")
    print("ok results layout up to date")
elif check == "simulate-built":
    # simulate-built SCENE +part -part ...: what the run summary says was built and used
    scene, wants = args[0], args[1:]
    j = run_json(["simulate", scene, "--json", "--set", "duration_s=0.002"])
    for k in ["impacts", "max_penetration_m", "regime", "wall_s", "impact_period_s",
              "xdot_E_m_s", "built", "peaks_xdot_Hz", "peaks_phidot_Hz", "peaks_wall_s"]:
        if k not in j:
            fail(f"summary lacks {k}")
    if not (j["peaks_wall_s"] >= 0):
        fail(f"peaks_wall_s = {j['peaks_wall_s']}, expected a wall time >= 0")
    for w in wants:
        sign, part = w[0], w[1:]
        if part.startswith("lcp:"):
            used = part[4:] in j["lcp_sizes"]
            if (sign == "+") != used:
                fail(f"LCP size {part[4:]} used = {used}, expected {sign}: {j['lcp_sizes']}")
        elif (sign == "+") != (part in j["built"]):
            fail(f"built {j['built']} should {'' if sign == '+' else 'not '}contain {part}")
    if j["regime"] != "bouncing":
        fail(f"regime {j['regime']}: {j['message']}")
    if j["max_penetration_m"] > 1e-12:
        fail(f"max_penetration_m = {j['max_penetration_m']}")
    print("ok", scene, j["built"], j["lcp_sizes"])
elif check == "simulate-ends":
    # simulate-ends SCENE SECONDS REGIME KEY=MIN... -- SETS...: the run ends within SECONDS of
    # wall time (a hang guard, not a speed measurement) in REGIME, with each summary KEY >= MIN
    # (a warning's text: warning~TEXT).
    scene, seconds, regime = args[0], float(args[1]), args[2]
    split = args.index("--")
    wants, sets = args[3:split], args[split + 1:]
    cmd = [roughvib, "simulate", scene, "--json"] + [x for kv in sets for x in ("--set", kv)]
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=seconds)
    except subprocess.TimeoutExpired:
        fail(f"{cmd} ran past {seconds} s")
    j = json.loads(p.stdout)
    if j["regime"] != regime:
        fail(f"regime {j['regime']} ({j['message']}), expected {regime}")
    for w in wants:
        if w.startswith("warning~"):
            if not any(w[8:] in x for x in j["warnings"]):
                fail(f"no warning containing {w[8:]!r}: {j['warnings']}")
        else:
            k, lo = w.split("=")
            if not (j[k] >= float(lo)):
                fail(f"{k} = {j[k]}, expected >= {lo}")
    print("ok", sets, j["regime"], j["message"], j["max_penetration_m"])
elif check == "fftw-wisdom":
    # fftw-wisdom SCENE TMPDIR: the wisdom file is written where cli.h says (ROUGHVIB_FFTW_WISDOM,
    # else $HOME/.cache/roughvib), changes no output, survives a damaged copy (rejected and
    # replaced), and "off" writes none.
    import shutil
    scene, tmp = args[0], args[1]
    shutil.rmtree(tmp, ignore_errors=True)
    home = os.path.join(tmp, "home")
    os.makedirs(home)
    path = os.path.join(tmp, "sub", "fftw-wisdom")
    default = os.path.join(home, ".cache", "roughvib", "fftw-wisdom")

    def peaks(**env_over):
        env = {k: v for k, v in os.environ.items() if k not in ("ROUGHVIB_FFTW_WISDOM", "XDG_CACHE_HOME")}
        env["HOME"] = home
        env.update(env_over)
        p = subprocess.run([roughvib, "simulate", scene, "--json"], capture_output=True, text=True,
                           timeout=120, env=env)
        if p.returncode != 0:
            fail(f"simulate exited {p.returncode}: {p.stderr}")
        j = json.loads(p.stdout)
        return j["peaks_xdot_Hz"], j["peaks_phidot_Hz"]

    first = peaks(ROUGHVIB_FFTW_WISDOM="off")
    if os.listdir(home) or os.path.exists(path):
        fail(f"ROUGHVIB_FFTW_WISDOM=off wrote {os.listdir(home)}")
    for label, env_over, f in [("first", {"ROUGHVIB_FFTW_WISDOM": path}, path),
                               ("from wisdom", {"ROUGHVIB_FFTW_WISDOM": path}, path),
                               ("default place", {}, default)]:
        got = peaks(**env_over)
        if got != first:
            fail(f"peaks ({label}) {got} differ from {first}")
        if not os.path.exists(f) or "fftw_wisdom" not in open(f).read():
            fail(f"{f} was not written as FFTW wisdom ({label})")
    with open(path, "w") as f:
        f.write("(fftw-3.3.10 fftw_wisdom #x0 damaged")
    if peaks(ROUGHVIB_FFTW_WISDOM=path) != first:
        fail("peaks after a damaged wisdom file differ")
    if "damaged" in open(path).read():
        fail("the damaged wisdom file was not replaced")
    print("ok", path, default, first)
elif check == "convergence":
    # convergence SCENE: the exact setting meets Eq. (8) to rounding; the paper's method's error
    # shrinks with its penetration tolerance (first order in delta: the impact time is off by
    # up to delta / |gdot|).
    j = run_json(["convergence", args[0], "--json", "--repeats", "1"])
    rows = j["rows"]
    exact = rows[0]
    if not (exact["period_rel_error"] < 1e-12 and exact["xdot_rel_error"] < 1e-12):
        fail(f"exact setting errors {exact['period_rel_error']}, {exact['xdot_rel_error']}")
    tol_rows = [r for r in rows if r["setting"].startswith("exact flight, events to tol")]
    errs = [r["period_rel_error"] for r in sorted(tol_rows, key=lambda r: -r["tolerance_m"])]
    if not errs[0] > errs[-1] * 10:
        fail(f"period error did not fall with the tolerance: {errs}")
    for r in rows:
        if r["max_penetration_m"] > max(r["tolerance_m"], 1e-12) * (1 + 1e-9):
            fail(f"{r['setting']} penetrated {r['max_penetration_m']} > tolerance {r['tolerance_m']}")
    # The early impact times fall with the tolerance at the paper's step (first order in tol:
    # an impact accepted up to tol deep is off by up to tol / |gap rate|).
    step0 = [r for r in tol_rows if r["step_s"] == 1e-7 and r["note"] == ""]
    early = [r["early_time_error_s"] for r in sorted(step0, key=lambda r: -r["tolerance_m"])]
    if len(early) < 4 or any(b >= a for a, b in zip(early, early[1:])):
        fail(f"early impact-time errors do not fall with the tolerance: {early}")
    # RK4 is exact on these flights: its rows give the exact flight's impacts at the same step
    # and tolerance (the table's note [2] says so; here it is checked).
    for r in rows:
        if r["setting"].startswith("RK4 flight, events to"):
            twin = [x for x in rows if x["setting"].startswith("exact flight, events to")
                    and x["step_s"] == r["step_s"] and x["tolerance_m"] == r["tolerance_m"]]
            if not twin or abs(r["period_s"] / twin[0]["period_s"] - 1) > 1e-12 or not r["note"]:
                fail(f"RK4 row at step {r['step_s']} differs from the exact flight's: {r}, {twin}")
    print("ok", [(r["setting"], r["tolerance_m"], r["period_rel_error"], r["wall_s"]) for r in rows])
elif check == "validate-scenes":
    import jsonschema
    with open(args[0]) as f:
        schema = json.load(f)
    files = sorted(glob.glob(os.path.join(args[1], "*.json")))
    if not files:
        fail("no scenes")
    for path in files:
        with open(path) as f:
            jsonschema.validate(json.load(f), schema)
        print("ok", path)
elif check == "validate-examples":
    import jsonschema
    with open(args[0]) as f:
        schema = json.load(f)
    files = sorted(glob.glob(os.path.join(args[1], "*.json")))
    if not files:
        fail("no example files")
    for path in files:
        with open(path) as f:
            jsonschema.validate(json.load(f), schema)  # the independent validator
        run_json(["predict", "--params", path, "--json"])
        print("ok", path)
    # And the validator agrees with ours on a bad file.
    bad = {"mass_kg": 1, "load_N": 1, "speed_m_s": 1, "xi_deg": 95, "eps": 0.1, "kl": 0,
           "kr": 0, "width_m": 0.01}
    try:
        jsonschema.validate(bad, schema)
        fail("jsonschema accepted xi_deg = 95")
    except jsonschema.ValidationError:
        print("ok jsonschema rejects xi_deg = 95")
else:
    fail(f"unknown check {check}")
