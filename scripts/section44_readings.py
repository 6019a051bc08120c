#!/usr/bin/env python3
"""Section 4.4 readings study (issue 15): Fig. 11's ensemble under readings the paper's text allows.

The paper states |Xdot| 0.052 m/s at 10.3 kHz -> 0.065 m/s at 9.6 kHz and |Phidot| 10.5 rad/s at
6.9 kHz -> 17.3 rad/s at 6.4 kHz (initial -> worn, 30 realisations x 20 wear cycles, mu = 0.5).
Each reading below is the shipped scene (examples/scenes/rough-fig11-corrected.json) with the
`--set` overrides listed, run by `roughvib ensemble`; the table gives both |Phidot| statistics
(the global maximum of the smoothed mean and the largest local peak below 0.9 x the |Xdot| peak),
whether a |Phidot| statistic reaches 6.9 kHz within 10%, and whether the worn |Xdot| peak moves
the paper's way (lower frequency, higher peak).

usage: section44_readings.py ROUGHVIB [--realisations 30] [--wear-cycles 20] [--markdown OUT.md]
Each row's command is printed with the table, so any row can be rerun on its own.
"""
import argparse
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(HERE, "..", "examples", "scenes", "rough-fig11-corrected.json")

# (name, what the text leaves open, overrides)
READINGS = [
    ("shipped", "independent uniform heights, the 400 points over the whole 10 mm width, mu = 0.5, "
     "J = m (w^2 + l^2) / 12 (k_l = 0.2), the Sec. 4.3 small-angle initial state", []),
    ("points on the middle 5 mm", "where on the slider the 400 points sit: a 5 mm pad at the centre",
     ["contacts.profile.spacing_m=1.25e-5"]),
    ("slope-limited surfaces", "the counter-surface (and slider) statistics: Fig. 8's slope std 0.9 / 1.3 deg",
     ["contacts.profile.generator=slope-limited", "surface.profile.generator=slope-limited"]),
    ("half the roughness", "the height ranges: slider [-0.5, 0.5] um, counter [-1, 1] um (Table 2's variant)",
     ["contacts.profile.height_range_m=5e-7", "surface.profile.height_range_m=1e-6"]),
    ("frictionless", "friction: mu = 0 (Table 2's other column)", ["friction=0"]),
    ("thin slider", "the rough slider's rocking inertia: k_l = 0.05, J ~ m w^2 / 12, points 0.25 mm below the CoM",
     ["body.kl=0.05"]),
    ("dropped from rest", "the initial condition: flat, at rest, 1 um above first contact",
     ["initial.kind=explicit", "initial.x_m=1e-6", "initial.xdot_m_s=0", "initial.phi_rad=0",
      "initial.phidot_rad_s=0"]),
]
PAPER = {"xdot": (10300, 9600), "xdot_m_s": (0.052, 0.065), "phidot": (6900, 6400)}


def run(roughvib, sets, realisations, cycles):
    cmd = [roughvib, "ensemble", os.path.relpath(SCENE), "--json", "--realisations", str(realisations),
           "--wear-cycles", str(cycles)]
    for kv in sets:
        cmd += ["--set", kv]
    t0 = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        return cmd, None, p.stderr.strip()
    return cmd, json.loads(p.stdout), time.perf_counter() - t0


def khz(v):
    return "none" if v is None else f"{v / 1e3:.1f}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("roughvib")
    ap.add_argument("--realisations", type=int, default=30)
    ap.add_argument("--wear-cycles", type=int, default=20)
    ap.add_argument("--markdown", help="also write the table to this file")
    a = ap.parse_args()
    lines = [
        f"Fig. 11 under readings of Section 4.4: `roughvib ensemble` of `examples/scenes/rough-fig11-corrected.json`, "
        f"{a.realisations} realisations x (1 + {a.wear_cycles}) x 0.01 s each (paper: |Xdot| 10.3 -> 9.6 kHz, "
        f"0.052 -> 0.065 m/s; |Phidot| 6.9 -> 6.4 kHz). Frequencies in kHz, initial -> worn; "
        "+- the bootstrap standard error of the initial peak.",
        "",
        "| reading | what it changes | \\|Xdot\\| peak | \\|Xdot\\| height [m/s] | \\|Phidot\\| global max | "
        "\\|Phidot\\| local peak < 0.9 f_X | reaches 6.9 kHz | worn trend as the paper |",
        "| --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    commands = []
    for name, what, sets in READINGS:
        cmd, j, extra = run(a.roughvib, sets, a.realisations, a.wear_cycles)
        commands.append((name, " ".join(["roughvib"] + cmd[1:])))
        if j is None:
            lines.append(f"| {name} | {what} | failed: {extra} | | | | | |")
            continue
        i, w = j["initial"], j["worn"]
        cand = [v for v in (i["phidot_peak_Hz"], i["phidot_local_peak_below_xdot_Hz"]) if v is not None]
        reaches = any(abs(v / PAPER["phidot"][0] - 1) <= 0.1 for v in cand)
        trend = (w["xdot_peak_Hz"] < i["xdot_peak_Hz"]) and (w["xdot_peak_m_s"] > i["xdot_peak_m_s"])
        lines.append(
            f"| {name} | {what} | {khz(i['xdot_peak_Hz'])} +- {khz(i['xdot_peak_sigma_Hz'])} -> {khz(w['xdot_peak_Hz'])} "
            f"| {i['xdot_peak_m_s']:.3f} -> {w['xdot_peak_m_s']:.3f} "
            f"| {khz(i['phidot_peak_Hz'])} +- {khz(i['phidot_peak_sigma_Hz'])} -> {khz(w['phidot_peak_Hz'])} "
            f"| {khz(i['phidot_local_peak_below_xdot_Hz'])} -> {khz(w['phidot_local_peak_below_xdot_Hz'])} "
            f"| {'yes' if reaches else 'no'} | {'yes' if trend else 'no'} |")
        print(f"{name}: {extra:.1f} s", file=sys.stderr) if sys.stderr.isatty() else None
    lines += ["", "Commands (run from the repository root; `roughvib` is `build/bin/roughvib`):", ""]
    lines += [f"- {name}: `{c}`" for name, c in commands]
    text = "\n".join(lines) + "\n"
    sys.stdout.write(text)
    if a.markdown:
        tmp = a.markdown + ".tmp"
        with open(tmp, "w") as f:
            f.write(text)
        os.replace(tmp, a.markdown)


if __name__ == "__main__":
    main()
