#!/usr/bin/env python3
"""Do two roughvib builds give the same answers? Run with /usr/bin/python3 from the repository root.

usage: bench/same_outputs.py --old OLD_ROUGHVIB [--new build/bin/roughvib] [--suite campaign|all]
       bench/same_outputs.py --old-rev GIT_REV ...   (builds that revision's `roughvib` in /tmp first)

A refactoring must not change results. This runs both binaries on the same inputs and compares
what they write, apart from provenance and timings:

  campaign   `analyze examples/campaign-sp400 --no-cache`: summary.json (every key but
             `provenance`, `timings` and the fits' `solver.time_s`), series.csv and peaks.csv
             byte for byte, results.h5's datasets (h5py; attributes but provenance and timings),
             report.html byte for byte but its provenance line and its table of timings.
  all        campaign, plus `analyze examples/campaign-sp400-rough --no-cache` (rough ensembles;
             its recordings are outside its folder: both binaries read a copy of its manifest
             without "allow_outside", the new one with --allow-outside),
             `analyze examples/campaign-lab --no-cache` (a lab's MAT and CSV recordings),
             the campaign analysed twice with its cache (the second run reads every entry back),
             `simulate --json` on every shipped scene (short runs), `peaks --json` and
             `info --json` on the shipped records and on ../shared/data/real/ (where present),
             `info --json` on every peer file of ../shared/data/peers/ and the damaged files of
             ../shared/data/repro/ (errors compared), `import` of one file per format and of
             every CSV and TDMS file (the streamed formats; and one of each with reading and
             metadata flags), the records compared with h5py, `synth` (campaign.json and its records),
             `predict`, `reproduce`, `fit` on the shipped fit specs, `ensemble` (2 realisations),
             `convergence` on two sawtooth scenes and a rough one (short runs).

Text is compared with equation citations in one style (the old style `Eq. 40` read as `Eq. (40)`):
messages now cite equations as `Eq. (N)` only, a change of spelling, not of content.

--changed-on-purpose COMMAND lists a command whose output the change alters deliberately (reported
apart, not counted as a failure). Both runs are timed; the figure printed is new / old wall time for each command (the machine is
shared, so treat ratios within ~20% as noise). Exit status 1 when any output differs.
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

ap = argparse.ArgumentParser()
ap.add_argument("--old", help="the reference roughvib binary")
ap.add_argument("--old-rev", help="build this git revision's roughvib (Release, no tests) as the reference")
ap.add_argument("--new", default="build/bin/roughvib")
ap.add_argument("--suite", choices=["campaign", "all"], default="campaign")
ap.add_argument("--workdir", default=None)
ap.add_argument("--changed-on-purpose", action="append", default=[], metavar="COMMAND",
                help="differences in commands starting with COMMAND (e.g. 'peaks') are reported, not failed: "
                     "a change the refactoring makes on purpose")
a = ap.parse_args()
root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
work = a.workdir or tempfile.mkdtemp(prefix="roughvib-same-")
os.makedirs(work, exist_ok=True)

if a.old_rev:
    src = os.path.join(work, "old-src")
    if not os.path.isdir(src):
        subprocess.run(["git", "-C", root, "worktree", "add", "--detach", src, a.old_rev], check=True)
    bld = os.path.join(work, "old-build")
    subprocess.run(["cmake", "-S", src, "-B", bld, "-DCMAKE_BUILD_TYPE=Release", "-DROUGHVIB_BUILD_TESTS=OFF",
                    "-DROUGHVIB_BUILD_BENCH=OFF"], check=True, stdout=subprocess.DEVNULL)
    subprocess.run(["cmake", "--build", bld, "-j2", "--target", "roughvib"], check=True, stdout=subprocess.DEVNULL)
    a.old = os.path.join(bld, "bin", "roughvib")
if not a.old:
    ap.error("give --old BINARY or --old-rev REV")
old, new = os.path.abspath(a.old), os.path.abspath(a.new)

# Keys that are timings or provenance by name, wherever they stand.
TIMING_KEYS = {"provenance", "timings", "time_s", "wall_s", "run_wall_s", "peaks_wall_s", "cpu_s", "seconds",
               "impacts_per_s"}
differences = []
timings = []


CITATION = re.compile(r"\b(Eqs?\.) (\d+(?:(?:\s*[-,]\s*|\s+and\s+)\d+)*)(?![\d(])")


def cite(text):
    """One citation style, old style to new: 'Eq. 40' -> 'Eq. (40)', 'Eqs. 21-28' -> 'Eqs. (21)-(28)'."""
    return CITATION.sub(lambda m: m.group(1) + " " + re.sub(r"\d+", r"(\g<0>)", m.group(2)), text)


def strip(x):
    if isinstance(x, str):
        return cite(x)
    if isinstance(x, dict):
        return {k: strip(v) for k, v in x.items() if k not in TIMING_KEYS}
    if isinstance(x, list):
        return [strip(v) for v in x]
    return x


def diff(x, y, path, out):
    if type(x) != type(y):
        out.append(f"{path}: {json.dumps(x)[:80]} != {json.dumps(y)[:80]}")
    elif isinstance(x, dict):
        for k in sorted(set(x) | set(y)):
            if k not in x or k not in y:
                out.append(f"{path}.{k}: only in {'old' if k in x else 'new'}")
            else:
                diff(x[k], y[k], f"{path}.{k}", out)
    elif isinstance(x, list):
        if len(x) != len(y):
            out.append(f"{path}: {len(x)} items != {len(y)}")
        for i, (u, v) in enumerate(zip(x, y)):
            diff(u, v, f"{path}[{i}]", out)
    elif x != y:
        out.append(f"{path}: {x!r} != {y!r}")


def run(exe, args, cwd):
    t0 = time.perf_counter()
    p = subprocess.run([exe] + args, cwd=cwd, capture_output=True, text=True)
    return p, time.perf_counter() - t0


def compare_command(name, args, json_out=True):
    p_old, t_old = run(old, args, root)
    p_new, t_new = run(new, args, root)
    timings.append((name, t_old, t_new))
    d = []
    if p_old.returncode != p_new.returncode:
        d.append(f"exit status {p_old.returncode} != {p_new.returncode} ({p_new.stderr.strip()[:200]})")
    if json_out and p_old.returncode == 0 and p_new.returncode == 0:
        diff(strip(json.loads(p_old.stdout)), strip(json.loads(p_new.stdout)), "", d)
    elif not json_out and cite(p_old.stdout) != cite(p_new.stdout):
        d.append("stdout differs")
    if p_old.returncode != 0 and cite(p_old.stderr) != cite(p_new.stderr):
        d.append(f"error message: {p_old.stderr.strip()[:160]!r} != {p_new.stderr.strip()[:160]!r}")
    differences.extend(f"{name}: {x}" for x in d)
    print(f"{'same' if not d else 'DIFFERS'}  {name}  ({t_old:.2f} s -> {t_new:.2f} s)", flush=True)
    return p_old.returncode


def compare_h5(f_old, f_new, name):
    try:
        import h5py
        import numpy as np
    except ImportError:
        print(f"skip    {name} (no h5py: run with /usr/bin/python3)")
        return
    d = []
    with h5py.File(f_old, "r") as A, h5py.File(f_new, "r") as B:
        names = ["/"]
        A.visit(names.append)
        names_b = ["/"]
        B.visit(names_b.append)
        if sorted(names) != sorted(names_b):
            d.append(f"objects differ: {sorted(set(names) ^ set(names_b))[:6]}")
        for n in names:
            if n not in B:
                continue
            oa, ob = A[n], B[n]
            for k in oa.attrs:
                if k in TIMING_KEYS or "provenance" in k or "timing" in k:
                    continue
                va, vb = oa.attrs[k], ob.attrs.get(k)
                if vb is None:
                    d.append(f"{n}@{k}: only in old")
                    continue
                if isinstance(va, (bytes, str)) and isinstance(vb, (bytes, str)):
                    ta = va.decode() if isinstance(va, bytes) else va
                    tb = vb.decode() if isinstance(vb, bytes) else vb
                    try:  # JSON attributes (reports, summaries): compared without their timings
                        ja, jb = json.loads(ta), json.loads(tb)
                    except ValueError:
                        if cite(ta) != cite(tb):
                            d.append(f"{n}@{k} differs")
                        continue
                    sub = []
                    diff(strip(ja), strip(jb), f"{n}@{k}", sub)
                    d.extend(sub)
                elif not np.array_equal(np.asarray(va), np.asarray(vb)):
                    d.append(f"{n}@{k} differs")
            if isinstance(oa, h5py.Dataset) and "timing" not in n:
                va, vb = oa[()], ob[()]
                if isinstance(va, bytes) and isinstance(vb, bytes):
                    va, vb = cite(va.decode()), cite(vb.decode())
                numeric = getattr(va, "dtype", None) is not None and va.dtype.kind == "f"
                if oa.shape != ob.shape or not np.array_equal(va, vb, equal_nan=numeric):
                    d.append(f"{n}: data differs")
    differences.extend(f"{name}: {x}" for x in d)
    print(f"{'same' if not d else 'DIFFERS'}  {name}")


def page(path):
    """report.html without what is provenance or timing: the version, git hash and date after
    the tool's name, and the table of stage timings."""
    with open(path) as f:
        text = f.read()
    text = re.sub(r"(&middot; roughvib) \S+ \([^)]*\), \S+</p>", r"\1 (provenance)</p>", text, count=1)
    text = re.sub(r'<table id="timings">.*?</table>', '<table id="timings">(timings)</table>', text,
                  count=1, flags=re.S)
    return cite(text)


def compare_campaign(campaign, cached=False):
    name = os.path.basename(campaign) + (" (cache written, then read)" if cached else "")
    # A manifest with "allow_outside" (recordings outside its folder, issue 34) is refused by a
    # binary older than the key: both read a copy without it beside it (same folder, so the same
    # relative paths), the new one with --allow-outside, which says the same.
    target, extra = {"old": campaign, "new": campaign}, {"old": [], "new": []}
    with open(os.path.join(root, campaign, "campaign.json")) as f:
        manifest = json.load(f)
    copy = None
    if manifest.pop("allow_outside", False):
        copy = os.path.join(campaign, "campaign.same-outputs.json")
        with open(os.path.join(root, copy), "w") as f:
            json.dump(manifest, f, indent=2)
        target = {"old": copy, "new": copy}
        extra["new"] = ["--allow-outside"]
    try:
        compare_campaign_outputs(campaign, name, cached, target, extra)
    finally:
        if copy:
            os.remove(os.path.join(root, copy))


def compare_campaign_outputs(campaign, name, cached, target, extra):
    outs = {}
    for tag, exe in (("old", old), ("new", new)):
        o = os.path.join(work, f"{os.path.basename(campaign)}{'-cached' if cached else ''}-{tag}")
        shutil.rmtree(o, ignore_errors=True)
        args = ["analyze", target[tag]] + extra[tag]
        if cached:  # the first run fills o/cache, the second reads every entry back
            p, t = run(exe, args + ["-o", o], root)
            if p.returncode == 0:
                p, t = run(exe, args + ["-o", o], root)
        else:
            p, t = run(exe, args + ["--no-cache", "-o", o], root)
        if p.returncode != 0:
            differences.append(f"{name}: {tag} failed: {p.stderr.strip()[:300]}")
            print(f"FAILED  analyze {name} ({tag})")
            return
        outs[tag] = (o, t)
    timings.append((f"analyze {name}", outs["old"][1], outs["new"][1]))
    (o_old, t_old), (o_new, t_new) = outs["old"], outs["new"]
    d = []
    with open(os.path.join(o_old, "summary.json")) as f:
        s_old = json.load(f)
    with open(os.path.join(o_new, "summary.json")) as f:
        s_new = json.load(f)
    diff(strip(s_old), strip(s_new), "summary.json", d)
    if cached:  # every record and prediction came from the cache both times
        for tag, s in (("old", s_old), ("new", s_new)):
            if s.get("cache", {}).get("analysed", 1) != 0:
                d.append(f"{tag}: the second run analysed {s['cache']['analysed']} record(s) again")
    for csv in ("series.csv", "peaks.csv"):
        with open(os.path.join(o_old, csv), "rb") as f1, open(os.path.join(o_new, csv), "rb") as f2:
            if cite(f1.read().decode()) != cite(f2.read().decode()):
                d.append(f"{csv} differs")
    if page(os.path.join(o_old, "report.html")) != page(os.path.join(o_new, "report.html")):
        d.append("report.html differs")
    differences.extend(f"analyze {name}: {x}" for x in d)
    print(f"{'same' if not d else 'DIFFERS'}  analyze {name}: summary.json, series.csv, peaks.csv, "
          f"report.html ({t_old:.2f} s -> {t_new:.2f} s)", flush=True)
    compare_h5(os.path.join(o_old, "results.h5"), os.path.join(o_new, "results.h5"), f"analyze {name}/results.h5")


def compare_import(path, extra=()):
    """`import FILE -o REC.h5` with both binaries: exit status, message, and the records (h5py)."""
    name = " ".join(["import", path] + list(extra))
    files = {}
    for tag, exe in (("old", old), ("new", new)):
        o = os.path.join(work, "import-" + re.sub(r"[^A-Za-z0-9]+", "_", " ".join([path] + list(extra)))
                         + f"-{tag}.h5")
        if os.path.exists(o):
            os.remove(o)
        p, t = run(exe, ["import", path, "-o", o] + list(extra), root)
        files[tag] = (o, p)
    (fo, po), (fn, pn) = files["old"], files["new"]
    if po.returncode != pn.returncode or (po.returncode != 0 and cite(po.stderr) != cite(pn.stderr)):
        differences.append(f"{name}: exit {po.returncode} != {pn.returncode} or message differs "
                           f"({po.stderr.strip()[:120]!r} / {pn.stderr.strip()[:120]!r})")
        print(f"DIFFERS  {name}")
        return
    if po.returncode != 0:
        print(f"same  {name} (both refuse it)")
        return
    compare_h5(fo, fn, name + " (record)")


def compare_synth():
    outs = {}
    for tag, exe in (("old", old), ("new", new)):
        # the same relative -o in a folder of each's: the command is written into campaign.json
        cwd = os.path.join(work, f"synth-{tag}")
        shutil.rmtree(cwd, ignore_errors=True)
        os.makedirs(cwd)
        p, _ = run(exe, ["synth", "-o", "campaign", "--duration-s", "0.5", "--run-up-duration-s", "0.5"], cwd)
        outs[tag] = (os.path.join(cwd, "campaign"), p)
    (oo, po), (on, pn) = outs["old"], outs["new"]
    if po.returncode != pn.returncode or po.returncode != 0:
        differences.append(f"synth: exit {po.returncode} != {pn.returncode} ({pn.stderr.strip()[:200]})")
        print("DIFFERS  synth")
        return
    d = []
    with open(os.path.join(oo, "campaign.json")) as f1, open(os.path.join(on, "campaign.json")) as f2:
        diff(strip(json.load(f1)), strip(json.load(f2)), "campaign.json", d)
    names_o, names_n = sorted(os.listdir(oo)), sorted(os.listdir(on))
    if names_o != names_n:
        d.append(f"files differ: {sorted(set(names_o) ^ set(names_n))}")
    differences.extend(f"synth: {x}" for x in d)
    print(f"{'same' if not d else 'DIFFERS'}  synth: campaign.json, file names")
    for f in names_o:
        if f.endswith(".h5") and f in names_n:
            compare_h5(os.path.join(oo, f), os.path.join(on, f), f"synth {f}")


print(f"old: {old}\nnew: {new}\nwork: {work}")
compare_campaign("examples/campaign-sp400")
if a.suite == "all":
    compare_campaign("examples/campaign-sp400", cached=True)
    compare_campaign("examples/campaign-sp400-rough")
    compare_campaign("examples/campaign-lab")
    compare_synth()
    scenes = sorted(f for f in os.listdir(os.path.join(root, "examples/scenes")) if f.endswith(".json"))
    for s in scenes:
        path = f"examples/scenes/{s}"
        short = ["--set", "duration_s=0.002"] if "rough" in s else ["--set", "duration_s=0.02"]
        compare_command(f"simulate {s}", ["simulate", path, "--json"] + short)
    compare_command("simulate slider-sawtooth rk4+tolerance",
                    ["simulate", "examples/scenes/slider-sawtooth-corrected.json", "--json", "--set", "duration_s=0.005",
                     "--set", "numerics.flight=rk4", "--set", "numerics.events=tolerance"])
    compare_command("simulate rough tolerance",
                    ["simulate", "examples/scenes/rough-fig11-corrected.json", "--json", "--set", "duration_s=0.001",
                     "--set", "numerics.events=tolerance"])
    compare_command("ensemble rough-fig11 (2 x (1 + 1))",
                    ["ensemble", "examples/scenes/rough-fig11-corrected.json", "--json", "--realisations", "2",
                     "--wear-cycles", "1", "--set", "duration_s=0.002"])
    for s in ("ball-sawtooth-corrected.json", "slider-sawtooth-corrected.json"):
        compare_command(f"convergence {s}", ["convergence", f"examples/scenes/{s}", "--json", "--repeats", "1",
                                             "--phases", "3", "--set", "duration_s=0.002"])
    compare_command("convergence rough-fig11 (1 realisation)",
                    ["convergence", "examples/scenes/rough-fig11-corrected.json", "--json", "--phases", "1",
                     "--set", "duration_s=0.001"])
    compare_command("predict paper-table1", ["predict", "--preset", "paper-table1", "--json"])
    compare_command("reproduce", ["reproduce", "--json"])
    for f in sorted(os.listdir(os.path.join(root, "fits"))):
        if f.endswith(".json"):
            compare_command(f"fit {f}", ["fit", f"fits/{f}", "--json"])
    recs = [f"examples/campaign-sp400/{f}" for f in sorted(os.listdir(os.path.join(root, "examples/campaign-sp400")))
            if f.endswith(".h5")]
    real = os.path.join(root, "..", "shared", "data", "real")
    if os.path.isdir(real):
        for dp, _, fs in os.walk(real):
            for f in sorted(fs):
                if not f.endswith((".md", ".txt", ".py", ".json")):
                    recs.append(os.path.relpath(os.path.join(dp, f), root))
    else:
        print(f"skip    real recordings ({real} absent)")
    readable = []  # files the old build reads: one per format is imported below
    for r in recs:
        if compare_command(f"info {r}", ["info", r, "--json"]) == 0:
            readable.append(r)
        compare_command(f"peaks {r}", ["peaks", r, "--json", "--band", "20:2000"])
    shared = os.path.join(root, "..", "shared", "data")
    others = []  # peer files and damaged files: what every reader makes of them, errors included
    for sub in ("peers", "repro"):
        top = os.path.join(shared, sub)
        if not os.path.isdir(top):
            print(f"skip    {sub} files ({top} absent)")
            continue
        for dp, _, fs in sorted(os.walk(top)):
            if "siconos-lcp" in dp:
                continue
            for f in sorted(fs):
                if not f.endswith((".md", ".txt", ".py", ".json", "_index")):
                    others.append(os.path.relpath(os.path.join(dp, f), root))
    for r in others:
        if compare_command(f"info {r}", ["info", r, "--json"]) == 0:
            readable.append(r)
    by_format = {}
    for r in readable:
        by_format.setdefault(os.path.splitext(r)[1].lower(), r)
    for ext, r in sorted(by_format.items()):
        compare_import(r)
    # The formats whose sources stream (CSV, TDMS) are written piece by piece: every readable file
    # of them, and the reading and metadata flags on that path (errors compared too).
    streamed = [r for r in readable if os.path.splitext(r)[1].lower() in (".csv", ".tsv", ".txt", ".tdms")]
    for d in ("tests/io/data", "tests/cli/data"):  # the CLI tests' tables, damaged ones included
        streamed += [f"{d}/{f}" for f in sorted(os.listdir(os.path.join(root, d))) if f.endswith(".csv")]
    for r in streamed:
        if r not in by_format.values():
            compare_import(r)
    for ext in (".csv", ".tdms"):
        first = next((r for r in streamed if r.lower().endswith(ext)), None)
        if first:
            for extra in (["--rate-Hz", "1000"], ["--resample"], ["--units", "um"],
                          ["--set", "gauge_range_m=1e-9"], ["--load-N", "0.5", "--override"]):
                compare_import(first, extra)

print("\ncommand: old wall [s], new wall [s], new / old")
for n, t1, t2 in timings:
    print(f"  {n}: {t1:.2f}, {t2:.2f}, {t2 / t1 if t1 > 0 else float('nan'):.2f}")
intended = [d for d in differences if any(d.startswith(c) for c in a.changed_on_purpose)]
differences = [d for d in differences if d not in intended]
if intended:
    commands = sorted({d.split(":")[0] for d in intended})
    print(f"\n{len(intended)} difference(s) in {len(commands)} command(s) changed on purpose "
          f"({', '.join(a.changed_on_purpose)}), e.g.:")
    for d in intended[:10]:
        print("  " + d)
if differences:
    print(f"\n{len(differences)} difference(s):")
    for d in differences[:200]:
        print("  " + d)
    sys.exit(1)
print("\nno other differences (provenance and timings aside)" if intended else
      "\nno differences (provenance and timings aside)")
