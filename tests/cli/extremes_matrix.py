#!/usr/bin/env python3
"""Issue 34's `simulate` extremes matrix: every scene of examples/scenes x 20 extreme settings.

usage: extremes_matrix.py ROUGHVIB SCENES_DIR [--jobs N] [--only SUBSTRING] [--verbose]

Each run is `roughvib simulate SCENE --json --set duration_s=<short> --set <extreme>` under a
60 s timeout and an address-space limit (RLIMIT_AS) of 2 GiB, its peak RSS measured through
wait4. A run passes when it ends
  - with exit 0 and a JSON summary naming a regime (any of sim::RegimeName's but
    impact-check-failed, which the CLI reports as exit 1), or
  - with exit 2 and a one-line "roughvib: error: ..." message on stderr,
and never with exit 1, a signal, the timeout or past 2 GiB. The matrix's short durations
(duration_s = 1e-3 s unless the setting is the duration itself) keep the whole matrix near a
minute on 2 cores: the settings that would make a run long are the ones roughvib's limits must
stop early, which is what is tested.
"""
import concurrent.futures
import glob
import json
import os
import resource
import subprocess
import sys
import threading
import time

GiB = 1 << 30
LIMIT_AS = 2 * GiB  # the "under 2 GiB each"
TIMEOUT_S = 60.0  # the "ends within 60 s per run"
SHORT_S = "1e-3"  # the matrix's duration_s (the scenes' own: 0.01 s, rough-sp400 1 s)

# 20 extreme settings spanning the scenes' parameters: mass, load (the stiffness of the
# problem: F/m sets the flight), restitution, friction, speed, duration, step, angle, output.
# A setting is a list of --set assignments; a key a scene does not use is still accepted (e.g.
# friction on the idealised surface, tooth height on an ideal one).
SETTINGS = [
    ("mass_tiny", ["body.mass_kg=1e-12"]),
    ("mass_huge", ["body.mass_kg=1e6"]),
    ("load_tiny", ["load_N=1e-9"]),
    ("load_huge", ["load_N=1e6"]),
    ("eps_0", ["restitution.normal=0"]),
    ("eps_near_1", ["restitution.normal=0.999999"]),
    ("eps_T_1", ["restitution.tangential=1"]),
    ("mu_0", ["friction=0"]),
    ("mu_100", ["friction=100"]),
    ("speed_tiny", ["speed_m_s=1e-9"]),
    ("speed_huge", ["speed_m_s=1e4"]),
    ("duration_tiny", ["duration_s=1e-9"]),
    ("duration_huge", ["duration_s=100"]),
    ("dt_tiny", ["numerics.events=tolerance", "numerics.rk4_step_s=1e-15"]),
    ("dt_huge", ["numerics.events=tolerance", "numerics.rk4_step_s=1e-3"]),
    ("xi_tiny", ["surface.xi_deg=1e-6"]),
    ("xi_89", ["surface.xi_deg=89"]),
    ("rate_tiny", ["output.sample_rate_Hz=1e-3"]),
    ("rate_huge", ["output.sample_rate_Hz=1e12"]),
    ("tooth_tiny", ["surface.tooth_height_m=1e-15", "body.kl=5"]),
]
assert len(SETTINGS) == 20


def limit_child():
    resource.setrlimit(resource.RLIMIT_AS, (LIMIT_AS, LIMIT_AS))


def run_one(roughvib, scene, name, sets):
    if not any(s.startswith("duration_s=") for s in sets):
        sets = ["duration_s=" + SHORT_S] + sets
    cmd = [roughvib, "simulate", scene, "--json"] + [x for s in sets for x in ("--set", s)]
    t0 = time.monotonic()
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         preexec_fn=limit_child)
    # Pipes drained on threads; the child reaped here with wait4 for its own peak RSS.
    bufs = {}
    readers = [threading.Thread(target=lambda k, f: bufs.__setitem__(k, f.read()), args=(k, f))
               for k, f in (("out", p.stdout), ("err", p.stderr))]
    for t in readers:
        t.start()
    timed_out, status, usage = False, 0, None
    while True:
        pid, status, usage = os.wait4(p.pid, os.WNOHANG)
        if pid == p.pid:
            break
        if time.monotonic() - t0 > TIMEOUT_S:
            timed_out = True
            p.kill()
            _, status, usage = os.wait4(p.pid, 0)
            break
        time.sleep(0.005)
    p.returncode = os.waitstatus_to_exitcode(status)
    for t in readers:
        t.join()
    wall = time.monotonic() - t0
    out = bufs["out"].decode(errors="replace")
    err = bufs["err"].decode(errors="replace")
    rss = usage.ru_maxrss * 1024  # kB on Linux
    return dict(scene=os.path.basename(scene), setting=name, cmd=cmd, rc=p.returncode,
                out=out, err=err, wall=wall, rss=rss, timed_out=timed_out)


def judge(r):
    """The failure of run r in words, or None when it passes."""
    if r["timed_out"]:
        return f"ran past {TIMEOUT_S} s"
    if r["rc"] < 0:
        return f"killed by signal {-r['rc']}: {r['err'].strip()[-300:]}"
    if r["rc"] == 0:
        try:
            j = json.loads(r["out"])
        except ValueError:
            return "exit 0 without a JSON summary"
        if not j.get("regime"):
            return "exit 0 without a regime"
        r["regime"] = j["regime"]
        return None
    if r["rc"] == 2:
        lines = [x for x in r["err"].splitlines() if x.strip()]
        if len(lines) != 1 or not lines[0].startswith("roughvib: error: "):
            return f"exit 2 without a one-line message: {r['err']!r}"
        r["regime"] = "exit 2"
        return None
    return f"exit {r['rc']}: {r['err'].strip()[-400:]}"


def main():
    roughvib, scenes_dir = sys.argv[1], sys.argv[2]
    jobs, only, verbose = 2, "", False
    rest = sys.argv[3:]
    while rest:
        a = rest.pop(0)
        if a == "--jobs":
            jobs = int(rest.pop(0))
        elif a == "--only":
            only = rest.pop(0)
        elif a == "--verbose":
            verbose = True
    scenes = sorted(glob.glob(os.path.join(scenes_dir, "*.json")))
    if not scenes:
        print(f"FAIL: no scenes in {scenes_dir}")
        return 1
    print(f"{len(scenes)} scenes x {len(SETTINGS)} settings:", ", ".join(
        os.path.basename(s) for s in scenes))
    work = [(s, n, sets) for s in scenes for n, sets in SETTINGS
            if only in os.path.basename(s) + ":" + n]
    t0 = time.monotonic()
    failures = []
    peak = 0
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        for r in pool.map(lambda w: run_one(roughvib, *w), work):
            why = judge(r)
            peak = max(peak, r["rss"])
            if not why and r["rss"] >= LIMIT_AS:
                why = f"peak RSS {r['rss'] / GiB:.3f} GiB"
            line = (f"{r['scene']:34s} {r['setting']:14s} rc={r['rc']:3d} "
                    f"{r['wall']:6.2f} s {r['rss'] / 2**20:7.1f} MiB  {r.get('regime', '-')}")
            if why:
                failures.append(f"{line}\n    FAIL: {why}")
            if verbose or why:
                print(line + (f"\n    {r['err'].strip()[:300]}" if r['rc'] == 2 and verbose else ""))
    total = time.monotonic() - t0
    print(f"{len(work)} runs in {total:.1f} s wall, the largest child peak RSS "
          f"{peak / GiB:.3f} GiB (limit: RLIMIT_AS {LIMIT_AS / GiB:.0f} GiB)")
    for f in failures:
        print(f)
    if failures:
        print(f"FAIL: {len(failures)} of {len(work)} runs")
        return 1
    print("ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
