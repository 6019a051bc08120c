#!/usr/bin/env python3
"""CLI checks of `roughvib fit`, `roughvib synth-series` and the fit schemas (run by ctest).

usage: fit_cli_test.py ROUGHVIB SOURCE_DIR CHECK
  schema NAME              `roughvib schema NAME` equals data_schema/NAME.schema.json
  examples                 every examples/series/*.json and fits/*.json validates (jsonschema)
                           and every shipped fit spec runs with --json and keeps the contract
  sec6                     fits/paper-sec6-xi.json against Eq. (40) inverted here, independently
  both-free                fits/both-free.json: the diagnosis and kappa
  scipy                    the 50-point example fitted by scipy.optimize.least_squares agrees
  synth-reproducible       generate.sh's commands reproduce the committed synthetic series
  output-file              -o writes the JSON report atomically
  deterministic            every shipped fit spec, run 12 times, gives the same doubles each time
                           (with address-space randomisation: Ceres orders parameter blocks by
                           address, so their layout must not depend on the heap)
"""
import json
import math
import os
import subprocess
import sys
import tempfile

rv, src, check = sys.argv[1], sys.argv[2], sys.argv[3]
CONTRACT = ["parameters", "kappa", "identifiable", "chi2", "dof", "residuals"]


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def run(args, code=0):
    p = subprocess.run([rv] + args, capture_output=True, text=True, timeout=120, cwd=src)
    if p.returncode != code:
        fail(f"{args}: exit {p.returncode}, expected {code}\n{p.stdout}\n{p.stderr}")
    return p.stdout


def fit_json(spec):
    j = json.loads(run(["fit", spec, "--json"]))
    for k in CONTRACT:
        if k not in j:
            fail(f"{spec}: key {k} missing")
    for name, p in j["parameters"].items():
        for k in ["value", "stderr", "ci95"]:
            if k not in p:
                fail(f"{spec}: parameters.{name}.{k} missing")
    return j


def near(what, got, want, rel):
    if got is None or abs(got - want) > rel * abs(want):
        fail(f"{what} = {got}, expected {want} (rel {rel})")
    print(f"ok {what} = {got} (expected {want})")


if check == "schema":
    name = sys.argv[4]
    got = json.loads(run(["schema", name]))
    path = os.path.join(src, "data_schema", name + ".schema.json")
    if got != json.load(open(path)):
        fail(f"{path} differs from `roughvib schema {name}`; regenerate it with "
             f"`build/bin/roughvib schema {name} > data_schema/{name}.schema.json`")
    print("ok", path)
elif check == "examples":
    import glob
    import jsonschema
    series_schema = json.load(open(os.path.join(src, "data_schema/series.schema.json")))
    spec_schema = json.load(open(os.path.join(src, "data_schema/fitspec.schema.json")))
    for f in sorted(glob.glob(os.path.join(src, "examples/series/*.json"))):
        jsonschema.validate(json.load(open(f)), series_schema)
        print("ok valid", f)
    specs = sorted(glob.glob(os.path.join(src, "fits/*.json")))
    if len(specs) < 3:
        fail("expected at least three shipped fit specs")
    for f in specs:
        jsonschema.validate(json.load(open(f)), spec_schema)
        j = fit_json(f)
        if j["status"] != "converged":
            fail(f"{f}: {j['message']}")
        print("ok fit", f, "identifiable =", j["identifiable"])
    try:
        jsonschema.validate({"points": [{"load_N": 0, "speed_m_s": 1, "frequency_Hz": 1,
                                         "frequency_sigma_Hz": 1}]}, series_schema)
        fail("jsonschema accepted load_N = 0")
    except jsonschema.ValidationError:
        print("ok jsonschema rejects load_N = 0")
elif check == "sec6":
    j = fit_json("fits/paper-sec6-xi.json")
    # Eq. (40) solved for xi with eps = 0.1, m = 2 g, F = 0.45 N, v_s = 16 m/s, f = 145 Hz.
    K_eps = (1 - 0.1) / (1 + 0.1)
    K_lr = (1 + 0.2**2 + 12 * 0.25**2) / (1 + 0.2**2)
    xi = math.degrees(math.atan(0.45 * K_eps * K_lr / (4 * 0.002 * 16 * 145)))
    p = j["parameters"]["xi_deg"]
    near("xi_deg", p["value"], xi, 1e-9)
    if not p["value"] < 2.0:
        fail("xi should be slightly below the paper's 2 deg")
    if not (p["ci95"][0] < xi < p["ci95"][1]):
        fail(f"ci95 {p['ci95']} does not contain {xi}")
    if j["parameters"]["eps"]["role"] != "fixed" or j["identifiable"] is not True:
        fail("eps should be fixed and xi identifiable")
    near("kappa", j["kappa"]["value"], math.tan(math.radians(xi)) / K_eps, 1e-9)
    near("pinned f m v_s / F", j["pinned"][0]["value"], 145 * 0.002 * 16 / 0.45, 1e-9)
elif check == "both-free":
    j = fit_json("fits/both-free.json")
    if j["identifiable"] is not False:
        fail("both free must be reported as not identifiable")
    for n in ["eps", "xi_deg"]:
        if j["parameters"][n]["stderr"] is not None:
            fail(f"{n} has a stderr although not identifiable")
    if j["covariance"]["computed"]:
        fail("covariance should not be reported")
    if "Compute() (DENSE_SVD) returned false" not in j["covariance"]["message"]:
        fail("Compute()'s failure is not reported: " + j["covariance"]["message"])
    k = j["kappa"]
    if not (k["stderr"] and k["ci95"][0] < k["value"] < k["ci95"][1]):
        fail(f"kappa lacks an interval: {k}")
    if len(j["eps_xi_curve"]) != 20:
        fail("eps-xi curve missing")
    # The same kappa as the eps-fixed fit of the same data.
    ref = fit_json("fits/paper-sec6-xi-series.json")
    near("kappa (both free vs eps fixed)", k["value"], ref["kappa"]["value"], 1e-7)
    print("ok", j["identifiability"]["statement"][:60])
elif check == "scipy":
    import numpy as np
    from scipy.optimize import least_squares
    s = json.load(open(os.path.join(src, "examples/series/synthetic-50-points.json")))
    F = np.array([p["load_N"] for p in s["points"]])
    v = np.array([p["speed_m_s"] for p in s["points"]])
    f = np.array([p["frequency_Hz"] for p in s["points"]])
    sig = np.array([p["frequency_sigma_Hz"] for p in s["points"]])
    sl = s["slider"]
    K_lr = (1 + sl["kl"]**2 + 12 * sl["kr"]**2) / (1 + sl["kl"]**2)
    K_eps = 0.9 / 1.1

    def res(x):
        return (F * K_eps * K_lr / (4 * sl["mass_kg"] * v * np.tan(np.radians(x[0]))) - f) / sig
    r = least_squares(res, [3.0], xtol=1e-15, ftol=1e-15, gtol=1e-15)
    J = r.jac
    se = math.sqrt(np.linalg.inv(J.T @ J)[0, 0])
    j = json.loads(run(["fit", "--series", "examples/series/synthetic-50-points.json",
                        "--free", "xi", "--fix", "eps=0.1", "--json"]))
    near("xi vs scipy", j["parameters"]["xi_deg"]["value"], r.x[0], 1e-8)
    near("stderr vs scipy", j["parameters"]["xi_deg"]["stderr"], se, 1e-5)
    near("chi2 vs scipy", j["chi2"], float(np.sum(r.fun**2)), 1e-8)
elif check == "synth-reproducible":
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "a.csv")
        run(["synth-series", "--model", "eq40", "--eps", "0.1", "--xi-deg", "2", "--mass-kg",
             "0.002", "--width-m", "0.0109", "--kl", "0.2", "--kr", "0.25", "--loads-N",
             "0.2,0.25,0.3,0.35,0.4,0.45,0.5,0.55,0.6,0.65,0.7", "--speeds-m-s", "16",
             "--sigma-Hz", "4", "--load-sigma-N", "0.01", "--seed", "14", "--name",
             "synthetic-fig14-load-16ms", "--surface", "SP400", "-o", out])
        committed = open(os.path.join(src, "examples/series/synthetic-fig14-load-16ms.csv")).read()
        if open(out).read() != committed:
            fail("synth-series does not reproduce examples/series/synthetic-fig14-load-16ms.csv")
        if "SYNTHETIC" not in committed:
            fail("the example does not say it is synthetic")
    print("ok synthetic example reproduced byte for byte")
elif check == "output-file":
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "report.json")
        stdout = run(["fit", "fits/paper-sec6-xi.json", "--json", "-o", out])
        if stdout.strip():
            fail("with -o nothing should go to stdout")
        j = json.load(open(out))
        if "provenance" not in j or j["provenance"]["command"] != "fit":
            fail("no provenance")
        if [f for f in os.listdir(d) if f != "report.json"]:
            fail("temporary files left behind")
    print("ok -o report.json")
elif check == "deterministic":
    specs = sorted(f for f in os.listdir(os.path.join(src, "fits")) if f.endswith(".json"))
    for spec in specs:
        outs = set()
        for _ in range(12):
            j = json.loads(run(["fit", os.path.join("fits", spec), "--json"]))
            j.pop("provenance", None)
            j.get("solver", {}).pop("time_s", None)
            outs.add(json.dumps(j, sort_keys=True))
        if len(outs) != 1:
            fail(f"{spec}: {len(outs)} different results in 12 runs")
    print(f"ok: {len(specs)} specs x 12 runs, one result each")
else:
    fail("unknown check " + check)
