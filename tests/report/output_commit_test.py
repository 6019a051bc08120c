#!/usr/bin/env python3
"""Issue 34: `analyze`'s five outputs are one commit; output locations are refused in roughvib's
words.

usage: output_commit_test.py ROUGHVIB SOURCE_DIR WORKDIR

Two copies of examples/campaign-lab, A and B, differ in the campaign name and in the recordings'
file names (B's carry a "b-" prefix), so every one of the five files says which run wrote it:
summary.json and report.html the name, results.h5 /records/file, peaks.csv and series.csv the
file column. A set is consistent when all five name the same campaign.
1. SIGTERM while the commit waits before its switch (the test-only delay
   ROUGHVIB_TEST_COMMIT_DELAY_MS): the set is all old, stderr says "outputs unchanged", no
   staging folder is left; a note put into the folder meanwhile survives.
2. SIGTERM after the switch: the set is all new, stderr says "new outputs complete"; the
   previous generation it left is removed by the next run.
3. SIGKILL before the switch: the set is all old; the next run removes the staging folder.
4. 12 pairs of concurrent runs (A and B) into one -o: the set is consistent after each pair, and
   a run that did not write was refused naming the other run's pid.
5. -o under a regular file, through a dangling symlink, on a read-only file system (a tmpfs
   mounted read-only when root may mount, else a chmod 555 folder when not root, else skipped):
   exit 2, a message naming the path and the cause, for analyze, import, spectrum, simulate,
   synth.
6. The default CAMPAIGN/analysis as a symlink to another campaign's outputs: refused (exit 2,
   says -o), those outputs unchanged; with -o naming it, written through the link.
"""
import glob
import hashlib
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time

import h5py

roughvib, src, work = sys.argv[1], sys.argv[2], sys.argv[3]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
names = ["report.html", "summary.json", "series.csv", "peaks.csv", "results.h5"]


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def make_campaign(name, prefix):
    camp = os.path.join(work, name)
    shutil.copytree(os.path.join(src, "examples", "campaign-lab"), camp,
                    ignore=shutil.ignore_patterns("analysis"))
    manifest = os.path.join(camp, "campaign.json")
    j = json.load(open(manifest))
    j["name"] = name
    for r in j["recordings"]:
        os.rename(os.path.join(camp, r["file"]), os.path.join(camp, prefix + r["file"]))
        r["file"] = prefix + r["file"]
    json.dump(j, open(manifest, "w"), indent=2)
    return camp


camp_a = make_campaign("campaign-A", "")
camp_b = make_campaign("campaign-B", "b-")
out = os.path.join(work, "out")


def run(args, env=None, **kw):
    return subprocess.run([roughvib] + args, capture_output=True, text=True, timeout=300,
                          env=env, **kw)


def start(camp, delay=None):
    env = dict(os.environ)
    if delay:
        env["ROUGHVIB_TEST_COMMIT_DELAY_MS"] = delay
    return subprocess.Popen([roughvib, "analyze", camp, "-o", out], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True, env=env)


def writer(folder):
    """The campaign each of the five files names; fails when they disagree or one is missing."""
    said = {}
    said["summary.json"] = json.load(open(os.path.join(folder, "summary.json")))["campaign"]["name"]
    html = open(os.path.join(folder, "report.html"), encoding="utf-8").read()
    said["report.html"] = "campaign-B" if "campaign-B" in html else (
        "campaign-A" if "campaign-A" in html else None)
    with h5py.File(os.path.join(folder, "results.h5"), "r") as f:
        files = [x.decode() if isinstance(x, bytes) else x for x in f["records"]["file"][()]]
    said["results.h5"] = "campaign-B" if all(x.startswith("b-") for x in files) else "campaign-A"
    for n in ("peaks.csv", "series.csv"):
        lines = open(os.path.join(folder, n)).read().splitlines()[1:]
        col = 0 if n == "peaks.csv" else 1
        files = [l.split(",")[col] for l in lines if l]
        if not files:
            fail(f"{n} has no rows")
        said[n] = "campaign-B" if all(x.startswith("b-") for x in files) else (
            "campaign-A" if not any(x.startswith("b-") for x in files) else "mixed")
    if len(set(said.values())) != 1:
        fail(f"a mixed output set in {folder}: {said}")
    return said["summary.json"]


def generations():
    return sorted(n for n in os.listdir(work) if n.startswith(".out.stage-") or n.startswith(".out.prev-"))


def wait_for(cond, p, what, timeout=120):
    t0 = time.monotonic()
    while not cond():
        if p.poll() is not None or time.monotonic() - t0 > timeout:
            fail(f"{what}: the run ended (exit {p.returncode}) or {timeout} s passed first")
        time.sleep(0.01)


def staged_complete():
    return any(os.path.exists(os.path.join(work, g, "summary.json")) for g in generations())


# Both campaigns analysed once (their caches are then warm: every later run takes about a second).
for camp in (camp_b, camp_a):
    p = run(["analyze", camp, "-o", out])
    if p.returncode != 0:
        fail(f"analyze {camp}: exit {p.returncode}: {p.stderr}")
if writer(out) != "campaign-A":
    fail("the second run's set is not A's")
print("ok the two campaigns' sets are told apart; the last one is A's")

# 1. SIGTERM before the switch: all old, "outputs unchanged", nothing left; a note survives.
p = start(camp_b, "20000")
wait_for(staged_complete, p, "staging before the switch")
note = os.path.join(out, "notes.txt")
open(note, "w").write("mine\n")  # written during the run: the switch must keep it
p.send_signal(signal.SIGTERM)
_, err = p.communicate(timeout=60)
if p.returncode != -signal.SIGTERM or "outputs unchanged" not in err or "complete" in err:
    fail(f"SIGTERM before the switch: exit {p.returncode}, stderr {err!r}")
if writer(out) != "campaign-A" or generations():
    fail(f"SIGTERM before the switch: set {writer(out)}, left {generations()}")
print("ok SIGTERM before the switch: all old;", err.strip())

# 2. SIGTERM after the switch: all new, "new outputs complete"; the note was carried over.
p = start(camp_b, "0,20000")
wait_for(lambda: json.load(open(os.path.join(out, "summary.json")))["campaign"]["name"] == "campaign-B",
         p, "the switch")
p.send_signal(signal.SIGTERM)
_, err = p.communicate(timeout=60)
if p.returncode != -signal.SIGTERM or "new outputs complete" not in err or "unchanged" in err:
    fail(f"SIGTERM after the switch: exit {p.returncode}, stderr {err!r}")
if writer(out) != "campaign-B":
    fail("SIGTERM after the switch: the set is not all new")
if open(note).read() != "mine\n":
    fail("the user's note in the output folder was lost")
left = generations()
if not left:
    fail("SIGTERM after the switch left no previous generation to test the clean-up with")
print("ok SIGTERM after the switch: all new, note kept;", err.strip())

# 3. SIGKILL before the switch; the next run cleans both the old generation and this one up.
p = start(camp_a, "20000")
wait_for(staged_complete, p, "staging before the switch (SIGKILL)")
p.send_signal(signal.SIGKILL)
p.communicate(timeout=60)
if writer(out) != "campaign-B":
    fail("SIGKILL before the switch changed the set")
q = run(["analyze", camp_a, "-o", out])
if q.returncode != 0 or generations() or writer(out) != "campaign-A":
    fail(f"the run after SIGKILL: exit {q.returncode}, left {generations()}: {q.stderr}")
if open(note).read() != "mine\n" or not os.path.isdir(os.path.join(out, "cache")):
    fail("the note or cache/ did not survive the generations")
print("ok SIGKILL before the switch: all old; the next run removed", left, "and the dead run's")

# 4. Concurrent runs into one folder.
refused = 0
for pair in range(12):
    pa, pb = start(camp_a), start(camp_b)
    results = [(pa, pa.communicate(timeout=300)[1]), (pb, pb.communicate(timeout=300)[1])]
    wrote = []
    for (me, err), (other, _) in (results, results[::-1]):
        if me.returncode == 0:
            wrote.append(me)
        elif me.returncode == 2 and f"another roughvib run (pid {other.pid})" in err:
            refused += 1
        else:
            fail(f"pair {pair}: exit {me.returncode}: {err!r}")
    if not wrote:
        fail(f"pair {pair}: neither run wrote")
    writer(out)  # consistent
    if generations():
        fail(f"pair {pair}: left {generations()}")
print(f"ok 12 concurrent pairs: every set consistent; {refused} run(s) refused naming the other's pid")


# 5. Output locations in roughvib's words.
def expect_refused(args, path, cause):
    p = run(args)
    text = p.stdout + p.stderr
    if p.returncode != 2 or "internal error" in text or path not in p.stderr or not re.search(cause, p.stderr):
        fail(f"{args}: exit {p.returncode}, expected 2 naming {path} and /{cause}/: {p.stderr!r}")
    return p.stderr.strip()


a_file = os.path.join(work, "a-file")
open(a_file, "w").write("x")
dangling = os.path.join(work, "dangling")
os.symlink(os.path.join(work, "nowhere"), dangling)
record = os.path.join(camp_a, "rec-02-F0.37N-v16ms.csv")
scene = os.path.join(src, "examples", "scenes", "ball-ideal.json")


def commands(base):
    return [["analyze", camp_a, "-o", base + "/out"], ["import", record, "-o", base + "/out.h5"],
            ["spectrum", record, "-o", base + "/out.csv"],
            ["simulate", scene, "-o", base + "/out.csv"], ["synth", "-o", base + "/out"]]


for base, cause in ((a_file, "is a file, not a folder"), (dangling, "dangling symlink")):
    for args in commands(base):
        msg = expect_refused(args, base, cause)
    print(f"ok -o under {os.path.basename(base)}: exit 2 for 5 commands, e.g.", msg)
msg = expect_refused(["analyze", camp_a, "-o", dangling], dangling, "dangling symlink")
print("ok analyze -o DANGLING:", msg)

ro = os.path.join(work, "read-only")
os.makedirs(ro)
mounted = os.geteuid() == 0 and subprocess.run(
    ["mount", "-t", "tmpfs", "-o", "ro,size=1m", "tmpfs", ro], capture_output=True).returncode == 0
try:
    if mounted:
        cause = "read-only file system"
    elif os.geteuid() != 0:
        os.chmod(ro, 0o555)
        cause = "no permission to write"
    else:
        cause = None
        print("skip the read-only output folder: root without the right to mount")
    if cause:
        for args in commands(ro):
            msg = expect_refused(args, ro, cause)
        print("ok -o on a read-only folder: exit 2 for 5 commands, e.g.", msg)
finally:
    if mounted:
        subprocess.run(["umount", ro])

# 6. The default analysis folder as a symlink to another campaign's outputs.
before = {n: hashlib.sha256(open(os.path.join(out, n), "rb").read()).hexdigest() for n in names}
link = os.path.join(camp_b, "analysis")
os.symlink(out, link)
p = run(["analyze", camp_b])
if p.returncode != 2 or "symlink" not in p.stderr or "-o " + link not in p.stderr:
    fail(f"analyze with a symlinked analysis folder: exit {p.returncode}: {p.stderr!r}")
after = {n: hashlib.sha256(open(os.path.join(out, n), "rb").read()).hexdigest() for n in names}
if after != before:
    fail("the refused run changed the other campaign's outputs")
print("ok a symlinked default analysis folder is refused:", p.stderr.strip())
p = run(["analyze", camp_b, "-o", link])
if p.returncode != 0 or not os.path.islink(link) or writer(out) != "campaign-B":
    fail(f"analyze -o LINK: exit {p.returncode}, link kept {os.path.islink(link)}: {p.stderr}")
print("ok -o naming the link writes through it; the link stays a link")
