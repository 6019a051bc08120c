#!/usr/bin/env python3
"""Issue 34: a failed HDF5 write (a full disk, a file-size limit) ends in exit 2 with one line
naming the output file and the cause; the previous output survives byte for byte and no
temporary is left. Before, `import`, `spectrum` and `analyze` printed their message and then died
of SIGSEGV (rc 139): libhdf5 1.10's failed H5Fclose left a freed file that its exit handler closed
again (src/io/internal/hdf5_write.h says how the writers avoid it).

usage: full_disk_test.py ROUGHVIB SOURCE_DIR WORKDIR
1. RLIMIT_FSIZE (no root needed), SIGXFSZ at its default (subprocess restores it): roughvib
   itself ignores it (src/cli/main.cpp), so the write fails with EFBIG instead of the kernel
   killing the process: the message says "file size limit".
2. A 3 MiB tmpfs as the output folder, when running as root and mount is allowed (else skipped
   with a message): the message says "No space left on device".
"""
import hashlib
import os
import resource
import shutil
import subprocess
import sys

roughvib, src, work = sys.argv[1], sys.argv[2], sys.argv[3]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
failures = []


def digest(folder):
    return {n: hashlib.sha256(open(os.path.join(folder, n), "rb").read()).hexdigest()
            for n in sorted(os.listdir(folder)) if os.path.isfile(os.path.join(folder, n))}


def run(args, limit=None, timeout=600):
    def pre():
        # SIGXFSZ left at the default subprocess restores (restore_signals): roughvib must
        # ignore it itself, as under a shell's `ulimit -f`.
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
    return subprocess.run([roughvib] + args, capture_output=True, text=True, timeout=timeout,
                          preexec_fn=pre if limit else None)


def expect_clean_failure(label, p, folder, before, names, cause):
    """Exit 2, one line naming one of `names` (the outputs in `folder`) and `cause`; `folder`
    as it was (`before`: its digest) with no temporaries."""
    lines = p.stderr.strip().splitlines()
    if p.returncode != 2:
        failures.append(f"{label}: exit {p.returncode} (expected 2): {p.stderr[-400:]!r}")
        return
    if len(lines) != 1 or not lines[0].startswith("roughvib: error: "):
        failures.append(f"{label}: not one error line: {p.stderr[-400:]!r}")
        return
    line = lines[0]
    if not any(os.path.join(folder, n) in line for n in names) or ".tmp" in line:
        failures.append(f"{label}: the message does not name the output ({names}): {line!r}")
    if cause not in line:
        failures.append(f"{label}: the message does not give the cause {cause!r}: {line!r}")
    after = digest(folder)
    if after != before:
        changed = sorted(n for n in set(before) | set(after) if before.get(n) != after.get(n))
        failures.append(f"{label}: the output folder changed (temporaries or replaced files): {changed}")
    else:
        print(f"ok {label}: {line[:220]}")


# Inputs: a CSV of 10^6 samples (its record is about 7 MB deflated: noise does not compress) and
# its record, for `spectrum` (500,001 bins: 8 MB of doubles).
csv = os.path.join(work, "long.csv")
with open(csv, "w") as f:
    f.write("# rate_Hz: 100000\ngap [um]\n")
    f.writelines(f"{((k * 7919) % 10007) / 100.0:.2f}\n" for k in range(1_000_000))
record = os.path.join(work, "long.h5")
p = run(["import", csv, "-o", record])
if p.returncode != 0:
    print(f"FAIL: import without a limit: exit {p.returncode}: {p.stderr}")
    sys.exit(1)
camp = os.path.join(work, "campaign")
shutil.copytree(os.path.join(src, "examples", "campaign-sp400"), camp,
                ignore=shutil.ignore_patterns("analysis", "cache"))
ref = os.path.join(work, "analysis-ref")  # a complete output set, the "previous" one
p = run(["analyze", camp, "-o", ref, "--no-cache"])
if p.returncode != 0:
    print(f"FAIL: analyze without a limit: exit {p.returncode}: {p.stderr}")
    sys.exit(1)
set_names = sorted(digest(ref))


def fresh(folder):
    """`folder` with an old import output, an old spectrum and the previous analyze set."""
    os.makedirs(folder, exist_ok=True)
    for n in ("old.h5", "spectrum.h5"):
        with open(os.path.join(folder, n), "wb") as f:
            f.write(b"the previous output of " + n.encode())
    out = os.path.join(folder, "analysis")
    try:
        shutil.copytree(ref, out)
    except OSError as e:  # the set grew past the tmpfs: the analyze case is skipped there
        print(f"skip analyze in {folder}: the previous set does not fit ({e})")
        shutil.rmtree(out, ignore_errors=True)
        return None
    return out


def cases(folder, out):
    return [
        ("import", ["import", csv, "-o", os.path.join(folder, "old.h5")], folder, ["old.h5"]),
        ("spectrum", ["spectrum", record, "-o", os.path.join(folder, "spectrum.h5")], folder,
         ["spectrum.h5"]),
        ("analyze", ["analyze", camp, "-o", out, "--no-cache"], out, set_names),
    ][:3 if out else 2]


# 1. The file-size limit: 1 MB for import and spectrum (their outputs: about 7 and 8 MB); for
# analyze half of results.h5 (about 350 kB), above series.csv and peaks.csv (1 and 21 kB), which
# are written before it, so that the HDF5 write is the one that fails.
limited = os.path.join(work, "limited")
out = fresh(limited)
h5 = os.path.getsize(os.path.join(ref, "results.h5"))
for label, args, folder, names in cases(limited, out):
    limit = h5 // 2 if label == "analyze" else 1 << 20
    before = digest(folder)
    expect_clean_failure(f"{label} under RLIMIT_FSIZE {limit}", run(args, limit), folder, before,
                         names, "file size limit")

# 2. A 3 MiB tmpfs holding the previous outputs (the analyze set is 2.9 MiB: its new temporaries
# do not fit beside it; the record and the spectrum do not fit at all).
mnt = os.path.join(work, "tmpfs")
os.makedirs(mnt)
mounted = False
if os.geteuid() == 0:
    m = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=3m", "tmpfs", mnt], capture_output=True, text=True)
    mounted = m.returncode == 0
    if not mounted:
        print("skip the tmpfs cases: mount failed:", m.stderr.strip())
else:
    print("skip the tmpfs cases: not root (mount needs it); RLIMIT_FSIZE above stands in")
if mounted:
    try:
        out = fresh(mnt)
        for label, args, folder, names in cases(mnt, out):
            before = digest(folder)
            expect_clean_failure(f"{label} on a full 3 MiB tmpfs", run(args), folder, before, names,
                                 "No space left on device")
    finally:
        subprocess.run(["umount", mnt])

if failures:
    print("FAIL:\n  " + "\n  ".join(failures))
    sys.exit(1)
