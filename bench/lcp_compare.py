#!/usr/bin/env python3
"""Runs build/bin/lcp_bench once and prints roughvib's Lemke against Siconos's lcp_lexicolemke
(same process, same machine, same run): CPU time per solve, pivots, whether the answer passes the
shared acceptance check (LcpResidual <= 1e-10), and the time ratio Siconos / roughvib.

usage: /usr/bin/python3 bench/lcp_compare.py [build/bin/lcp_bench] [--out results.json]
       [extra google-benchmark flags, e.g. --benchmark_min_time=0.2]
"""
import json
import os
import subprocess
import sys

args = sys.argv[1:]
binary = args.pop(0) if args and not args[0].startswith("--") else "build/bin/lcp_bench"
out = None
if "--out" in args:
    i = args.index("--out")
    out = args[i + 1]
    del args[i:i + 2]
p = subprocess.run([binary, "--benchmark_format=json"] + args, capture_output=True, text=True,
                   check=True)
data = json.loads(p.stdout)
if out:
    with open(out + ".tmp", "w") as f:
        f.write(p.stdout)
    os.replace(out + ".tmp", out)

rows = {}
for b in data["benchmarks"]:
    solver, problem = b["name"].split("/", 1)
    rows.setdefault(problem, {})[solver] = b

ctx = data["context"]
print(f"# {ctx.get('date')} {ctx.get('host_name')} {ctx.get('num_cpus')} CPUs, "
      f"load {ctx.get('load_avg')}, library build {ctx.get('library_build_type')}")
print(f"{'problem':36} {'n':>4} | {'roughvib us':>11} {'piv':>4} ok | {'lex us':>9} {'piv':>4} ok"
      f" | {'siconos us':>10} {'piv':>5} ok | {'sic/rv':>7} {'sic/lex':>7}")
ratios = []
for problem, s in rows.items():
    rv, lex, sic = s.get("roughvib"), s.get("roughvib_lex"), s.get("siconos")

    def cell(b, w):
        if b is None:
            return f"{'-':>{w}} {'-':>4} - "
        ok = "y" if b.get("solved") else "n"
        if b.get("restarted"):
            ok += "r"
        return f"{b['cpu_time']:>{w}.2f} {int(b['pivots']):>4} {ok:2}"

    r1 = sic["cpu_time"] / rv["cpu_time"] if sic else float("nan")
    r2 = sic["cpu_time"] / lex["cpu_time"] if sic else float("nan")
    if sic:
        ratios.append(r1)
    print(f"{problem:36} {int(rv['n']):>4} | {cell(rv, 11)} | {cell(lex, 9)} | {cell(sic, 10)} |"
          f" {r1:7.2f} {r2:7.2f}")
if ratios:
    import statistics
    print(f"# Siconos time / roughvib time (default rule): median {statistics.median(ratios):.2f}, "
          f"min {min(ratios):.2f}, max {max(ratios):.2f} over {len(ratios)} problems")
print("# ok: y = passes LcpResidual <= 1e-10, n = not, r = restarted lexicographically")
