#!/usr/bin/env python3
"""Campaign analysis benchmark (issue 8). Run with /usr/bin/python3 from the repository root.

usage: bench/campaign_bench.py [--roughvib build/bin/roughvib] [--big N] [--workdir /tmp/...]

1. The shipped campaign (examples/campaign-sp400): `roughvib analyze --no-cache` wall time and the
   time per stage (summary.json "timings"), beside a peer measured in the same run: `roughvib
   peaks` over the same recordings (spectra and peaks only, one process, serial), so the figure
   is also a ratio. Then a cached re-run.
2. A big campaign: N one-minute recordings at 100 kHz (default N = 200). `roughvib synth` makes
   11 distinct one-minute recordings; the manifest lists N entries that are hard links to them
   under distinct names (each entry is a separate cache key, so every one is imported and
   analysed: the work is the real N-record work, only the disk use is 11 records'). Peak RSS of
   the analysis (getrusage of the child) is reported for N/10 and N entries: bounded memory
   means it does not grow with N (per record, the analysis holds one record per worker thread).
3. Rough-surface ensembles (examples/campaign-sp400-rough, `simulate.rough`): error against run
   time of one point's prediction for R = 2 .. 32 realisations (the spread of 10 independent
   ensembles beside the bootstrap sigma they report), then the campaign's rough stage.
"""
import argparse
import json
import os
import resource
import shutil
import subprocess
import sys
import time

ap = argparse.ArgumentParser()
ap.add_argument("--roughvib", default="build/bin/roughvib")
ap.add_argument("--big", type=int, default=200)
ap.add_argument("--workdir", default="/tmp/roughvib-campaign-bench")
ap.add_argument("--skip-big", action="store_true")
ap.add_argument("--rough-only", action="store_true", help="only part 3 (rough-surface ensembles)")
a = ap.parse_args()
rv = os.path.abspath(a.roughvib)
os.makedirs(a.workdir, exist_ok=True)


def timed(args):
    t0 = time.perf_counter()
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    p = subprocess.run(args, capture_output=True, text=True)
    dt = time.perf_counter() - t0
    if p.returncode != 0:
        sys.exit(f"{args} failed: {p.stderr}")
    # ru_maxrss of children is the maximum over all children so far: run each measured command
    # in its own python subprocess when RSS matters (see rss()).
    return dt, p.stdout


def rss(args):
    """Peak RSS [MiB] of one command, measured in a fresh wrapper process."""
    code = ("import resource,subprocess,sys;p=subprocess.run(sys.argv[1:],stdout=subprocess.DEVNULL);"
            "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss, p.returncode)")
    t0 = time.perf_counter()
    out = subprocess.run([sys.executable, "-c", code] + args, capture_output=True, text=True).stdout.split()
    dt = time.perf_counter() - t0
    if out[1] != "0":
        sys.exit(f"{args} failed")
    return int(out[0]) / 1024.0, dt




def rough_study():
    """Error against run time of the rough-surface prediction at one operating point (the scene's
    F = 0.45 N, v_s = 16 m/s; the campaign's smoothing): K independent ensembles (seeds 1..K) of R
    realisations each; their spread is the prediction's actual standard error, set beside the
    bootstrap sigma each ensemble reports and the wall time of one ensemble. Then the campaign's
    rough stage as `analyze` runs it (records and sawtooth runs from the cache)."""
    src = "examples/campaign-sp400-rough"
    m = json.load(open(os.path.join(src, "campaign.json")))
    ro = m["simulate"]["rough"]
    scene = os.path.join(src, ro["scene"])
    band = [str(m["analysis"]["band_lo_Hz"]), str(m["analysis"]["band_hi_Hz"])]
    K = 10
    print(f"rough-surface prediction at F = 0.45 N, v_s = 16 m/s ({scene}, smooth {ro['smooth_Hz']} Hz): "
          f"{K} independent ensembles per row")
    print(f"  {'R':>3s} {'wall per ensemble [s]':>22s} {'mean f [Hz]':>12s} {'actual sigma [Hz]':>18s} "
          f"{'bootstrap sigma [Hz]':>21s}")
    for R in [2, 4, 8, 16, 32]:
        f, sg, wall = [], [], 0.0
        for seed in range(1, K + 1):
            dt, js = timed([rv, "ensemble", scene, "--set", f"seed={seed}", "--realisations", str(R),
                            "--wear-cycles", "0", "--band-lo-Hz", band[0], "--band-hi-Hz", band[1],
                            "--smooth-Hz", str(ro["smooth_Hz"]), "--json"])
            j = json.loads(js)["initial"]
            f.append(j["xdot_peak_Hz"])
            sg.append(j["xdot_peak_sigma_Hz"])
            wall += dt
        mean = sum(f) / K
        sd = (sum((x - mean) ** 2 for x in f) / (K - 1)) ** 0.5
        print(f"  {R:3d} {wall / K:22.2f} {mean:12.1f} {sd:18.1f} {sum(sg) / K:21.1f}")
    for r in m["recordings"]:
        r["file"] = os.path.abspath(os.path.join(src, r["file"]))
    ro["scene"] = os.path.abspath(scene)
    d = os.path.join(a.workdir, "rough")
    os.makedirs(d, exist_ok=True)
    json.dump(m, open(os.path.join(d, "campaign.json"), "w"), indent=1)
    out = os.path.join(d, "analysis")
    timed([rv, "analyze", d, "-o", out, "--json"])  # fills the record and sawtooth caches
    for f in os.listdir(os.path.join(out, "cache")):
        if f.startswith("rough-"):
            os.remove(os.path.join(out, "cache", f))
    dt, js = timed([rv, "analyze", d, "-o", out, "--json"])
    s = json.loads(js)
    stage = next(t["seconds"] for t in s["timings"] if t["stage"].startswith("rough-surface"))
    print(f"campaign-sp400-rough: rough stage {stage:.2f} s for {len(s['operating_points'])} points x "
          f"{ro['realisations']} realisations ({s['rough_ensemble']['impacts']} impacts); analyze {dt:.2f} s wall")


if a.rough_only:
    rough_study()
    sys.exit(0)

camp = "examples/campaign-sp400"
out = os.path.join(a.workdir, "shipped")
shutil.rmtree(out, ignore_errors=True)  # a fresh run that fills the cache
dt, js = timed([rv, "analyze", camp, "-o", out, "--json"])
s = json.loads(js)
print(f"shipped campaign ({len(s['operating_points'])} recordings): analyze {dt:.2f} s wall (limit 30 s)")
for st in s["timings"]:
    print(f"  {st['stage']:<70s} {st['seconds']:8.3f} s")
files = [os.path.join(camp, r["file"]) for r in s["records"]]
pdt, _ = timed([rv, "peaks", *files, "--band", "50:1000", "--json"])
print(f"peer: roughvib peaks over the same {len(files)} files (serial): {pdt:.2f} s; analyze / peaks = {dt / pdt:.2f}")
cdt, _ = timed([rv, "analyze", camp, "-o", out, "--json"])
print(f"re-run with the cache: {cdt:.2f} s ({dt / cdt:.1f}x faster)")
rough_study()
if a.skip_big:
    sys.exit(0)

big_src = os.path.join(a.workdir, "big-src")
if not os.path.exists(os.path.join(big_src, "campaign.json")):
    loads = ["0.25", "0.3", "0.35", "0.4", "0.45", "0.5", "0.55", "0.6", "0.65", "0.7"]
    t0 = time.perf_counter()
    subprocess.run([rv, "synth", "-o", big_src, "--duration-s", "60", "--loads-N", *loads, "--speeds-m-s", "12",
                    "--no-run-up", "--no-lifted", "--sample-rate-Hz", "100000"], check=True,
                   stdout=subprocess.DEVNULL)
    print(f"synth: 11 one-minute recordings at 100 kHz in {time.perf_counter() - t0:.1f} s")
base = json.load(open(os.path.join(big_src, "campaign.json")))
size = sum(os.path.getsize(os.path.join(big_src, r["file"])) for r in base["recordings"])
print(f"{len(base['recordings'])} distinct recordings, {size / 2**20:.1f} MiB on disk ({6_000_000} samples each)")


def make(n):
    d = os.path.join(a.workdir, f"big-{n}")
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    m = dict(base)
    m["recordings"] = []
    m["simulate"] = dict(base["simulate"], phases=2)
    for i in range(n):
        r = base["recordings"][i % len(base["recordings"])]
        name = f"r{i:04d}-" + r["file"]
        os.link(os.path.join(big_src, r["file"]), os.path.join(d, name))
        m["recordings"].append(dict(r, file=name))
    json.dump(m, open(os.path.join(d, "campaign.json"), "w"), indent=1)
    return d


for n in sorted({max(1, a.big // 10), a.big}):
    d = make(n)
    mib, wall = rss([rv, "analyze", d, "-o", os.path.join(d, "analysis"), "--no-cache"])
    summ = json.load(open(os.path.join(d, "analysis", "summary.json")))
    print(f"{n} one-minute recordings at 100 kHz ({n * 6e6 * 8 / 2**30:.1f} GiB as float64): {wall:.1f} s wall, "
          f"peak RSS {mib:.0f} MiB")
    for st in summ["timings"]:
        print(f"  {st['stage']:<70s} {st['seconds']:8.2f} s")
    k = (summ["fit_sim_corrected"] or summ["fit"])["kappa"]
    print(f"  kappa = {k['value']:.6f} (95% {k['ci95'][0]:.6f} .. {k['ci95'][1]:.6f}), true {base['truth']['kappa']:.6f}")
