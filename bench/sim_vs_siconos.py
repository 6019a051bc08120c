#!/usr/bin/python3
"""Error against wall time: roughvib's event-driven impact simulator against
Siconos's Moreau-Jean time-stepping on the Section 4.2 ball, in the same run.

Run from the repository root, with Debian's Python (it has python3-siconos 4.4
and numpy; a pyenv ``python3`` usually has neither):

    /usr/bin/python3 bench/sim_vs_siconos.py [--roughvib build/bin/roughvib] [--json]

Options: ``--scene`` (default examples/scenes/ball-ideal-corrected.json),
``--steps 1e-6,1e-7,1e-8`` (Siconos time steps), ``--repeats 3`` (timing
repeats, minimum reported), ``--budget-s 60`` (a Siconos step whose recorded
pass would take longer than this, projected from the previous step, is
skipped, and timing repeats stop once a step's passes would exceed it; both
are said in the output), ``--cc cc`` (C compiler for the plugin). The whole
run takes about 45 s on an idle 2-core machine, most of it h = 1e-8.

The ball (paper Sections 2 and 4.2, Fig. 1c; parameters read from the scene
file, m = 4e-5 kg in the corrected reading of Table 1): a point mass under a
constant downward load F hits the idealised surface always at height x = 0;
the surface imposes the vertical velocity v_v = v_s tan(xi), and Poisson /
Newton restitution eps acts on the relative normal velocity xdot - v_v, so
xdot_E = -eps xdot_S + v_v (1 + eps) (Eq. (3)). Steady state xdot_E =
v_v (1 + eps)/(1 - eps) (Eq. (4)), period T = 2 m xdot_E / F = 1/f_b (Eq. (8)).
Both tools start at x = 0 with xdot = xdot_E and simulate the scene's
duration; the period is the mean impact-to-impact time over the second half
of the run and xdot_E the mean post-impact velocity there, each compared
with the closed form.

Siconos model (siconos.kernel): LagrangianLinearTIDS (mass m, F_ext = -F),
LagrangianRheonomousR with h(q, t) = x, dh/dq = 1, dh/dt = -v_v (plugged from
bench/siconos_ball_plugin.c, compiled here into a temporary directory under
/tmp, since 4.4 takes plugins as "library:function" names), NewtonImpactNSL(eps),
MoreauJeanOSI(theta = 0.5), TimeDiscretisation(0, h), TimeStepping with an LCP
(Lemke). Impacts are the steps with a nonzero impulse lambda(1), cross-checked
against the velocity jumps. Accuracy comes from one pass stepped from Python
(computeOneStep / nextStep, recording impulses); wall time is the minimum over
--repeats passes of Siconos's own C++ loop (TimeStepping.run(), nothing
recorded), whose final state is checked to equal the recorded pass's. This
matches roughvib's wall_s, which times Engine::Run only (no scene parsing, no
output). roughvib's numbers come from ``roughvib convergence SCENE --json
--repeats N`` run by this script.
"""

import argparse
import contextlib
import datetime
import json
import math
import os
import platform
import shutil
import socket
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
PLUGIN_SRC = os.path.join(HERE, "siconos_ball_plugin.c")


# --------------------------------------------------------------------------
# scene and closed form

def load_scene(path):
    with open(path) as f:
        s = json.load(f)
    if s["body"]["kind"] != "point" or s["surface"]["kind"] != "ideal":
        raise SystemExit(f"{path}: this benchmark needs a point body on the ideal surface")
    init = s.get("initial", {}).get("kind", "steady")
    if init != "steady":
        raise SystemExit(f"{path}: initial.kind must be 'steady' (x = 0, xdot = xdot_E)")
    p = {
        "m": float(s["body"]["mass_kg"]),
        "F": float(s["load_N"]),
        "v_s": float(s["speed_m_s"]),
        "xi_deg": float(s["surface"]["xi_deg"]),
        "eps": float(s["restitution"]["normal"]),
        "duration": float(s["duration_s"]),
    }
    p["v_v"] = p["v_s"] * math.tan(math.radians(p["xi_deg"]))               # Eq. (1)
    p["xdot_E"] = p["v_v"] * (1 + p["eps"]) / (1 - p["eps"])                 # Eq. (4)
    p["T"] = 2 * p["m"] * p["xdot_E"] / p["F"]                               # 1/f_b, Eq. (8)
    return p


# --------------------------------------------------------------------------
# roughvib side

def run_roughvib(binary, scene, repeats):
    cmd = [binary, "convergence", scene, "--json", "--repeats", str(repeats)]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    d = json.loads(out)
    rows = []
    for r in d["rows"]:
        if r.get("period_rel_error") is None:
            continue
        desc = r["setting"]
        if r.get("tolerance_m"):
            desc += f", tol {r['tolerance_m']:.0e} m"
        rows.append({
            "tool": "roughvib",
            "setting": desc,
            "step_s": r["step_s"] or None,
            "tolerance_m": r.get("tolerance_m") or None,
            "period_rel_error": r["period_rel_error"],
            "xdot_rel_error": r["xdot_rel_error"],
            "wall_s": r["wall_s"],
            "impacts": r.get("impacts"),
        })
    meta = {k: d.get(k) for k in ("provenance", "reference", "reference_period_s",
                                   "reference_xdot_E_m_s")}
    meta["command"] = " ".join(cmd)
    return rows, meta


# --------------------------------------------------------------------------
# Siconos side

@contextlib.contextmanager
def quiet_stdout():
    """TimeStepping.run() prints a banner from C++: silence fd 1 around it."""
    sys.stdout.flush()
    saved = os.dup(1)
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        yield
    finally:
        sys.stdout.flush()
        os.dup2(saved, 1)
        os.close(saved)
        os.close(devnull)


def build_plugin(cc, v_v, tmpdir):
    so = os.path.join(tmpdir, "siconos_ball_plugin.so")
    subprocess.run([cc, "-O2", "-shared", "-fPIC", f"-DBALL_VV={v_v!r}",
                    "-o", so, PLUGIN_SRC], check=True)
    return so[:-3]  # Siconos appends the shared-library extension itself


class SiconosBall:
    def __init__(self, sk, np, p, h, plugin):
        self.np = np
        self.ds = sk.LagrangianLinearTIDS([0.0], [p["xdot_E"]], np.array([[p["m"]]]))
        self.ds.setFExtPtr(np.array([-p["F"]]))
        self.rel = sk.LagrangianRheonomousR(plugin + ":ball_h", plugin + ":ball_jachq",
                                            plugin + ":ball_hdot")
        self.nsl = sk.NewtonImpactNSL(p["eps"])
        self.inter = sk.Interaction(self.nsl, self.rel)
        self.nsds = sk.NonSmoothDynamicalSystem(0.0, p["duration"])
        self.nsds.insertDynamicalSystem(self.ds)
        self.nsds.link(self.inter, self.ds)
        self.osi = sk.MoreauJeanOSI(0.5)
        self.td = sk.TimeDiscretisation(0.0, h)
        self.lcp = sk.LCP()
        self.sim = sk.TimeStepping(self.nsds, self.td, self.osi, self.lcp)

    def state(self):
        return float(self.ds.q()[0]), float(self.ds.velocity()[0])


def siconos_recorded(sk, np, p, h, plugin):
    """Step from Python, recording each step's impulse; returns impacts and checks."""
    b = SiconosBall(sk, np, p, h, plugin)
    sim, inter, ds = b.sim, b.inter, b.ds
    g = -p["F"] / p["m"]
    steps = []        # (t_{k+1}, post velocity, impulse) of steps with an impulse
    jumps = 0         # steps whose velocity change departs from h F/m
    vmax_jump = 0.0
    law_err = 0.0     # max |v_{k+1} - (-eps v_k + v_v (1 + eps))| over impulse steps (Eq. (3))
    v_old = p["xdot_E"]
    n = 0
    min_gap = 0.0
    t0 = time.perf_counter()
    while sim.hasNextEvent():
        sim.computeOneStep()
        n += 1
        v = float(ds.velocity()[0])
        lam = float(inter.lambda_(1)[0])
        dv = v - v_old - h * g
        if abs(dv) > 1e-9 * p["xdot_E"]:
            jumps += 1
        if lam > 0.0:
            steps.append((sim.nextTime(), v, lam, float(ds.q()[0])))
            vmax_jump = max(vmax_jump, abs(dv - lam / p["m"]))
            law_err = max(law_err, abs(v - (-p["eps"] * v_old + p["v_v"] * (1 + p["eps"]))))
        min_gap = min(min_gap, float(ds.q()[0]))
        v_old = v
        sim.nextStep()
    wall = time.perf_counter() - t0
    # one impact = a run of consecutive steps with an impulse (never more than one here,
    # but merge to be safe); its time is the last such step's end, its xdot_E that step's v
    impacts = []
    for t, v, lam, q in steps:
        if impacts and abs(t - impacts[-1]["t"] - h) < 0.5 * h:
            impacts[-1].update(t=t, v=v, steps=impacts[-1]["steps"] + 1)
        else:
            impacts.append({"t": t, "v": v, "steps": 1})
    return {
        "impacts": impacts, "impulse_steps": len(steps), "velocity_jump_steps": jumps,
        "max_impulse_vs_jump_mismatch_m_s": vmax_jump, "max_eq3_residual_m_s": law_err, "steps": n, "wall_recorded_s": wall,
        "final_state": b.state(), "max_penetration_m": -min_gap,
    }


def siconos_timed(sk, np, p, h, plugin):
    b = SiconosBall(sk, np, p, h, plugin)
    with quiet_stdout():
        t0 = time.perf_counter()
        b.sim.run()
        wall = time.perf_counter() - t0
    return wall, b.state()


def second_half(impacts, duration):
    late = [i for i in impacts if i["t"] >= 0.5 * duration]
    if len(late) < 2:
        return None, None, len(late)
    period = (late[-1]["t"] - late[0]["t"]) / (len(late) - 1)
    xdot = sum(i["v"] for i in late) / len(late)
    return period, xdot, len(late)


def run_siconos(p, steps, repeats, budget_s, cc, log):
    import numpy as np
    import siconos.kernel as sk
    tmpdir = tempfile.mkdtemp(prefix="roughvib-siconos-", dir="/tmp")
    rows, notes = [], []
    try:
        plugin = build_plugin(cc, p["v_v"], tmpdir)
        prev = None  # (h, recorded wall) to project the next step's cost
        for h in steps:
            if prev is not None:
                projected = prev[1] * prev[0] / h
                if projected > budget_s:
                    notes.append(f"Siconos h = {h:.0e} s skipped: projected {projected:.0f} s "
                                 f"> budget {budget_s:.0f} s")
                    log(notes[-1])
                    continue
            rec = siconos_recorded(sk, np, p, h, plugin)
            period, xdot, nlate = second_half(rec["impacts"], p["duration"])
            perr = abs(period / p["T"] - 1) if period else None
            xerr = abs(xdot / p["xdot_E"] - 1) if xdot else None
            # timed passes: Siconos's own C++ loop; repeats stop once this step's recorded
            # pass plus its timed passes would exceed the budget (at least one always runs)
            walls = []
            for _ in range(max(1, repeats)):
                if walls and rec["wall_recorded_s"] + sum(walls) + walls[0] > budget_s:
                    break
                w, final = siconos_timed(sk, np, p, h, plugin)
                walls.append(w)
                if final != rec["final_state"]:
                    notes.append(f"h = {h:.0e}: run() final state {final} != recorded "
                                 f"{rec['final_state']}")
            if len(walls) < repeats:
                notes.append(f"Siconos h = {h:.0e} s: {len(walls)} timing repeat(s), not {repeats}")
            if rec["impulse_steps"] != rec["velocity_jump_steps"]:
                notes.append(f"h = {h:.0e}: {rec['impulse_steps']} impulse steps but "
                             f"{rec['velocity_jump_steps']} velocity jumps")
            multi = sum(1 for i in rec["impacts"] if i["steps"] > 1)
            rows.append({
                "tool": "siconos",
                "setting": "Moreau-Jean theta=0.5, LCP (Lemke)",
                "step_s": h,
                "tolerance_m": None,
                "period_rel_error": perr,
                "xdot_rel_error": xerr,
                "wall_s": min(walls),
                "wall_repeats_s": walls,
                "wall_recorded_pass_s": rec["wall_recorded_s"],
                "period_s": period,
                "xdot_E_m_s": xdot,
                "period_minus_reference_in_steps": (period - p["T"]) / h if period else None,
                "impacts": len(rec["impacts"]),
                "impacts_second_half": nlate,
                "max_eq3_residual_m_s": rec["max_eq3_residual_m_s"],
                "max_impulse_vs_jump_mismatch_m_s": rec["max_impulse_vs_jump_mismatch_m_s"],
                "multi_step_impacts": multi,
                "impulse_steps": rec["impulse_steps"],
                "velocity_jump_steps": rec["velocity_jump_steps"],
                "max_penetration_m": rec["max_penetration_m"],
                "steps": rec["steps"],
            })
            log(f"siconos h={h:.0e}: period err {perr:.3e} (period - 1/f_b = "
                f"{(period - p['T']) / h:+.4f} h), xdot err {xerr:.3e}, {len(rec['impacts'])} impacts, "
                f"Eq. (3) residual {rec['max_eq3_residual_m_s']:.1e} m/s, "
                f"wall {min(walls):.3f} s (recorded pass {rec['wall_recorded_s']:.2f} s)")
            if rec["max_eq3_residual_m_s"] > 1e-9 * p["xdot_E"]:
                notes.append(f"h = {h:.0e}: impulse steps do not satisfy Eq. (3): residual "
                             f"{rec['max_eq3_residual_m_s']:.2e} m/s (is hDot = -v_v used?)")
            prev = (h, rec["wall_recorded_s"])
    finally:
        shutil.rmtree(tmpdir, ignore_errors=True)
    return rows, notes


# --------------------------------------------------------------------------
# summaries

def observed_orders(srows):
    out = []
    for a, b in zip(srows, srows[1:]):
        if a["period_rel_error"] and b["period_rel_error"]:
            out.append({
                "from_step_s": a["step_s"], "to_step_s": b["step_s"],
                "period_order": math.log(a["period_rel_error"] / b["period_rel_error"])
                / math.log(a["step_s"] / b["step_s"]),
                "xdot_order": math.log(a["xdot_rel_error"] / b["xdot_rel_error"])
                / math.log(a["step_s"] / b["step_s"]) if a["xdot_rel_error"] and b["xdot_rel_error"] else None,
            })
    return out


def summaries(rrows, srows):
    out = {}
    ref = [r for r in srows if r["step_s"] and abs(r["step_s"] / 1e-7 - 1) < 1e-9]
    if ref:
        s = ref[0]
        ok = [r for r in rrows if r["period_rel_error"] <= s["period_rel_error"]]
        if ok:
            r = min(ok, key=lambda r: r["wall_s"])
            out["equal_accuracy"] = {
                "siconos_step_s": s["step_s"], "siconos_period_rel_error": s["period_rel_error"],
                "siconos_wall_s": s["wall_s"], "roughvib_setting": r["setting"],
                "roughvib_step_s": r["step_s"], "roughvib_period_rel_error": r["period_rel_error"],
                "roughvib_wall_s": r["wall_s"], "wall_ratio_siconos_over_roughvib": s["wall_s"] / r["wall_s"],
            }
    if rrows and srows:
        best = min(((s, r) for s in srows for r in rrows),
                   key=lambda sr: abs(math.log(sr[0]["wall_s"] / sr[1]["wall_s"])))
        s, r = best
        out["equal_time"] = {
            "siconos_step_s": s["step_s"], "siconos_wall_s": s["wall_s"],
            "siconos_period_rel_error": s["period_rel_error"],
            "roughvib_setting": r["setting"], "roughvib_step_s": r["step_s"],
            "roughvib_wall_s": r["wall_s"], "roughvib_period_rel_error": r["period_rel_error"],
            "wall_ratio_siconos_over_roughvib": s["wall_s"] / r["wall_s"],
            "error_ratio_siconos_over_roughvib": s["period_rel_error"] / r["period_rel_error"]
            if r["period_rel_error"] else None,
        }
    return out


def fmt(x, spec=".3e"):
    return "-" if x is None else format(x, spec)


def print_table(rows, summ, orders, notes, p):
    print(f"Section 4.2 ball: m = {p['m']:g} kg, F = {p['F']:g} N, v_v = {p['v_v']:.9f} m/s, "
          f"eps = {p['eps']:g}; reference period 1/f_b = {p['T']:.9e} s "
          f"(f_b = {1 / p['T']:.2f} Hz), xdot_E = {p['xdot_E']:.8f} m/s; {p['duration']:g} s simulated")
    hdr = f"{'tool':<9} {'setting':<52} {'step s':>8} {'period err':>10} {'xdot err':>10} {'wall s':>10}"
    print(hdr)
    print("-" * len(hdr))
    for r in rows:
        print(f"{r['tool']:<9} {r['setting']:<52} {fmt(r['step_s'], '.0e'):>8} "
              f"{fmt(r['period_rel_error']):>10} {fmt(r['xdot_rel_error']):>10} {fmt(r['wall_s']):>10}")
    print()
    for o in orders:
        print(f"Siconos observed order {o['from_step_s']:.0e} -> {o['to_step_s']:.0e} s: "
              f"period {o['period_order']:.2f}, xdot {fmt(o['xdot_order'], '.2f')}")
    for r in rows:
        if r["tool"] == "siconos" and r.get("period_s"):
            print(f"Siconos h = {r['step_s']:.0e} s: period = 1/f_b {r['period_minus_reference_in_steps']:+.4f} h "
                  f"(period err ~ h f_b = {r['step_s'] / p['T']:.3e}), {r['impacts']} impacts, "
                  f"max penetration {r['max_penetration_m']:.2e} m, Eq. (3) residual "
                  f"{r['max_eq3_residual_m_s']:.1e} m/s")
    ea = summ.get("equal_accuracy")
    if ea:
        print(f"(1) equal accuracy: Siconos h = {ea['siconos_step_s']:.0e} s (period err "
              f"{ea['siconos_period_rel_error']:.2e}, {ea['siconos_wall_s']:.3g} s) vs cheapest roughvib "
              f"setting at least as accurate: {ea['roughvib_setting']} (step {fmt(ea['roughvib_step_s'], '.0e')}, "
              f"err {ea['roughvib_period_rel_error']:.2e}, {ea['roughvib_wall_s']:.3g} s): "
              f"wall ratio Siconos/roughvib = {ea['wall_ratio_siconos_over_roughvib']:.3g}")
    else:
        print("(1) equal accuracy: not available (no Siconos h = 1e-7 row or no roughvib row as accurate)")
    et = summ.get("equal_time")
    if et:
        print(f"(2) equal time (nearest settings, wall ratio {et['wall_ratio_siconos_over_roughvib']:.2g}): "
              f"Siconos h = {et['siconos_step_s']:.0e} s, {et['siconos_wall_s']:.3g} s, period err "
              f"{et['siconos_period_rel_error']:.2e}; roughvib {et['roughvib_setting']} (step "
              f"{fmt(et['roughvib_step_s'], '.0e')}), {et['roughvib_wall_s']:.3g} s, period err "
              f"{et['roughvib_period_rel_error']:.2e}")
    for n in notes:
        print("note:", n)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--roughvib", default=os.path.join(REPO, "build", "bin", "roughvib"))
    ap.add_argument("--scene", default=os.path.join(REPO, "examples", "scenes",
                                                    "ball-ideal-corrected.json"))
    ap.add_argument("--steps", default="1e-6,1e-7,1e-8", help="Siconos time steps, comma-separated")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--budget-s", type=float, default=60.0)
    ap.add_argument("--cc", default=os.environ.get("CC", "cc"))
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    log = (lambda s: print(s, file=sys.stderr)) if a.json else (lambda s: print("#", s, file=sys.stderr))

    p = load_scene(a.scene)
    steps = sorted((float(s) for s in a.steps.split(",")), reverse=True)
    t_start = time.perf_counter()
    rrows, rmeta = run_roughvib(a.roughvib, a.scene, a.repeats)
    notes = []
    if rmeta.get("reference_period_s") and abs(rmeta["reference_period_s"] / p["T"] - 1) > 1e-12:
        notes.append(f"roughvib's reference period {rmeta['reference_period_s']} differs from "
                     f"this script's closed form {p['T']}")
    srows, snotes = run_siconos(p, steps, a.repeats, a.budget_s, a.cc, log)
    notes += snotes
    srows.sort(key=lambda r: -r["step_s"])
    rows = rrows + srows
    orders = observed_orders(srows)
    summ = summaries(rrows, srows)
    total = time.perf_counter() - t_start

    if a.json:
        try:
            sic_ver = subprocess.run(["dpkg-query", "-W", "-f=${Version}", "python3-siconos"],
                                     capture_output=True, text=True).stdout.strip() or None
        except OSError:
            sic_ver = None
        doc = {
            "provenance": {
                "date_utc": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
                "host": socket.gethostname(), "platform": platform.platform(),
                "cpus": os.cpu_count(), "python": sys.version.split()[0],
                "siconos_version": sic_ver, "script": "bench/sim_vs_siconos.py",
                "roughvib": rmeta.get("provenance"), "roughvib_command": rmeta.get("command"),
                "scene": os.path.relpath(a.scene, REPO), "total_wall_s": total,
            },
            "parameters": p,
            "reference": {"period_s": p["T"], "f_b_Hz": 1 / p["T"], "xdot_E_m_s": p["xdot_E"],
                          "roughvib_reference": rmeta.get("reference")},
            "rows": rows, "siconos_observed_orders": orders, "summary": summ, "notes": notes,
        }
        json.dump(doc, sys.stdout, indent=2)
        print()
    else:
        print_table(rows, summ, orders, notes, p)
        print(f"(total {total:.1f} s)")


if __name__ == "__main__":
    main()
