#!/usr/bin/env python3
"""Runs the roughvib CLI and checks its exit code, output and JSON contract.

usage: clitest.py ROUGHVIB CHECK [args]
  expect CODE REGEX -- ARGS...     exit code CODE and REGEX found in stdout+stderr
  predict-table1                   the issue's acceptance values for --preset paper-table1
  predict-experiment               f_m for --preset paper-experiment
  reproduce                        every required row of `reproduce --json`
  schema SCHEMA_FILE               `schema params` equals the committed schema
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
    # printed digits, except Table 2's two misprinted 23.8 kHz rows (physics notes).
    for r in rows:
        misprint = "eps = 0.20" in r["where"] or "xi = 2 deg" in r["where"]
        if r["agrees_corrected"] == misprint:
            fail(f"row {r['where']}: agrees_corrected = {r['agrees_corrected']}")
    near("Sec. 6 f_m", [r for r in rows if "Sec. 6" in r["where"]][0]["corrected"], 141.77, 1e-4)
    near("Sec. 4.2 f_b printed", by["Sec. 4.2, Eq. (8)"]["printed"], 23834.44, 1e-6)
    near("Sec. 4.2 f_b corrected", by["Sec. 4.2, Eq. (8)"]["corrected"], 11917.2, 1e-5)
    print(f"ok {len(rows)} rows")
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
elif check == "simulate-built":
    # simulate-built SCENE +part -part ...: what the run summary says was built and used
    scene, wants = args[0], args[1:]
    j = run_json(["simulate", scene, "--json", "--set", "duration_s=0.002"])
    for k in ["impacts", "max_penetration_m", "regime", "wall_s", "impact_period_s",
              "xdot_E_m_s", "built", "peaks_xdot_Hz", "peaks_phidot_Hz"]:
        if k not in j:
            fail(f"summary lacks {k}")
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
