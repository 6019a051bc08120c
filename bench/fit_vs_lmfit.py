#!/usr/bin/python3
"""roughvib's Ceres fit beside lmfit (Debian python3-lmfit) on the same 50-point joint fit.

Fit: examples/series/synthetic-50-points.json (2 speeds x 25 loads, SYNTHETIC), Eq. (40), xi free,
Gaussian prior eps = 0.1 +- 0.05 (a residual (eps - 0.1)/0.05 in both), absolute sigmas,
covariance and 95% profile intervals.
  roughvib: build/bin/fit_bench (Google Benchmark, in-process) and `roughvib fit --json` for the
            estimates (the same library code).
  lmfit:    Minimizer.leastsq (MINPACK), scale_covar=False, then conf_interval() at 95%.
Prints both times, their ratio, and the largest relative difference of the estimates and
standard errors. Interval ends are printed side by side; they are not expected to agree exactly:
lmfit's conf_interval uses an F-test threshold, roughvib the chi-square(1) threshold 3.84.
usage: bench/fit_vs_lmfit.py [BUILD_DIR]      (run with Debian's /usr/bin/python3)
"""
import json
import math
import os
import subprocess
import sys
import time

import lmfit
import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
src = os.path.dirname(here)
build = sys.argv[1] if len(sys.argv) > 1 else os.path.join(src, "build")
series_path = os.path.join(src, "examples/series/synthetic-50-points.json")

s = json.load(open(series_path))
F = np.array([p["load_N"] for p in s["points"]])
v = np.array([p["speed_m_s"] for p in s["points"]])
f = np.array([p["frequency_Hz"] for p in s["points"]])
sig = np.array([p["frequency_sigma_Hz"] for p in s["points"]])
sl = s["slider"]
m = sl["mass_kg"]
K_lr = (1 + sl["kl"] ** 2 + 12 * sl["kr"] ** 2) / (1 + sl["kl"] ** 2)


def residual(params):
    eps = params["eps"].value
    xi = math.radians(params["xi_deg"].value)
    K_eps = (1 - eps) / (1 + eps)
    model = F * K_eps * K_lr / (4 * m * v * math.tan(xi))
    return np.concatenate([(model - f) / sig, [(eps - 0.1) / 0.05]])


def lmfit_once(profile=True, eps0=0.3):
    p = lmfit.Parameters()
    p.add("eps", value=eps0, min=0, max=1 - 1e-9)
    p.add("xi_deg", value=3.0, min=1e-9, max=45 - 1e-9)
    mini = lmfit.Minimizer(residual, p, scale_covar=False)
    res = mini.minimize(method="leastsq", xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=100000)
    ci = lmfit.conf_interval(mini, res, sigmas=[0.95]) if profile else None
    return res, ci


def best_of(fn, repeats, number):
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        best = min(best, (time.perf_counter() - t0) / number)
    return best


# lmfit, in-process.
res, ci = lmfit_once()
t_lmfit = best_of(lambda: lmfit_once(True), 5, 5)
t_lmfit_cov = best_of(lambda: lmfit_once(False), 5, 20)

# roughvib, in-process (Google Benchmark).
bench = os.path.join(build, "bin", "fit_bench")
out = subprocess.run([bench, "--benchmark_format=json", "--benchmark_repetitions=5",
                      "--benchmark_report_aggregates_only=true"],
                     capture_output=True, text=True, check=True).stdout
bj = json.loads(out)
def bench_time(name):
    for b in bj["benchmarks"]:
        if b["name"] == name + "_min" or (b["name"].startswith(name) and b.get("aggregate_name") == "min"):
            return b["real_time"] * {"ms": 1e-3, "us": 1e-6, "ns": 1e-9, "s": 1.0}[b["time_unit"]]
    med = [b for b in bj["benchmarks"] if b["name"].startswith(name) and b.get("aggregate_name") == "median"]
    b = med[0]
    return b["real_time"] * {"ms": 1e-3, "us": 1e-6, "ns": 1e-9, "s": 1.0}[b["time_unit"]]
t_rv = bench_time("BM_Fit50_CovarianceAndProfile")
t_rv_cov = bench_time("BM_Fit50_CovarianceOnly")
t_rv_eiv = bench_time("BM_Fit50_ErrorsInVariables")

rv = json.loads(subprocess.run(
    [os.path.join(build, "bin", "roughvib"), "fit", "--series", series_path, "--free", "xi",
     "--prior", "eps=0.1:0.05", "--initial", "eps=0.3", "--initial", "xi=3", "--json"], capture_output=True, text=True, check=True).stdout)

print(f"roughvib {rv['provenance']['version']} ({rv['provenance']['git']}, "
      f"{rv['provenance']['build_type']}), lmfit {lmfit.__version__}, numpy {np.__version__}")
if bj["context"].get("library_build_type") == "debug":
    print("note: Google Benchmark reports its own library as a debug build (Debian's package "
          "does); roughvib itself is built as shown above")
print("\n50-point joint fit (Eq. (40), xi free, prior on eps), covariance + 95% profile intervals")
print(f"  roughvib (Ceres)       {t_rv * 1e3:9.3f} ms")
print(f"  lmfit (MINPACK)        {t_lmfit * 1e3:9.3f} ms")
print(f"  ratio lmfit/roughvib   {t_lmfit / t_rv:9.1f}x")
print("covariance only (no profiles)")
print(f"  roughvib               {t_rv_cov * 1e3:9.3f} ms")
print(f"  lmfit                  {t_lmfit_cov * 1e3:9.3f} ms")
print(f"  ratio lmfit/roughvib   {t_lmfit_cov / t_rv_cov:9.1f}x")
print(f"roughvib with errors in variables (50 true loads fitted too): {t_rv_eiv * 1e3:.3f} ms")

worst = 0.0
print("\nestimates            roughvib               lmfit             rel. diff")
for name in ["eps", "xi_deg"]:
    a = rv["parameters"][name]["value"]
    b = res.params[name].value
    d = abs(a - b) / abs(b)
    worst = max(worst, d)
    print(f"  {name:8s} value  {a:.12g}  {b:.12g}  {d:.2e}")
    a = rv["parameters"][name]["stderr"]
    b = res.params[name].stderr
    d2 = abs(a - b) / abs(b)
    print(f"  {name:8s} stderr {a:.12g}  {b:.12g}  {d2:.2e}")
chi2_rv, chi2_lm = rv["chi2"], float(np.sum(res.residual ** 2))
print(f"  chi2            {chi2_rv:.12g}  {chi2_lm:.12g}  {abs(chi2_rv - chi2_lm) / chi2_lm:.2e}")
print(f"max relative difference of the estimates: {worst:.2e} (target < 1e-6)")
# Robustness beside speed: the same fits started at eps = 0.5.
r5, _ = lmfit_once(False, eps0=0.5)
rv5 = json.loads(subprocess.run(
    [os.path.join(build, "bin", "roughvib"), "fit", "--series", series_path, "--free", "xi",
     "--prior", "eps=0.1:0.05", "--initial", "eps=0.5", "--initial", "xi=3", "--json"],
    capture_output=True, text=True, check=True).stdout)
print(f"\nstarted at eps = 0.5: roughvib eps = {rv5['parameters']['eps']['value']:.9g}, chi2 = "
      f"{rv5['chi2']:.9g}; lmfit eps = {r5.params['eps'].value:.9g}, chi2 = "
      f"{float(np.sum(r5.residual ** 2)):.9g}, errorbars = {r5.errorbars}")
print("\n95% intervals (roughvib: profile, chi-square(1) 3.84; lmfit: conf_interval, F-test)")
for name in ["eps", "xi_deg"]:
    lo, hi = rv["parameters"][name]["ci95"]
    lm = dict((round(p, 4), val) for p, val in ci[name])
    lmlo, lmhi = ci[name][0][1], ci[name][-1][1]
    print(f"  {name:8s} roughvib [{lo:.8g}, {hi:.8g}]   lmfit [{lmlo:.8g}, {lmhi:.8g}]")
