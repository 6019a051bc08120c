#!/usr/bin/env python3
"""Mutation run over every file roughvib imports (issue 17): damaged copies of the peer files and
the shipped records, each read by `roughvib info --json` under a time limit, classified.

usage: mutation_run.py ROUGHVIB [--peers DIR] [--records DIR ...] [--per-file N] [--seed S]
                       [--timeout-s T] [--workdir DIR] [--max-file-bytes B] [--keep] [--jobs N]

Mutations (deterministic: file k, mutant j uses random.Random(f"{seed}:{name}:{j}")): truncation,
byte and bit flips, "interesting" 1/2/4/8-byte values (0, -1, 0x7f.., 0x80.., 1), zeroed and
duplicated blocks, all at random offsets; and format-aware ones: the same damage confined to the
file's header (its first 1 KiB: TDMS lead-in, RIFF fmt, MAT header, MDF ID/HD, HDF5 superblock,
text headers) or to the 64 bytes after a structure's signature (HDF5 OHDR/TREE/HEAP/GCOL/SNOD/
BTHD/FRHP..., TDMS "TDSm" lead-ins, MDF4 "##XX" blocks, RIFF chunk ids), and damage inside a zlib
stream (MAT v5 compressed elements, MDF ##DZ, deflated HDF5 chunks), which is inflated, damaged
and deflated again, the MAT element's size updated so the damage reaches the inflated bytes.
Each mutant is one of:
  clean-error      exit 2 with one line on stderr naming the file
  import           exit 0 and a plausible record: channels, finite positive rates
  implausible      exit 0 but a channel without a finite positive rate, or no channels
  crash            killed by a signal (SIGSEGV, SIGABRT, ...), or a sanitizer report
  hang             still running at the time limit
  unclear          any other exit code, or an error of several lines / a library stack, or in a
                   library's words (LIBRARY_WORDS: libsndfile's "Internal error", json.exception)
The run prints the counts and every crash, hang, implausible or unclear mutant with the command
that reproduces it, and exits 1 if there is any. The short form runs in ctest
(`io.mutation_run_short`); the long form (5,000 mutants) is in the README.
"""
import argparse
import concurrent.futures
import json
import os
import random
import re
import shutil
import subprocess
import sys
import zlib

INTERESTING = [b"\x00", b"\xff", b"\x7f", b"\x80", b"\x01",
               b"\x00\x00", b"\xff\xff", b"\xff\x7f", b"\x00\x80",
               b"\x00\x00\x00\x00", b"\xff\xff\xff\xff", b"\xff\xff\xff\x7f", b"\x00\x00\x00\x80",
               b"\x01\x00\x00\x00", b"\xfe\xff\xff\xff",
               b"\x00" * 8, b"\xff" * 8, b"\xff\xff\xff\xff\xff\xff\xef\x7f", b"\x00\x00\x00\x00\x00\x00\xf0\x7f"]
EXTENSIONS = (".csv", ".txt", ".lvm", ".uff", ".unv", ".tdms", ".mat", ".wav", ".mf4", ".mdf", ".dat", ".h5",
              ".hdf5", ".w64", ".rf64", ".aiff", ".flac")

# A one-line message still not in roughvib's words: a library's own (libsndfile's "Internal error :
# SF_INFO struct incomplete." for a rate field >= 2^31, issue 34), nlohmann::json's or
# std::filesystem's exception text, an internal error.
LIBRARY_WORDS = ("Internal error", "internal error", "json.exception", "filesystem error", "SF_INFO")


SIGNATURES = [b"OHDR", b"OCHK", b"TREE", b"HEAP", b"GCOL", b"SNOD", b"BTHD", b"BTIN", b"BTLF", b"FRHP", b"FHDB",
              b"FHIB", b"FSHD", b"FSSE", b"SMTB", b"SMLI", b"TDSm", b"TDSh", b"fmt ", b"data", b"LIST", b"ds64"]


def damage(b: bytearray, lo: int, hi: int, rng: random.Random):
    """One random damage inside b[lo:hi] (in place): bytes, bits or an interesting value."""
    if hi <= lo:
        return "nothing"
    kind = rng.choice(["flip-bytes", "flip-bits", "interesting"])
    if kind == "flip-bytes":
        offs = sorted(rng.randrange(lo, hi) for _ in range(rng.randint(1, 4)))
        for o in offs:
            b[o] = rng.randrange(256)
        return f"random bytes at {offs}"
    if kind == "flip-bits":
        offs = sorted(rng.randrange(lo, hi) for _ in range(rng.randint(1, 4)))
        for o in offs:
            b[o] ^= 1 << rng.randrange(8)
        return f"bit flips at {offs}"
    v = rng.choice(INTERESTING)
    o = rng.randrange(lo, max(lo + 1, hi - len(v)))
    b[o:o + len(v)] = v[:len(b) - o]
    return f"value {v.hex()} at {o}"


_STREAMS = {}


def zlib_streams(data: bytes):
    """(offset, compressed length, inflated bytes) of the first 64 zlib streams that inflate
    cleanly to 16 bytes or more (memoized per file content)."""
    key = hash(data)
    if key in _STREAMS:
        return _STREAMS[key]
    out = []
    for m in re.finditer(rb"\x78[\x01\x5e\x9c\xda]", data):
        o = m.start()
        d = zlib.decompressobj()
        try:
            raw = d.decompress(data[o:])
        except zlib.error:
            continue
        if d.eof and len(raw) >= 16:
            out.append((o, len(data) - o - len(d.unused_data), raw))
        if len(out) >= 64:
            break
    _STREAMS.clear()
    _STREAMS[key] = out
    return out


def mutate(data: bytes, rng: random.Random):
    b = bytearray(data)
    n = len(b)
    kind = rng.choice(["truncate", "flip-bytes", "flip-bits", "interesting", "zero-block", "dup-block",
                       "header", "structure", "zlib"])
    if kind == "header":
        return bytes(b), "in the header: " + damage(b, 0, min(n, 1024), rng)
    if kind == "structure":
        sites = [m.start() for sig in SIGNATURES for m in re.finditer(re.escape(sig), data)]
        sites += [m.start() for m in re.finditer(rb"##[A-Z][A-Z]", data)]  # MDF4 blocks
        if sites:
            at = rng.choice(sorted(sites))
            return bytes(b), f"after the signature {bytes(data[at:at + 4])!r} at {at}: " + \
                damage(b, at, min(n, at + 64), rng)
        kind = "interesting"
    if kind == "zlib":
        streams = zlib_streams(data)
        if streams:
            o, clen, raw = rng.choice(streams)
            r = bytearray(raw)
            how = damage(r, 0, len(r), rng)
            packed = zlib.compress(bytes(r), 9)
            mat = o >= 8 and int.from_bytes(data[o - 8:o - 4], "little") == 15 and \
                int.from_bytes(data[o - 4:o], "little") == clen
            if mat:  # MAT v5: the compressed element's tag (type 15, size) sits before the stream
                b[o:o + clen] = packed
                b[o - 4:o] = len(packed).to_bytes(4, "little")
                return bytes(b), f"inside the zlib stream at {o} ({clen} bytes): " + how
            if len(packed) <= clen:  # elsewhere offsets must hold: padded with zeros to its length
                b[o:o + clen] = packed + bytes(clen - len(packed))
                if o >= 48 and data[o - 48:o - 44] == b"##DZ":  # MDF4 DZ: dz_data_length
                    b[o - 8:o] = len(packed).to_bytes(8, "little")
                return bytes(b), f"inside the zlib stream at {o} ({clen} bytes): " + how
        kind = "flip-bits"
    if kind == "truncate":
        cut = rng.randrange(0, max(1, n))
        return bytes(b[:cut]), f"truncate to {cut} bytes"
    if kind == "flip-bytes":
        offs = sorted(rng.randrange(n) for _ in range(rng.randint(1, 8)))
        for o in offs:
            b[o] = rng.randrange(256)
        return bytes(b), f"random bytes at {offs}"
    if kind == "flip-bits":
        offs = sorted(rng.randrange(n) for _ in range(rng.randint(1, 8)))
        for o in offs:
            b[o] ^= 1 << rng.randrange(8)
        return bytes(b), f"bit flips at {offs}"
    if kind == "interesting":
        v = rng.choice(INTERESTING)
        o = rng.randrange(max(1, n - len(v)))
        b[o:o + len(v)] = v
        return bytes(b), f"value {v.hex()} at {o}"
    size = rng.choice([4, 16, 64, 512, 4096])
    o = rng.randrange(max(1, n - size))
    if kind == "zero-block":
        b[o:o + size] = bytes(min(size, n - o))
        return bytes(b), f"zero block {o}+{size}"
    blk = bytes(b[o:o + size])
    return bytes(b[:o] + blk + b[o:]), f"duplicate block {o}+{size}"


def classify(roughvib, path, timeout_s):
    cmd = [roughvib, "info", path, "--json"]
    # Leaks are not this run's subject (libmatio and libhdf5 keep memory on error paths); and an
    # allocation no machine can serve returns null as glibc's malloc does, instead of ASan's
    # abort (libhdf5 asks for 128 GiB from a damaged size and handles the null).
    env = dict(os.environ, ASAN_OPTIONS=os.environ.get("ASAN_OPTIONS", "detect_leaks=0:allocator_may_return_null=1"))
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout_s, errors="replace", env=env)
    except subprocess.TimeoutExpired:
        return "hang", f"still running after {timeout_s} s"
    if p.returncode < 0:
        return "crash", f"signal {-p.returncode}"
    # A sanitizer build (cmake -DROUGHVIB_SANITIZE=address,undefined) reports and exits 1.
    for marker in ("ERROR: AddressSanitizer", "runtime error:", "ERROR: LeakSanitizer"):
        if marker in p.stderr:
            at = p.stderr.index(marker)
            return "crash", "sanitizer: " + " ".join(p.stderr[at:at + 300].split())
    lines = p.stderr.strip().splitlines()
    if p.returncode == 2:
        if len(lines) == 1 and lines[0].startswith("roughvib: error: ") and "HDF5-DIAG" not in p.stderr \
                and "#000" not in p.stderr and not any(w in lines[0] for w in LIBRARY_WORDS):
            return "clean-error", lines[0][:200]
        return "unclear", p.stderr[:300]
    if p.returncode != 0:
        return "unclear", f"exit {p.returncode}: {p.stderr[:300]}"
    try:
        j = json.loads(p.stdout)
    except json.JSONDecodeError as e:
        return "implausible", f"exit 0 but the JSON does not parse: {e}"
    chans = j.get("channels") or []
    if not chans:
        return "implausible", "exit 0 with no channels"
    for c in chans:
        r = c.get("rate_Hz")
        if not isinstance(r, (int, float)) or not (r > 0) or r != r or r == float("inf"):
            return "implausible", f"channel {c.get('name')!r}: rate_Hz = {r}"
    return "import", f"{len(chans)} channel(s)"


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("roughvib")
    ap.add_argument("--peers", default=os.path.join(here, "..", "..", "shared", "data", "peers"))
    ap.add_argument("--records", nargs="*", default=[os.path.join(here, "..", "examples", "campaign-sp400")])
    ap.add_argument("--per-file", type=int, default=40)
    ap.add_argument("--seed", type=int, default=17)
    ap.add_argument("--timeout-s", type=float, default=20)
    ap.add_argument("--max-file-bytes", type=int, default=4 << 20)
    ap.add_argument("--max-files", type=int, default=0, help="0: all; else the first N in name order")
    ap.add_argument("--workdir", default="/tmp/roughvib-mutants")
    ap.add_argument("--keep", action="store_true", help="keep every mutant, not only the findings")
    ap.add_argument("--jobs", type=int, default=1, help="mutants read at once (processes)")
    a = ap.parse_args()
    files = []
    for root in [a.peers] + list(a.records):
        for dp, _, names in os.walk(root):
            for n in names:
                p = os.path.join(dp, n)
                if n.lower().endswith(EXTENSIONS) and 0 < os.path.getsize(p) <= a.max_file_bytes:
                    files.append(p)
    files.sort()
    if a.max_files:
        files = files[:a.max_files]
    if not files:
        print(f"skip: no input files under {a.peers} {a.records}")
        return 77
    shutil.rmtree(a.workdir, ignore_errors=True)
    os.makedirs(a.workdir)
    counts, findings = {}, []
    # Mutants of one file are read `--jobs` at a time (each is its own process); which mutant a
    # (file, j) is does not depend on the order, so the counts do not depend on --jobs.
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, a.jobs)) as pool:
        for k, src in enumerate(files):
            data = open(src, "rb").read()
            base, ext = os.path.splitext(os.path.basename(src))
            jobs = []
            for j in range(a.per_file):
                rng = random.Random(f"{a.seed}:{os.path.basename(src)}:{j}")
                mutant, how = mutate(data, rng)
                path = os.path.join(a.workdir, f"{base}-m{j}{ext}")
                with open(path, "wb") as f:
                    f.write(mutant)
                jobs.append((path, how, pool.submit(classify, a.roughvib, path, a.timeout_s)))
            for path, how, job in jobs:
                cls, detail = job.result()
                counts[cls] = counts.get(cls, 0) + 1
                if cls in ("crash", "hang", "implausible", "unclear"):
                    findings.append(f"{cls}: {path} ({os.path.relpath(src)}: {how}): {detail}")
                elif not a.keep:
                    os.remove(path)
            if sys.stderr.isatty():
                print(f"\r{k + 1}/{len(files)} files, {sum(counts.values())} mutants", end="", file=sys.stderr)
    if sys.stderr.isatty():
        print(file=sys.stderr)
    total = sum(counts.values())
    print(f"{total} mutants of {len(files)} files (seed {a.seed}, {a.per_file} each): " +
          ", ".join(f"{counts.get(c, 0)} {c}" for c in ("clean-error", "import", "implausible", "crash", "hang",
                                                      "unclear")))
    for f in findings:
        print("  " + f)
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
