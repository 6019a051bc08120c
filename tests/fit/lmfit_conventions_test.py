#!/usr/bin/env python3
"""roughvib fit's information criteria and standard errors against lmfit's (issue 16): the same
50-point Eq. (40) fit (examples/series/synthetic-50-points.json, xi free, prior eps = 0.1 +- 0.05)
by lmfit's Minimizer.leastsq.

usage: lmfit_conventions_test.py ROUGHVIB SERIES_JSON      (Debian's /usr/bin/python3, python3-lmfit)
Checks: aic_lmfit and bic_lmfit equal lmfit's aic and bic; aic and bic are chi2 + 2k and
chi2 + k ln n; standard errors equal lmfit's with scale_covar=False (sigmas absolute, our
default), and lmfit's default scale_covar=True equals ours times sqrt(reduced chi2). Tolerances:
both minimise the same sum to 1e-15 relative; 1e-6 relative on the criteria (they contain
n ln(chi2/n), chi2 agrees to ~1e-9) and 1e-4 on standard errors (Jacobians: Ceres' automatic
derivatives against MINPACK's finite differences).
"""
import json
import math
import subprocess
import sys

try:
    import lmfit
except ImportError:
    print("skip: lmfit not installed (Debian: python3-lmfit; scripts/install-deps.sh test)")
    sys.exit(77)
import numpy as np

roughvib, series_path = sys.argv[1], sys.argv[2]
s = json.load(open(series_path))
F = np.array([p["load_N"] for p in s["points"]])
v = np.array([p["speed_m_s"] for p in s["points"]])
f = np.array([p["frequency_Hz"] for p in s["points"]])
sig = np.array([p["frequency_sigma_Hz"] for p in s["points"]])
sl = s["slider"]
K_lr = (1 + sl["kl"] ** 2 + 12 * sl["kr"] ** 2) / (1 + sl["kl"] ** 2)


def residual(params):
    eps, xi = params["eps"].value, math.radians(params["xi_deg"].value)
    model = F * (1 - eps) / (1 + eps) * K_lr / (4 * sl["mass_kg"] * v * math.tan(xi))  # Eq. (40)
    return np.concatenate([(model - f) / sig, [(eps - 0.1) / 0.05]])


def lm(scale_covar):
    p = lmfit.Parameters()
    p.add("eps", value=0.3, min=0, max=1 - 1e-9)
    p.add("xi_deg", value=3.0, min=1e-9, max=45 - 1e-9)
    return lmfit.Minimizer(residual, p, scale_covar=scale_covar).minimize(
        method="leastsq", xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=100000)


rv = json.loads(subprocess.run([roughvib, "fit", "--series", series_path, "--free", "xi", "--prior", "eps=0.1:0.05",
                                "--initial", "eps=0.3", "--initial", "xi=3", "--json"],
                               capture_output=True, text=True, check=True).stdout)
fixed, scaled = lm(False), lm(True)
failures = []


def close(name, ours, theirs, rel):
    ok = abs(ours - theirs) <= rel * max(abs(theirs), 1e-300)
    print(f"{'ok' if ok else 'FAIL'} {name}: roughvib {ours:.10g}, lmfit {theirs:.10g}")
    if not ok:
        failures.append(name)


n, k = rv["n_residuals"], rv["n_parameters"]
close("chi2", rv["chi2"], fixed.chisqr, 1e-9)
close("aic_lmfit", rv["aic_lmfit"], fixed.aic, 1e-6)
close("bic_lmfit", rv["bic_lmfit"], fixed.bic, 1e-6)
close("aic = chi2 + 2k", rv["aic"], fixed.chisqr + 2 * k, 1e-6)
close("bic = chi2 + k ln n", rv["bic"], fixed.chisqr + k * math.log(n), 1e-6)
for ours, theirs in (("eps", "eps"), ("xi_deg", "xi_deg")):
    se = rv["parameters"][ours]["stderr"]
    close(f"{ours} stderr (absolute sigmas, scale_covar=False)", se, fixed.params[theirs].stderr, 1e-4)
    close(f"{ours} stderr x sqrt(reduced chi2) (lmfit's default)", se * math.sqrt(rv["reduced_chi2"]),
          scaled.params[theirs].stderr, 1e-4)
if rv["sigma_mode"] != "absolute" or "lmfit" not in rv["information_criteria"]:
    failures.append(f"sigma_mode {rv['sigma_mode']!r}, information_criteria {rv.get('information_criteria')!r}")
sys.exit(1 if failures else 0)
