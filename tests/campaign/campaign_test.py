#!/usr/bin/env python3
"""Checks of `roughvib analyze` / `roughvib synth` on the shipped campaign (issue 8).

usage: campaign_test.py ROUGHVIB SOURCE_DIR WORK_DIR CHECK
  kappa     analyze examples/campaign-sp400 --json: summary.json contract keys, the generator's
            true kappa inside the fitted 95% interval, the lifted record listed without a peak,
            every output file present, the records inside the gauge range (under 1% at its limits),
            results.h5's datasets and @units exactly as data_schema/results.md lists them
  cache     a copy of the campaign analysed twice: the second run reuses every record; after one
            sample of one file is changed (h5py), exactly that file is analysed again
  chromium  (after kappa) report.html rendered by headless Chromium: every figure has a non-empty SVG, every
            table has data rows; the screenshot is kept as WORK_DIR/report-screenshot.png
  chromium_rough  (after rough) the same for the rough campaign's report, plus its rough column,
            triangles and summary sentence (WORK_DIR/report-screenshot-rough.png)
  synth     `roughvib synth` with a small configuration writes a campaign that validates against
            data_schema/campaign.schema.json and analyses; with the paper's +-50 um gauge range
            every record is warned of as clipped
  rough     analyze examples/campaign-sp400-rough (simulate.rough): a rough-surface prediction at
            every point, equal to `roughvib ensemble` run by hand with the campaign's values, the
            closed form's trends (up with load, down with speed), results.h5 and report.html carry
            it, and a re-run takes every ensemble from the cache
  peaks_agree  `roughvib peaks FILE --json` with the manifest's settings gives exactly (every
            double) the campaign's per-record result, on one recording of each kind the shipped
            campaign has (rpm from the manifest, from the record's metadata, no bounce, run-up):
            both run the one record analysis (signal/record_peaks.h)
  user_csv  a user's own CSV campaign as a lab writes it: decimal commas, single-column files
            headed `gap (um)` with a `# rate_Hz` line, the load and speed in header lines with
            units (`# Load: 0,45 N`, `# speed = 16 m/s`): analyses with the options in campaign.json
            only (`import.decimal_comma`), every operating point read from the headers, and the
            main peak at the tone each file carries
  structural  six CSV recordings with a 600 Hz structural mode stronger than the roughness
            line: 600 Hz named structural, the roughness lines the main peaks, xi's interval
            holding the truth; with modes only, no fit and a warning saying why
  mixed_units  recordings in m and in m/s^2 in one campaign: results.h5 gives each /peaks row its
            unit (amplitude_units) and each record's spectrum its own @units
  mains     (issue 27) accelerometer CSVs with mains hum at 50/150/250/350 Hz stronger than the
            roughness line and a Q = 50 mode at 330 Hz: one mains family, reported once, labelled
            mains in peaks.csv, never a main peak; the main peaks at the roughness lines; a spindle
            order on a mains line said in a warning
  mains60   the same with 60/180/300/420 Hz hum
  short_record  a 0.2 s record in a 20..1000 Hz band: a warning with its 5 Hz bins and the
            length it needs
  unit_mistake  `# load_N: 450` (meant mN) on a 2 g slider: not fitted, the message names the
            load and the fix `# load: 450 mN`
  rough_failure  a rough scene steep enough that the slider tips over at some points: the
            analysis still completes; exactly the failed points have no prediction and a warning;
            with one wear cycle the others also give the worn shape's prediction
"""
import json
import math
import os
import re
import shutil
import subprocess
import sys

roughvib, src, work, check = sys.argv[1:5]
campaign = os.path.join(src, "examples", "campaign-sp400")
os.makedirs(work, exist_ok=True)


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def run(args, timeout=300):
    p = subprocess.run([roughvib] + args, capture_output=True, text=True, timeout=timeout)
    if p.returncode != 0:
        fail(f"{args} exited {p.returncode}\nstdout: {p.stdout}\nstderr: {p.stderr}")
    return p.stdout


def predicted(F, v, xi_deg):
    """Eq. (40)'s measured-frequency reading f_m = f_c / 2 from `roughvib predict`, for the
    shipped slider (m = 2 g, w = 10.9 mm, k_l = 0.2, k_r = 0.25) and eps = 0.1."""
    return json.loads(run(["predict", "--mass-kg", "0.002", "--width-m", "0.0109", "--kl", "0.2", "--kr", "0.25",
                           "--eps", "0.1", "--xi-deg", str(xi_deg), "--load-N", str(F), "--speed-m-s", str(v),
                           "--json"]))


def write_gap_csv(path, F, v, x):
    """A 10 kHz CSV recording of `x` in um with its load and speed in the header."""
    with open(path, "w") as fh:
        fh.write(f"# load_N: {F}\n# speed_m_s: {v}\n# rate_Hz: 10000\ngap (um)\n")
        fh.writelines(f"{val:.4f}\n" for val in x)


def fresh_dir(name):
    """WORK_DIR/name, emptied."""
    d = os.path.join(work, name)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    return d


def tone(f0, rng, fs=10000.0, n=20000):
    """A recording of a steady bounce: 10 um at f0 Hz plus 0.3 um RMS noise, n samples at fs."""
    import numpy as np
    return 10 * np.sin(2 * np.pi * f0 * np.arange(n) / fs) + 0.3 * rng.standard_normal(n)


def documented_columns(md):
    """{group: {dataset: (units, conditional)}} of the results.h5 tables data_schema/results.md
    lists (its "### `/group`" sections and their "| `name` | type | @units | ..." rows)."""
    out, group = {}, None
    for line in md.splitlines():
        m = re.match(r"#{3,4} `(/[^`]*)`", line)
        if m:
            group = m.group(1)
            out.setdefault(group, {})
        elif line.startswith("## "):
            group = None
        elif group:
            m = re.match(r"\| `([A-Za-z_0-9]+)` \| (?:float64|int64|string)[^|]*\| ([^|]*) \|", line)
            if m:
                out[group][m.group(1)] = (m.group(2).strip(), "Only when the manifest has" in line)
    return out


def analysed(out_dir, src_dir=campaign, extra=()):
    return json.loads(run(["analyze", src_dir, "-o", out_dir, "--json", *extra]))


if check == "leading_fit":
    # Issue 16: a campaign where the closed form is exact (frequencies from `roughvib predict`,
    # Eq. (40), true xi = 1.68 deg, 0.1 Hz of wander) with the simulator running: the corrected
    # fit divides by the simulated bounce's departure from Eq. (40), which these data do not
    # have, so it must not lead; the closed-form fit leads and the corrected fit's failure is
    # said in report.html's warnings box and on the terminal.
    import numpy as np
    d = fresh_dir("closed-form-exact")
    rng = np.random.default_rng(16)
    xi_true = 1.68
    points = [(0.3, 16.0), (0.45, 16.0), (0.6, 16.0), (0.45, 12.0), (0.45, 20.0)]
    recordings = []
    for i, (F, v) in enumerate(points):
        x = tone(predicted(F, v, xi_true)["f_m_Hz"], rng)
        write_gap_csv(os.path.join(d, f"point{i + 1}.csv"), F, v, x)
        recordings.append({"file": f"point{i + 1}.csv"})
    manifest = {"slider": {"mass_kg": 0.002, "width_m": 0.0109, "kl": 0.2, "kr": 0.25}, "recordings": recordings,
                "analysis": {"band_lo_Hz": 50, "band_hi_Hz": 1000},
                "fit": {"model": "eq40", "free": ["xi_deg"], "fixed": {"eps": 0.1}},
                "simulate": {"phases": 4, "duration_s": 0.5}}
    with open(os.path.join(d, "campaign.json"), "w") as fh:
        json.dump(manifest, fh)
    out = os.path.join(d, "analysis")
    s = analysed(out, src_dir=d)
    lead, C = s["leading_fit"], s["fit_sim_corrected"]
    print(f"closed-form p = {s['fit']['p_value']}, corrected p = {C and C['p_value']}: leading {lead['which']}")
    if lead["which"] != "closed_form" or not lead["passes"]:
        fail(f"leading_fit on a closed-form-exact campaign: {lead}")
    xi = s["fit"]["parameters"]["xi_deg"]
    if not xi["ci95"][0] <= xi_true <= xi["ci95"][1]:
        fail(f"the leading fit's xi interval {xi['ci95']} misses the truth {xi_true}")
    if C is not None and C["p_value"] is not None and C["p_value"] < 0.01:
        said = "simulator-corrected fit is not used: it fails its goodness-of-fit test"
        if not any(said in w for w in s["warnings"]):
            fail(f"summary.json warnings do not say the corrected fit fails: {s['warnings']}")
        html = open(os.path.join(out, "report.html")).read()
        box = re.search(r'<div class="warn">(.*?)</div>', html, re.S)
        if not box or said not in box.group(1):
            fail("report.html's warnings box does not say the corrected fit fails")
        if "Correct" in re.search(r'<p class="big">(.*?)</p>', html, re.S).group(1):
            fail("report.html's first answer calls the corrected fit a correction")
        terminal = subprocess.run([roughvib, "analyze", d, "-o", out], capture_output=True, text=True).stdout
        if "leading fit: closed-form fit (Eq. (40)), because it passes" not in terminal or "warning: the " + said not in terminal:
            fail("the terminal does not lead with the closed form and warn about the corrected fit:\n" + terminal[-3000:])
    print("ok: the closed-form fit leads where it is exact; the corrected fit's failure is said")
elif check == "kappa":
    # Emptied first: its second run reads the cache, and a cache left by an older build of a
    # persistent build folder is keyed by kCacheVersion, not by the code that made it.
    out = fresh_dir("kappa")
    s = analysed(out, extra=["--no-cache"])
    for k in ["fit", "operating_points", "warnings"]:
        if k not in s:
            fail(f"summary.json lacks {k}")
    # Issue 16: the shipped records stay inside the gauge range (read with h5py, not roughvib):
    # under 1% of samples at the limits, and no clipping warning anywhere.
    import h5py
    import numpy as np
    for f in sorted(os.listdir(campaign)):
        if f.endswith(".h5"):
            with h5py.File(os.path.join(campaign, f), "r") as h:
                d = h["channels/ch0000/data"]
                x, R = d[()] * d.attrs["conversion"], h["metadata/gauge/range_m"][()]
                at = float(np.mean(np.abs(x) >= R - 0.5 * d.attrs["resolution"]))
                if at >= 0.01:
                    fail(f"{f}: {100 * at:.1f}% of the samples at the gauge limits +-{R} m")
    if any("clipp" in w for w in s["warnings"]):
        fail(f"a clipping warning on the shipped example: {s['warnings']}")
    for op in s["operating_points"]:
        for k in ["file", "load_N", "speed_m_s", "main_peak_Hz", "main_peak_sigma_Hz",
                  "predicted_closed_form_Hz", "predicted_sim_Hz"]:
            if k not in op:
                fail(f"operating point {op.get('file')} lacks {k}")
    for name in ["summary.json", "series.csv", "peaks.csv", "results.h5", "report.html"]:
        if not os.path.getsize(os.path.join(out, name)):
            fail(f"{name} is empty")
    with open(os.path.join(out, "summary.json")) as f:
        if json.load(f)["fit"] != s["fit"]:
            fail("--json output differs from summary.json")
    truth = json.load(open(os.path.join(campaign, "campaign.json")))["truth"]
    # The records come from the simulator, which departs from Eq. (40) by a few percent here:
    # the closed-form fit's kappa is biased (reported, not tested); the simulator-corrected fit
    # must recover the truth within its 95% interval.
    k0 = s["fit"]["kappa"]
    print(f"closed-form kappa = {k0['value']} (95% {k0['ci95'][0]} .. {k0['ci95'][1]})")
    if s["fit_sim_corrected"] is None:
        fail("no simulator-corrected fit")
    kappa = s["fit_sim_corrected"]["kappa"]
    lo, hi = kappa["ci95"]
    print(f"kappa = {kappa['value']} (95% {lo} .. {hi}), true {truth['kappa']}")
    if not (lo <= truth["kappa"] <= hi):
        fail(f"true kappa {truth['kappa']} outside the fitted 95% interval [{lo}, {hi}]")
    # A spread-free interval would pass trivially only if it were huge: it must be informative.
    if (hi - lo) > 0.2 * kappa["value"]:
        fail(f"kappa interval [{lo}, {hi}] is wider than 20% of kappa: not informative")
    # Issue 16: one rule picks the leading fit; here (records from the simulator) the corrected one.
    lead = s["leading_fit"]
    if lead["which"] != "sim_corrected" or not lead["passes"] or lead["other"] != "closed_form":
        fail(f"leading_fit: {lead}")
    terminal = subprocess.run([roughvib, "analyze", campaign, "-o", out], capture_output=True, text=True).stdout
    if "leading fit: simulator-corrected fit, because it passes" not in terminal or \
            "other fit: closed-form fit (Eq. (40)), not chosen: it fails its goodness-of-fit test" not in terminal or \
            "warning: closed-form fit (Eq. (40)): poor fit" not in terminal:
        fail("the terminal does not lead with the corrected fit and give the closed form's warnings:\n" + terminal[-3000:])
    if "law: f = C' F / v_s, C' = " not in terminal:
        fail("the terminal does not give the leading fit's frequency law")
    # Issue 16's presentation items, read from report.html.
    html = open(os.path.join(out, "report.html")).read()
    law = s["leading_fit"]["frequency_law"]
    m = re.search(r'<p id="frequency-law">Frequency law: <b>f = C\' F / v_s with C\' = ([0-9.]+) Hz&middot;\(m/s\)/N</b> '
                  r'\(95% interval ([0-9.]+) to ([0-9.]+)\)', html)
    if not m:
        fail("report.html does not state the leading fit's frequency law with its interval")
    c, lo, hi = map(float, m.groups())
    # Printed with the interval's decimals: within half a unit of the last printed digit.
    half = 0.5 * 10 ** -len(m.group(1).split(".")[1]) if "." in m.group(1) else 0.5
    if abs(c - law["c_prime_Hz_m_per_s_per_N"]) > half or not lo < c < hi:
        fail(f"frequency law in report.html {m.groups()} against summary.json {law}")
    # The law itself: C' F / v_s is Eq. (40)'s closed form at the leading fit's kappa, i.e. what
    # `roughvib predict` gives at xi = atan(kappa K_eps) with eps = 0.1 (1e-6: both are double
    # arithmetic on the same kappa, through different code).
    kappa_lead = s["fit_sim_corrected" if s["leading_fit"]["which"] == "sim_corrected" else "fit"]["kappa"]["value"]
    f_law = law["c_prime_Hz_m_per_s_per_N"] * 0.45 / 16
    f_pred = predicted(0.45, 16, math.degrees(math.atan(kappa_lead * (1 - 0.1) / (1 + 0.1))))["f_m_Hz"]
    if abs(f_law / f_pred - 1) > 1e-6:
        fail(f"C' F / v_s = {f_law} Hz at 0.45 N, 16 m/s; roughvib predict at the leading kappa: {f_pred} Hz")
    cap = re.search(r'data-kind="eps-xi">.*?<figcaption>(.*?)</figcaption>', html, re.S).group(1)
    if "both free" in cap or "eps held fixed at 0.1" not in cap:
        fail(f"eps-xi caption with eps fixed: {cap}")
    res = re.search(r'data-kind="residuals">(.*?)</figure>', html, re.S).group(1)
    if ">load F [N]</text>" not in res or ">sliding speed v_s [m/s]</text>" not in res or "index" in res:
        fail("the residuals are not plotted against load and speed")
    if "analysis band" not in re.search(r'data-kind="spectrum">(.*?)</figure>', html, re.S).group(1):
        fail("the per-record spectrum does not shade the analysis band")
    if re.search(r'>-?[0-9.]+e[+-]0[0-9]</text>', html):
        fail("a tick label in exponent form: " + re.search(r'>-?[0-9.]+e[+-]0[0-9]</text>', html).group(0))
    eps_row = re.search(r'<tr><td>eps</td><td>fixed</td>.*?</tr>', html).group(0)
    if "<td>0</td>" in eps_row:
        fail(f"a fixed parameter shows a standard error of 0: {eps_row}")
    no_peak = [op["file"] for op in s["operating_points"] if op["main_peak_Hz"] is None]
    if not any("lifted" in f for f in no_peak):
        fail(f"the lifted record is not listed without a peak: {no_peak}")
    if not any("lifted" in w for w in s["warnings"]):
        fail("no warning names the record without a peak")
    sims = [op["predicted_sim_Hz"] for op in s["operating_points"] if op["series"]]
    if not all(v is not None and v > 0 for v in sims):
        fail(f"simulator predictions missing: {sims}")
    with h5py.File(os.path.join(out, "results.h5"), "r") as h:
        if h.attrs["schema"] != "roughvib.campaign-results":
            fail("results.h5 schema attribute")
        n = len(s["operating_points"])
        if h["operating_points/main_peak_Hz"].shape != (n,):
            fail("results.h5 operating_points shape")
        if abs(h["fit/kappa"][0] - k0["value"]) > 1e-12 * k0["value"]:
            fail("results.h5 kappa differs from summary.json")
        if abs(h["fit/kappa_sim_corrected"][0] - kappa["value"]) > 1e-12 * kappa["value"]:
            fail("results.h5 simulator-corrected kappa differs from summary.json")
        # Issue 26: the file has exactly the datasets data_schema/results.md (generated from the
        # descriptions) lists, with its @units; channel units are the records' ("m" here).
        with open(os.path.join(src, "data_schema", "results.md")) as f:
            documented = documented_columns(f.read())
        checked = 0
        for group, columns in documented.items():
            if group not in h:
                continue
            present = {k for k, v in h[group].items() if isinstance(v, h5py.Dataset)}
            for name, (units, conditional) in columns.items():
                if name not in present:
                    if not conditional:
                        fail(f"results.h5 {group} lacks {name}, which results.md lists")
                    continue
                want = "m" if units == "channel unit" else units
                got = h[group][name].attrs.get("units", "")
                got = got.decode() if isinstance(got, bytes) else got
                if got != want:
                    fail(f"results.h5 {group}/{name}: @units {got!r}, results.md says {want!r}")
                checked += 1
            if present - set(columns):
                fail(f"results.h5 {group} has {sorted(present - set(columns))}, not in results.md")
        if checked < 30:
            fail(f"only {checked} datasets of results.h5 checked against results.md")
        print(f"{checked} datasets of results.h5 as results.md describes them")
    print("ok")
elif check == "cache":
    # A small synthetic campaign (3 short records, no simulator) keeps this quick.
    copy = os.path.join(work, "cache-campaign")
    shutil.rmtree(copy, ignore_errors=True)
    run(["synth", "-o", copy, "--seed", "11", "--duration-s", "0.5", "--loads-N", "0.4", "0.5",
         "--speeds-m-s", "12", "--no-run-up", "--no-lifted", "--sample-rate-Hz", "50000"])
    mpath = os.path.join(copy, "campaign.json")
    m = json.load(open(mpath))
    m["simulate"]["enabled"] = False
    json.dump(m, open(mpath, "w"), indent=1)
    out = os.path.join(work, "cache-out")
    shutil.rmtree(out, ignore_errors=True)
    first = run(["analyze", copy, "-o", out])
    if not re.search(r"cache: 0 record\(s\) reused", first):
        fail("first run should analyse everything:\n" + first)
    second = run(["analyze", copy, "-o", out])
    n = len(m["recordings"])
    if not re.search(rf"cache: {n} record\(s\) reused.*, 0 analysed", second):
        fail("second run should reuse every record:\n" + second)
    import h5py
    target = sorted(f for f in os.listdir(copy) if f.endswith(".h5"))[0]
    with h5py.File(os.path.join(copy, target), "r+") as h:
        d = h["channels/ch0000/data"]
        d[10] = d[10] + 1
    third = run(["analyze", copy, "-o", out])
    if not re.search(rf"cache: {n - 1} record\(s\) reused.*, 1 analysed", third):
        fail("after changing one file exactly that file should be analysed again:\n" + third)
    line = [l for l in third.splitlines() if l.startswith(target)]
    if not line or "analysed" not in line[0]:
        fail(f"{target} not reported as analysed:\n{third}")
    print("ok")
elif check in ("chromium", "chromium_rough"):
    # Renders the report the `kappa` (or `rough`) check wrote (ctest fixtures campaign_report,
    # campaign_rough_report).
    name = "kappa" if check == "chromium" else "rough"
    html = os.path.join(work, name, "report.html")
    if not os.path.exists(html):
        fail(f"{html} missing: run the {name} check first")
    text = open(html).read()
    for bad in ["http://", "https://", "<script", "src=\""]:
        if bad in text.replace('xmlns="http://www.w3.org/2000/svg"', ""):
            fail(f"report.html is not self-contained: contains {bad!r}")
    chromium = shutil.which("chromium") or fail("chromium not installed (scripts/install-deps.sh)")
    flags = [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
             f"--user-data-dir={os.path.join(work, 'chromium-profile-' + name)}"]
    dom = subprocess.run(flags + ["--dump-dom", "file://" + html], capture_output=True, text=True,
                         timeout=120).stdout
    figures = re.findall(r'<figure class="plot" data-kind="([^"]+)">(.*?)</figure>', dom, re.S)
    kinds = {k for k, _ in figures}
    for want in ["freq-vs-load", "freq-vs-speed", "residuals", "measured-vs-predicted", "spectrogram",
                 "displacement", "spectrum"]:
        if want not in kinds:
            fail(f"no {want} figure in the rendered DOM (have {sorted(kinds)})")
    for kind, body in figures:
        marks = len(re.findall(r"<(polyline|circle|rect|line|polygon)\b", body))
        if "<svg" not in body or marks < 5 or "<figcaption>" not in body:
            fail(f"figure {kind} is empty ({marks} marks)")
        if not re.search(r"\[(Hz|N|m/s|um|s|ms|deg)\]|sigma", body):
            fail(f"figure {kind} has no axis label with units")
    tables = re.findall(r"<table[^>]*>(.*?)</table>", dom, re.S)
    if len(tables) < 4:
        fail(f"only {len(tables)} tables")
    for t in tables:
        if len(re.findall(r"<tr>", t)) < 2:
            fail("a table without data rows: " + t[:200])
    if "Summary" not in dom or "kappa" not in dom:
        fail("no plain-language summary")
    if check == "chromium":
        # Issue 16: the first screen leads with the fit that passes its own test. On the shipped
        # (simulator-made) campaign that is the simulator-corrected one; the closed form's poor
        # fit is said in the warnings box.
        summary = re.search(r'<section class="summary".*?</section>', dom, re.S).group(0)
        first = re.search(r'<p class="big">(.*?)</p>', summary, re.S)
        if not first or not first.group(1).startswith("Simulator-corrected fit: <b>"):
            fail(f"the first bold answer is not the simulator-corrected fit: {first.group(1)[:200] if first else None}")
        box = re.search(r'<div class="warn">(.*?)</div>', summary, re.S)
        if not box or "closed-form fit (Eq. (40)) is not used: it fails its goodness-of-fit test" not in box.group(1):
            fail("the warnings box does not say why the closed-form fit is not used")
    if check == "chromium_rough":
        # The rough predictions: a table column with a value in every row, a triangle per point
        # with a peak in measured-vs-predicted, a sentence in the summary.
        ops = re.search(r'<table id="operating-points">(.*?)</table>', dom, re.S).group(1)
        head = re.findall(r"<th>(.*?)</th>", ops)
        if "rough ensemble [Hz]" not in head:
            fail(f"no rough column in the operating-points table: {head}")
        col = head.index("rough ensemble [Hz]")
        for row in re.findall(r"<tr>(.*?)</tr>", ops)[1:]:
            cells = re.findall(r"<td>(.*?)</td>", row)
            if not re.match(r"\d", cells[col]):
                fail(f"operating-points row without a rough prediction: {cells}")
        mvp = dict(figures)["measured-vs-predicted"]
        n_peaks = len(re.findall(r"<tr>", ops)) - 2   # header and the lifted record
        if len(re.findall(r"<polygon points=", mvp)) < n_peaks:
            fail("measured-vs-predicted lacks rough-surface triangles")
        if "Rough-surface ensembles (scene" not in dom:
            fail("no rough-surface sentence in the summary")
    shot = os.path.join(work, f"report-screenshot{'' if name == 'kappa' else '-rough'}.png")
    if os.path.exists(shot):
        os.remove(shot)
    subprocess.run(flags + ["--window-size=1100,1400", f"--screenshot={shot}", "file://" + html],
                   capture_output=True, timeout=120)
    if not os.path.exists(shot) or os.path.getsize(shot) < 20000:
        fail("no screenshot (or a blank one)")
    print(f"ok: {len(figures)} figures, {len(tables)} tables, screenshot {shot}")
elif check == "synth":
    out = os.path.join(work, "synth-small")
    shutil.rmtree(out, ignore_errors=True)
    run(["synth", "-o", out, "--seed", "7", "--duration-s", "0.5", "--loads-N", "0.3", "0.5",
         "--speeds-m-s", "12", "--no-run-up", "--no-lifted", "--sample-rate-Hz", "50000"])
    import jsonschema
    schema = json.load(open(os.path.join(src, "data_schema", "campaign.schema.json")))
    manifest = json.load(open(os.path.join(out, "campaign.json")))
    jsonschema.validate(manifest, schema)
    if len(manifest["recordings"]) != 3:
        fail(f"expected 3 recordings, got {len(manifest['recordings'])}")
    s = analysed(os.path.join(out, "analysis"), out)
    if s["fit"] is None or s["fit"]["status"] != "converged":
        fail("small synthetic campaign did not fit")
    # The paper's own gauge range (+-50 um) is far below these bounces: the records clip, and
    # the analysis says so for each of them.
    clipped = os.path.join(work, "synth-small-clipped")
    shutil.rmtree(clipped, ignore_errors=True)
    run(["synth", "-o", clipped, "--seed", "7", "--duration-s", "0.5", "--loads-N", "0.3", "0.5",
         "--speeds-m-s", "12", "--no-run-up", "--no-lifted", "--sample-rate-Hz", "50000", "--gauge-range-m", "5e-5"])
    c = analysed(os.path.join(clipped, "analysis"), clipped, extra=["--no-cache"])
    warned = {m["file"] for m in manifest["recordings"] if any(m["file"] in w and "the gauge clipped" in w for w in c["warnings"])}
    if len(warned) != 3:
        fail(f"clipping warned for {sorted(warned)} of 3 records: {c['warnings']}")
    if "gauge-range-m 5e-5" not in json.load(open(os.path.join(clipped, "campaign.json")))["comment"]:
        fail("campaign.json's comment does not give the command with its gauge range")
    print("ok")
elif check == "rough":
    rough = os.path.join(src, "examples", "campaign-sp400-rough")
    out = os.path.join(work, "rough")
    shutil.rmtree(out, ignore_errors=True)
    s = analysed(out, rough)
    re_ = s["rough_ensemble"]
    if re_ is None or re_["failed"] != 0 or re_["message"]:
        fail(f"rough ensembles did not run everywhere: {re_}")
    manifest = json.load(open(os.path.join(rough, "campaign.json")))
    lo, hi = manifest["analysis"]["band_lo_Hz"], manifest["analysis"]["band_hi_Hz"]
    pts = {op["file"]: op for op in s["operating_points"]}
    for op in s["operating_points"]:
        f, sg = op["predicted_rough_Hz"], op["predicted_rough_sigma_Hz"]
        if f is None or not (lo <= f <= hi) or not (sg is not None and sg > 0):
            fail(f"{op['file']}: rough prediction {f} +- {sg} not in the band [{lo}, {hi}] Hz")
        if op["predicted_rough_worn_Hz"] is not None:
            fail("wear_cycles = 0 but a worn prediction is given")
    # Independent path: the same ensemble through `roughvib ensemble` with the campaign's values
    # set by hand must give the same maximum to the bin (same seeds, same code path underneath,
    # so any difference is a wiring error, not noise).
    sl, sim = manifest["slider"], manifest["simulate"]
    op = next(o for o in s["operating_points"] if o["file"].endswith("rec-04-F0.55N-v16ms.h5"))
    sets = [f"body.mass_kg={sl['mass_kg']!r}", f"body.width_m={sl['width_m']!r}", f"body.kl={sl['kl']!r}",
            f"contacts.kr={sl['kr']!r}", f"contacts.profile.spacing_m={sl['width_m'] / 399!r}",
            f"load_N={op['load_N']!r}", f"speed_m_s={op['speed_m_s']!r}", f"restitution.normal={re_['eps']!r}",
            "restitution.tangential=0", "friction=0", f"surface.xi_deg={re_['xi_deg']!r}",
            f"duration_s={sim['duration_s']!r}", "output.sample_rate_Hz=5000"]
    args = ["ensemble", os.path.join(src, "examples", "scenes", "rough-sp400.json"), "--json",
            "--realisations", str(sim["rough"]["realisations"]), "--wear-cycles", "0",
            "--band-lo-Hz", str(lo), "--band-hi-Hz", str(hi), "--smooth-Hz", str(sim["rough"]["smooth_Hz"])]
    for kv in sets:
        args += ["--set", kv]
    e = json.loads(run(args))
    if e["initial"]["xdot_peak_Hz"] != op["predicted_rough_Hz"]:
        fail(f"campaign rough prediction {op['predicted_rough_Hz']} Hz differs from `roughvib ensemble` "
             f"{e['initial']['xdot_peak_Hz']} Hz at the same values")
    # Eq. (40)'s trends hold for the random surface too (the bounce is driven the same way): over
    # the load series (v = 16 m/s) d ln f / d ln F > 0 and over the speed series (F = 0.45 N)
    # d ln f / d ln v < 0, each by more than twice its standard error (weighted least squares on
    # the logs with each point's sigma). The whole series, not its two end points: one chaotic
    # ensemble point carries a 10-20% sigma, and two of them alone decide by chance (the speed
    # ends, 287 +- 37 and 210 +- 17 Hz, were 1.9 sigma apart while the series slope is 2.4 sigma).
    def log_slope(pattern):
        xs, ys, ws = [], [], []
        for f, op in pts.items():
            m = re.search(pattern, f)
            if m and op["predicted_rough_Hz"]:
                xs.append(math.log(float(m.group(1))))
                ys.append(math.log(op["predicted_rough_Hz"]))
                ws.append((op["predicted_rough_Hz"] / op["predicted_rough_sigma_Hz"]) ** 2)
        if len(xs) < 4:
            fail(f"series {pattern}: {len(xs)} points")
        sw = sum(ws)
        xb = sum(w * x for w, x in zip(ws, xs)) / sw
        yb = sum(w * y for w, y in zip(ws, ys)) / sw
        sxx = sum(w * (x - xb) ** 2 for w, x in zip(ws, xs))
        slope = sum(w * (x - xb) * (y - yb) for w, x, y in zip(ws, xs, ys)) / sxx
        return slope, sxx ** -0.5, [(round(math.exp(x), 3), round(math.exp(y))) for x, y in zip(xs, ys)]
    for name, pattern, sign in [("load", r"F([\d.]+)N-v16ms", +1), ("speed", r"F0\.45N-v(\d+)ms", -1)]:
        slope, se, series = log_slope(pattern)
        if not sign * slope > 2 * se:
            fail(f"rough prediction against {name}: d ln f / d ln {name} = {slope:.3f} +- {se:.3f}, {series}")
        print(f"ok rough d ln f / d ln {name} = {slope:.3f} +- {se:.3f}")
    import h5py
    with h5py.File(os.path.join(out, "results.h5"), "r") as h:
        if h.attrs["schema_version"] != "1.1":
            fail("results.h5 schema_version")
        col = list(h["operating_points/predicted_rough_Hz"][:])
        if col != [o["predicted_rough_Hz"] for o in s["operating_points"]]:
            fail("results.h5 predicted_rough_Hz differs from summary.json")
    html = open(os.path.join(out, "report.html")).read()
    if "rough ensemble [Hz]" not in html or "rough-surface ensemble" not in html:
        fail("report.html does not show the rough-surface predictions")
    again = run(["analyze", rough, "-o", out])
    n = len(s["operating_points"])
    if not re.search(rf"rough-surface ensembles .*; {n} point\(s\) from cache\)", again):
        fail("a re-run should take every rough ensemble from the cache:\n" + again)
    print("ok: " + ", ".join(f"{o['predicted_rough_Hz']:.0f}" for o in s["operating_points"]) + " Hz")
elif check == "rough_failure":
    # Three recordings of the shipped campaign, the sawtooth simulator off (only the rough path
    # runs), and a counter surface with steeper neighbour slopes than rough-sp400.json's.
    base = os.path.join(src, "examples", "campaign-sp400")
    d = os.path.join(work, "rough-failure")
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    m = json.load(open(os.path.join(base, "campaign.json")))
    keep = ["rec-01-F0.3N-v16ms.h5", "rec-03-F0.45N-v16ms.h5", "rec-05-F0.65N-v16ms.h5"]
    m["recordings"] = [dict(r, file=os.path.join(base, r["file"])) for r in m["recordings"] if r["file"] in keep]
    m["allow_outside"] = True  # the recordings stay in examples/campaign-sp400
    scene = json.load(open(os.path.join(src, "examples", "scenes", "rough-sp400.json")))
    scene["surface"]["profile"]["spacing_m"] = 2e-4   # 2.5x steeper: tips at the lower loads,
    scene["surface"]["profile"]["height_range_m"] = 1e-5  # the highest load holds the slider down
    json.dump(scene, open(os.path.join(d, "steep.json"), "w"))
    m["simulate"] = {"enabled": False, "duration_s": 0.5,
                     "rough": {"scene": "steep.json", "realisations": 4, "wear_cycles": 1}}
    json.dump(m, open(os.path.join(d, "campaign.json"), "w"))
    s = analysed(os.path.join(d, "analysis"), d, extra=["--no-cache"])
    re_ = s["rough_ensemble"]
    missing = [o["file"] for o in s["operating_points"] if o["predicted_rough_Hz"] is None]
    if re_["failed"] != len(missing) or not missing or len(missing) == len(s["operating_points"]):
        fail(f"expected some (not all) points to fail without a prediction: failed = {re_['failed']}, "
             f"missing = {missing}")
    for f in missing:
        if not any(w.startswith("rough-surface ensemble at " + f) and "unstable-rotation" in w for w in s["warnings"]):
            fail(f"no warning names {f}'s failed ensemble: {s['warnings']}")
    if s["fit"] is None or s["fit"]["status"] != "converged":
        fail("the fit should not depend on the rough ensembles")
    # wear_cycles = 1: the points that ran also give the worn shape's prediction, in the band.
    for o in s["operating_points"]:
        if o["file"] in missing:
            if o["predicted_rough_worn_Hz"] is not None:
                fail(f"{o['file']}: a worn prediction without an initial one")
        elif not (o["predicted_rough_worn_Hz"] and 50 <= o["predicted_rough_worn_Hz"] <= 1000
                  and o["predicted_rough_worn_sigma_Hz"] > 0):
            fail(f"{o['file']}: no worn prediction in the band: {o}")
    if re_["wear_cycles"] != 1:
        fail("rough_ensemble.wear_cycles")
    html = open(os.path.join(d, "analysis", "report.html")).read()
    if "rough, worn [Hz]" not in html:
        fail("report.html lacks the worn column")
    print(f"ok: {len(missing)} of {len(s['operating_points'])} points failed, each with a warning")
elif check == "peaks_agree":
    # The campaign's per-record results are its cache entries (OUT/cache/HASH.json, HASH from
    # summary.json); the simulator is switched off in a copy of the manifest (the records' analysis
    # does not depend on it).
    d = os.path.join(work, "peaks-agree")
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    manifest = json.load(open(os.path.join(campaign, "campaign.json")))
    manifest["simulate"] = {"enabled": False}
    # One recording of each kind (the others take the same code paths; 5 of 11 keeps the test short).
    kinds = ("rec-01-", "rec-05-", "rec-06-", "rec-10-", "rec-11-")
    manifest["recordings"] = [r for r in manifest["recordings"] if r["file"].startswith(kinds)]
    if len(manifest["recordings"]) != len(kinds):
        fail(f"the shipped campaign no longer has the recordings {kinds}")
    for r in manifest["recordings"]:
        r["file"] = os.path.join(campaign, r["file"])
    manifest["allow_outside"] = True  # read from the shipped campaign's folder
    with open(os.path.join(d, "campaign.json"), "w") as f:
        json.dump(manifest, f)
    s = analysed(os.path.join(d, "analysis"), src_dir=d)
    a = manifest["analysis"]
    # One `peaks` run per spindle speed the manifest gives (records without one: their metadata).
    by_rpm = {}
    for entry in manifest["recordings"]:
        by_rpm.setdefault(entry.get("spindle_rpm"), []).append(entry["file"])
    peaks_of = {}
    for rpm, files in by_rpm.items():
        args = ["peaks", *files, "--json", "--band", f"{a['band_lo_Hz']}:{a['band_hi_Hz']}",
                "--window", a.get("window", "hann")] + ([] if rpm is None else ["--rpm", repr(rpm)])
        for r in json.loads(run(args))["records"]:
            peaks_of[r["file"]] = r
    compared = 0
    for entry, rec in zip(manifest["recordings"], s["records"]):
        with open(os.path.join(d, "analysis", "cache", rec["hash"] + ".json")) as f:
            camp = json.load(f)
        pk = peaks_of[entry["file"]]
        name = os.path.basename(entry["file"])
        for key in ["mode", "spindle_rpm", "channel", "samples", "sample_rate_Hz"]:
            if pk[key] != camp[key]:
                fail(f"{name}: {key} {pk[key]!r} (peaks) != {camp[key]!r} (analyze)")
        if len(pk["peaks"]) != len(camp["peaks"]):
            fail(f"{name}: {len(pk['peaks'])} peaks (peaks) != {len(camp['peaks'])} (analyze)")
        for i, (p, c) in enumerate(zip(pk["peaks"], camp["peaks"])):
            for key in ["frequency_Hz", "frequency_sigma_Hz", "amplitude", "snr_dB", "width_Hz", "label"]:
                if p[key] != c[key]:
                    fail(f"{name}: peaks[{i}].{key} {p[key]!r} (peaks) != {c[key]!r} (analyze)")
        if (pk["main_peak"] is None) != (camp["main_peak"] is None):
            fail(f"{name}: main peak {pk['main_peak']} (peaks) vs {camp['main_peak']} (analyze)")
        if pk["main_peak"] is not None:
            for key in ["frequency_Hz", "frequency_sigma_Hz", "jitter_sigma_Hz"]:
                if pk["main_peak"][key] != camp["main_peak"][key]:
                    fail(f"{name}: main_peak.{key} {pk['main_peak'][key]!r} (peaks) != "
                         f"{camp['main_peak'][key]!r} (analyze)")
        elif (pk["message"] or "") != camp["message"]:
            fail(f"{name}: message {pk['message']!r} (peaks) != {camp['message']!r} (analyze)")
        compared += 1
    modes = sorted({r["mode"] for r in s["records"]})
    if compared != len(kinds) or modes != ["run-up", "steady"]:
        fail(f"compared {compared} recordings of modes {modes}")
    print(f"ok: {compared} recordings ({', '.join(modes)}): peaks == analyze to the last bit")
elif check == "user_csv":
    import numpy as np
    d = fresh_dir("user-csv")
    # Eq. (40)'s law f = C F / v_s with the shipped slider: tones at C F / v (C = 800 Hz m/s / N),
    # 10 um amplitude, 0.3 um noise, 10 kHz for 2 s; the values written with decimal commas.
    rng = np.random.default_rng(7)
    C = 800.0
    points = [(0.3, 16.0), (0.45, 16.0), (0.6, 16.0), (0.45, 12.0), (0.45, 20.0)]
    recordings = []
    for i, (F, v) in enumerate(points):
        x = tone(C * F / v, rng)
        name = f"run{i + 1}.csv"
        with open(os.path.join(d, name), "w") as fh:
            fh.write(f"# Load: {str(F).replace('.', ',')} N\n# speed = {str(v).replace('.', ',')} m/s\n")
            fh.write("# rate_Hz: 10000\n# operator: J. Doe\ngap (um)\n")
            fh.writelines(f"{val:.4f}".replace(".", ",") + "\n" for val in x)
        recordings.append({"file": name})
    manifest = {"slider": {"mass_kg": 0.002, "width_m": 0.0109, "kl": 0.2, "kr": 0.25},
                "recordings": recordings, "import": {"decimal_comma": True},
                "analysis": {"band_lo_Hz": 5, "band_hi_Hz": 100}, "simulate": {"enabled": False}}
    with open(os.path.join(d, "campaign.json"), "w") as fh:
        json.dump(manifest, fh)
    s = analysed(os.path.join(d, "analysis"), src_dir=d)
    ops = s["operating_points"]
    if len(ops) != len(points):
        fail(f"{len(ops)} operating points, expected {len(points)}")
    for op, (F, v) in zip(ops, points):
        if op["load_N"] != F or op["speed_m_s"] != v:
            fail(f"{op['file']}: load {op['load_N']} N, speed {op['speed_m_s']} m/s from the headers, expected {F}, {v}")
        f0 = C * F / v
        # A clean 10 um tone over 2 s: the peak within a tenth of a 0.5 Hz bin.
        if op["main_peak_Hz"] is None or abs(op["main_peak_Hz"] - f0) > 0.05:
            fail(f"{op['file']}: main peak {op['main_peak_Hz']} Hz, expected {f0} Hz")
    print(f"ok: {len(ops)} CSV recordings with decimal commas and header metadata analysed from campaign.json alone")
    # Issue 16: a band reaching past the Nyquist frequency (5 kHz here) is said, not silently
    # narrowed; a band wholly above it is an error naming the recording.
    manifest["analysis"] = {"band_lo_Hz": 5, "band_hi_Hz": 8000}
    with open(os.path.join(d, "campaign.json"), "w") as fh:
        json.dump(manifest, fh)
    s = analysed(os.path.join(d, "analysis-wide"), src_dir=d)
    said = [w for w in s["warnings"] if w.startswith("analysis.band_hi_Hz = 8000 Hz is above the Nyquist frequency of 5 "
                                                     "recording(s) (run1.csv 5000 Hz, run2.csv 5000 Hz")]
    if len(said) != 1:
        fail(f"band_hi_Hz = 8000 Hz over a 10 kHz rate: {len(said)} warnings, expected 1: {s['warnings']}")
    manifest["analysis"] = {"band_lo_Hz": 6000, "band_hi_Hz": 7000}
    with open(os.path.join(d, "campaign.json"), "w") as fh:
        json.dump(manifest, fh)
    p = subprocess.run([roughvib, "analyze", d, "-o", os.path.join(d, "analysis-above")], capture_output=True, text=True)
    if p.returncode != 2 or "run1.csv): analysis band 6000-7000 Hz lies above this recording's Nyquist frequency 5000 Hz" \
            not in p.stderr:
        fail(f"band 6-7 kHz over a 10 kHz rate: exit {p.returncode}: {p.stderr[:400]}")
    print("ok: a band past the Nyquist frequency is warned about, one above it refused")
elif check == "mixed_units":
    # Issue 26: units come from the records, not from the writer. Two displacement recordings
    # (um, read as m) and an accelerometer's (m/s^2) in one campaign: results.h5's /peaks
    # amplitudes are in each row's unit, given per row, and each record's spectrum in its own.
    import h5py
    import numpy as np
    d = fresh_dir("mixed-units")
    rng = np.random.default_rng(26)
    recordings = []
    for i, (F, v, heading) in enumerate([(0.3, 16.0, "gap (um)"), (0.45, 16.0, "gap (um)"),
                                         (0.6, 16.0, "acc (m/s^2)")]):
        with open(os.path.join(d, f"rec{i}.csv"), "w") as fh:
            fh.write(f"# load_N: {F}\n# speed_m_s: {v}\n# rate_Hz: 10000\n{heading}\n")
            fh.writelines(f"{val:.4f}\n" for val in tone(800 * F / v, rng))
        recordings.append({"file": f"rec{i}.csv"})
    manifest = {"slider": {"mass_kg": 0.002, "width_m": 0.0109, "kl": 0.2, "kr": 0.25},
                "recordings": recordings, "analysis": {"band_lo_Hz": 5, "band_hi_Hz": 100},
                "simulate": {"enabled": False}}
    with open(os.path.join(d, "campaign.json"), "w") as fh:
        json.dump(manifest, fh)
    out = os.path.join(d, "analysis")
    analysed(out, src_dir=d)
    units = {}
    for name in os.listdir(os.path.join(out, "cache")):
        with open(os.path.join(out, "cache", name)) as f:
            entry = json.load(f)
        units[entry["file"]] = entry["unit"]
    if units != {"rec0.csv": "m", "rec1.csv": "m", "rec2.csv": "m/s^2"}:
        fail(f"the records' channel units: {units}")
    with h5py.File(os.path.join(out, "results.h5"), "r") as h:
        text = lambda x: x.decode() if isinstance(x, bytes) else x
        amp = h["peaks/amplitude"]
        if text(amp.attrs["units"]) != "per row: see amplitude_units":
            fail(f"/peaks/amplitude @units {amp.attrs['units']!r} for records of two units")
        rows = [text(u) for u in h["peaks/amplitude_units"][()]]
        files = [text(f) for f in h["records/file"][()]]
        want = [units[files[r]] for r in h["peaks/record"][()]]
        if rows != want or len(set(rows)) != 2:
            fail(f"/peaks/amplitude_units {rows} against the records' units {want}")
        for i, f in enumerate(files):
            got = text(h[f"records/r{i}/spectrum_amplitude"].attrs["units"])
            if got != units[f]:
                fail(f"/records/r{i}/spectrum_amplitude @units {got!r}, the record's unit is {units[f]!r}")
    print(f"ok: {len(rows)} peaks of records in m and m/s^2, each row with its unit")
elif check == "structural":
    # Issue 14: a user's campaign of six CSV recordings whose roughness line follows Eq. (40) for a
    # true xi = 1.68 deg (eps fixed at 0.1; frequencies from `roughvib predict`, the closed form),
    # wandering a little as a bounce does, plus a stationary 600 Hz structural mode three times
    # stronger. The mode must not become the main peak anywhere: it is named structural, the
    # roughness lines are the main peaks and the fitted xi's interval holds the truth.
    import numpy as np
    d = fresh_dir("structural")
    rng = np.random.default_rng(14)
    fs, n, xi_true = 10000.0, 20000, 1.68
    slider = {"mass_kg": 0.002, "width_m": 0.0109, "kl": 0.2, "kr": 0.25}
    points = [(0.3, 16.0), (0.45, 16.0), (0.6, 16.0), (0.45, 12.0), (0.45, 20.0), (0.6, 20.0)]
    recordings, truth = [], []
    for i, (F, v) in enumerate(points):
        pred = predicted(F, v, xi_true)
        f0 = pred["f_m_Hz"]  # Eq. (40), the measured-frequency reading f_m = f_c / 2
        truth.append(f0)
        t = np.arange(n) / fs
        # The bounce's wander about its steady state (stationary: the law holds on average): the
        # frequency low-pass filtered noise, 0.3 Hz rms, correlation time 20 ms (an AR(1) process).
        a = np.exp(-1.0 / (0.02 * fs))
        e = rng.standard_normal(n) * 0.3 * np.sqrt(1 - a * a)
        wander = np.zeros(n)
        for k in range(1, n):
            wander[k] = a * wander[k - 1] + e[k]
        phase = 2 * np.pi * np.cumsum(f0 + wander) / fs
        x = 10 * np.sin(phase) + 30 * np.sin(2 * np.pi * 600.0 * t + i) + 0.3 * rng.standard_normal(n)
        name = f"point{i + 1}.csv"
        write_gap_csv(os.path.join(d, name), F, v, x)
        recordings.append({"file": name})
    manifest = {"slider": slider, "recordings": recordings,
                "analysis": {"band_lo_Hz": 50, "band_hi_Hz": 1000},
                "fit": {"model": "eq40", "free": ["xi_deg"], "fixed": {"eps": 0.1}},
                "simulate": {"enabled": False}}
    with open(os.path.join(d, "campaign.json"), "w") as fh:
        json.dump(manifest, fh)
    out = os.path.join(d, "analysis")
    s = analysed(out, src_dir=d)
    lines = s["structural_lines"]
    if not any(abs(l["frequency_Hz"] - 600.0) < 0.1 and l["recordings"] == len(points) for l in lines):
        fail(f"600 Hz not named structural in every recording: {lines}")
    for op, f0 in zip(s["operating_points"], truth):
        if op["main_peak_Hz"] is None or abs(op["main_peak_Hz"] - f0) > 1.0:
            fail(f"{op['file']}: main peak {op['main_peak_Hz']} Hz, the roughness line is at {f0:.3f} Hz")
    xi = s["fit"]["parameters"]["xi_deg"]
    if not xi["ci95"][0] <= xi_true <= xi["ci95"][1]:
        fail(f"xi = {xi['value']} deg, 95% interval {xi['ci95']} misses the truth {xi_true}")
    if not all(c["follows_law"] for c in s["law_checks"]):
        fail(f"law checks: {s['law_checks']}")
    html = open(os.path.join(out, "report.html")).read()
    if not re.search(r'id="structural"[^<]*600(\.0+)? Hz', html):
        fail("report.html does not name 600 Hz as structural")
    print(f"ok: 600 Hz named structural in {len(points)} recordings; main peaks at the roughness lines; "
          f"xi = {xi['value']:.4f} deg, 95% {xi['ci95'][0]:.4f} .. {xi['ci95'][1]:.4f} holds {xi_true}")

    # Without any roughness line (the mode alone), the campaign says so instead of fitting it.
    d2 = os.path.join(work, "structural-only")
    shutil.rmtree(d2, ignore_errors=True)
    os.makedirs(d2)
    for i, (F, v) in enumerate(points):
        t = np.arange(n) / fs
        x = 30 * np.sin(2 * np.pi * 600.0 * t + i) + 0.3 * rng.standard_normal(n)
        x += 5 * np.sin(2 * np.pi * 900.0 * t)  # a second mode
        write_gap_csv(os.path.join(d2, f"point{i + 1}.csv"), F, v, x)
    with open(os.path.join(d2, "campaign.json"), "w") as fh:
        json.dump(manifest, fh)
    s2 = analysed(os.path.join(d2, "analysis"), src_dir=d2)
    if s2["fit"] is not None:
        fail(f"a campaign of structural modes only was fitted: {s2['fit']['parameters']['xi_deg']}")
    if not any("no roughness-induced peak" in w or "no line follows the roughness law" in w for w in s2["warnings"]):
        fail(f"structural-only campaign: no warning says why: {s2['warnings']}")
    print("ok: a campaign of structural modes only is not fitted, and says why")
elif check in ("mains", "mains60"):
    # Issue 27: a lab's accelerometer campaign (as /work/lab/make_lab_campaign.py writes it): a
    # roughness line following Eq. (40) with a 0.3% wander, mains hum at the odd harmonics of the
    # grid frequency stronger than it, a Q = 50 mode at 330 Hz rung by noise.
    import csv
    import numpy as np
    from scipy.signal import iirpeak, lfilter
    base = 50.0 if check == "mains" else 60.0
    hum = [(base * k, A) for k, A in ((1, 2.0), (3, 1.2), (5, 1.0), (7, 0.6))]
    d = fresh_dir(check)
    rng = np.random.default_rng(27 if base == 50 else 28)
    fs, T = 5000.0, 4.0
    t = np.arange(int(fs * T)) / fs
    m, kl, kr, eps, xi = 2e-3, 0.2, 0.25, 0.1, np.radians(2.0)
    K_lr = (1 + kl**2 + 12 * kr**2) / (1 + kl**2)  # Eq. (23)
    K_eps = (1 - eps) / (1 + eps)                   # Eq. (5)
    points = [(F, 16.0) for F in (0.3, 0.4, 0.45, 0.55, 0.65)] + [(0.45, v) for v in (10.0, 12.0, 14.0)]
    recordings, truth = [], []
    for i, (F, v) in enumerate(points):
        f0 = K_lr * F * K_eps / (4 * m * v * np.tan(xi))  # Eq. (40), f_m = f_c / 2
        truth.append(f0)
        wander = 1 + 0.003 * np.sin(2 * np.pi * 0.3 * t + i)
        a = 0.5 * np.sin(2 * np.pi * np.cumsum(f0 * wander) / fs)
        for h, A in hum:
            a += A * np.sin(2 * np.pi * h * t + rng.uniform(0, 6.28))
        b, aa = iirpeak(330.0, 50.0, fs)
        a += 20 * lfilter(b, aa, rng.normal(0, 0.2, t.size)) + rng.normal(0, 0.05, t.size)
        name = f"run-{i + 1:02d}.csv"
        with open(os.path.join(d, name), "w") as fh:
            fh.write(f"# load_N: {F}\n# speed_m_s: {v}\ntime [s],accel [m/s^2]\n")
            fh.writelines(f"{t[k]:.6f},{a[k]:.6g}\n" for k in range(t.size))
        recordings.append({"file": name})
    # A spindle at 3000 rpm (50 Hz) or 3600 rpm (60 Hz): every mains line is also an order there.
    recordings[0]["spindle_rpm"] = 60.0 * base
    manifest = {"slider": {"mass_kg": m, "kl": kl, "kr": kr, "width_m": 0.002},
                "recordings": recordings, "analysis": {"band_lo_Hz": 20, "band_hi_Hz": 1000},
                "fit": {"model": "eq40", "free": ["xi_deg"], "fixed": {"eps": eps}},
                "simulate": {"enabled": False}}
    with open(os.path.join(d, "campaign.json"), "w") as fh:
        json.dump(manifest, fh)
    out = os.path.join(d, "analysis")
    s = analysed(out, src_dir=d)
    mains = s.get("mains")
    want = [h for h, _ in hum]
    if not mains or mains["base_Hz"] != base or mains["harmonics_Hz"] != want:
        fail(f"mains family: {mains}, expected {base} Hz with {want}")
    if mains["records"] != len(points) or mains["of_records"] != len(points):
        fail(f"mains family in {mains['records']}/{mains['of_records']} records, expected {len(points)}")
    family = [w for w in s["warnings"] if re.match(r"mains \d+ Hz family", w)]
    text = (f"mains {base:g} Hz family: " + ", ".join(f"{h:g}" for h in want) +
            f" Hz in {len(points)}/{len(points)} records, excluded")
    if len(family) != 1 or not family[0].startswith(text):
        fail(f"expected one warning starting {text!r}; got {family}")
    if any("structural" in w and any(f"{h:g} Hz" in w for h in want) for w in s["warnings"]):
        fail(f"a mains line is still called structural: {s['warnings']}")
    coincide = [w for w in s["warnings"] if w.startswith("mains lines coincide with spindle orders")]
    if len(coincide) != 1 or "run-01.csv" not in coincide[0]:
        fail(f"the spindle orders on mains lines in run-01.csv are not said once: {s['warnings']}")
    # Main peaks at the roughness line: the 0.3% wander averages out over 4 s (1.2 cycles of the
    # 0.3 Hz wander leave < 0.1% bias); 0.5% of f0 allows that and the line's width.
    for op, f0 in zip(s["operating_points"], truth):
        if op["main_peak_Hz"] is None or abs(op["main_peak_Hz"] - f0) > 0.005 * f0:
            fail(f"{op['file']}: main peak {op['main_peak_Hz']} Hz, the roughness line is at {f0:.3f} Hz")
    rows = list(csv.DictReader(open(os.path.join(out, "peaks.csv"))))
    labelled = 0
    for r in rows:
        f = float(r["frequency_Hz"])
        on_mains = any(abs(f - h) <= 0.002 * h for h in want)  # lines.h kMainsTolerance
        if on_mains and r["label"] != "mains":
            fail(f"peaks.csv: {f} Hz is labelled {r['label']!r}, not mains")
        if r["label"] == "mains":
            labelled += 1
            if r["main"] not in ("0", "false", "False"):
                fail(f"peaks.csv: a mains line {f} Hz is a main peak")
    if labelled < len(points) * len(want) // 2:
        fail(f"only {labelled} peaks labelled mains in peaks.csv")
    html = open(os.path.join(out, "report.html")).read()
    if not re.search(r'id="mains"[^<]*' + f"{base:g}" + r' Hz family', html):
        fail("report.html does not list the mains family")
    print(f"ok: mains {base:g} Hz family {want} in {len(points)}/{len(points)} records, one warning; "
          f"{labelled} peaks labelled mains; main peaks at the roughness lines")
elif check == "short_record":
    # Issue 27: a 0.2 s record (5 Hz bins) beside two 2 s ones, band 20..1000 Hz: at least
    # kMinCyclesOfLowest = 20 periods of 20 Hz need 1 s (checks.h).
    import numpy as np
    d = fresh_dir("short-record")
    rng = np.random.default_rng(271)
    recordings = []
    for i, (F, n) in enumerate(((0.3, 20000), (0.45, 2000), (0.6, 20000))):
        write_gap_csv(os.path.join(d, f"p{i + 1}.csv"), F, 16.0, tone(80.0 + 40 * i, rng, n=n))
        recordings.append({"file": f"p{i + 1}.csv"})
    manifest = {"slider": {"mass_kg": 0.002, "width_m": 0.0109, "kl": 0.2, "kr": 0.25},
                "recordings": recordings, "analysis": {"band_lo_Hz": 20, "band_hi_Hz": 1000},
                "fit": {"model": "eq40", "free": ["xi_deg"], "fixed": {"eps": 0.1}},
                "simulate": {"enabled": False}}
    with open(os.path.join(d, "campaign.json"), "w") as fh:
        json.dump(manifest, fh)
    s = analysed(os.path.join(d, "analysis"), src_dir=d)
    short = [w for w in s["warnings"] if "too short for the band" in w]
    if len(short) != 1:
        fail(f"expected one warning about the 0.2 s record; got {s['warnings']}")
    for part in ("1 record(s) too short for the band (p2.csv 0.2 s)", "0.2 s gives 5 Hz bins",
                 "record at least 1 s (for 1 Hz bins), or raise analysis.band_lo_Hz to 100 Hz"):
        if part not in short[0]:
            fail(f"the short-record warning lacks {part!r}: {short[0]}")
    print("ok: the 0.2 s record is warned of with its resolution and the length it needs")
elif check == "unit_mistake":
    # Issue 27: `# load_N: 450` written for 450 mN on a 2 g slider. At 450 N, eps fixed at 0.1,
    # Eq. (40) is >= 4.9 kHz even at xi = 45 deg, while the lines are near 120 Hz (41x below).
    import numpy as np
    d = fresh_dir("unit-mistake")
    rng = np.random.default_rng(272)
    recordings = []
    for i, (F_mN, v) in enumerate(((300, 16.0), (450, 16.0), (600, 16.0), (450, 12.0))):
        f0 = 4267.0 * F_mN * 1e-3 / v  # Eq. (40) at xi ~ 2 deg for this slider (about 120 Hz)
        write_gap_csv(os.path.join(d, f"p{i + 1}.csv"), F_mN, v, tone(f0, rng))
        recordings.append({"file": f"p{i + 1}.csv"})
    manifest = {"slider": {"mass_kg": 0.002, "width_m": 0.0109, "kl": 0.2, "kr": 0.25},
                "recordings": recordings, "analysis": {"band_lo_Hz": 20, "band_hi_Hz": 1000},
                "fit": {"model": "eq40", "free": ["xi_deg"], "fixed": {"eps": 0.1}},
                "simulate": {"enabled": False}}
    with open(os.path.join(d, "campaign.json"), "w") as fh:
        json.dump(manifest, fh)
    s = analysed(os.path.join(d, "analysis"), src_dir=d)
    if s["fit"] is not None:
        fail(f"a load 1000x too large was fitted: {s['fit']['parameters']['xi_deg']}")
    msg = s["fit_message"]
    for part in ("Eq. (40) cannot reach the measured lines", "p1.csv: load_N = 300 N from the file's metadata",
                 "on a 2 g slider: did you mean 300 mN? write `# load: 300 mN`"):
        if part not in msg:
            fail(f"the fit message lacks {part!r}: {msg}")
    if msg not in s["warnings"]:
        fail("the implausible inputs are not among the warnings")
    print("ok: 450 N for 450 mN is not fitted; the message names the load and the fix")
else:
    fail("unknown check " + check)
