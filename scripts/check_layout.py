#!/usr/bin/env python3
"""Checks the two layout rules a compiler does not: run from the repository root (ctest: repo.layout).

1. Dependencies point one way. src/CMakeLists.txt states the order
       cli -> report -> campaign -> study -> fit, sim, signal -> io -> model -> common
   A file in src/A/ may include "B/..." only for B == A or B to the right of A; fit, sim and signal
   are peers and do not include one another. No file outside src/A/ includes "A/internal/...".
2. One citation style for the paper's equations: `Eq. (40)`, `Eqs. (21)-(28)`, never `Eq. 40`
   (a grep for one spelling would miss the other), in sources, tests, docs and examples. A line
   that quotes the old spelling on purpose says "old style".
Prints every violation with file and line; exit status 1 if there is any.
"""
import os
import re
import sys

ORDER = [["cli"], ["report"], ["campaign"], ["study"], ["fit", "sim", "signal"], ["io"], ["model"], ["common"]]
RANK = {m: i for i, group in enumerate(ORDER) for m in group}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([a-z_]+)/([^"]*)"')
CITATION = re.compile(r"\bEqs?\.\s*\d")
TEXT_DIRS = ["src", "tests", "bench", "data_schema", "examples", "fits", "scripts", ".ci"]
TEXT_EXT = (".h", ".hpp", ".cpp", ".c", ".py", ".md", ".json", ".txt", ".sh", ".cmake", ".in", "")
SELF = os.path.join("scripts", "check_layout.py")

problems = []


def text_files():
    yield "README.md"
    yield "CMakeLists.txt"
    for top in TEXT_DIRS:
        for dp, dns, fns in os.walk(top):
            dns[:] = [d for d in dns if not d.startswith(".") or d == ".ci"]
            for f in fns:
                if f.endswith(TEXT_EXT) and os.path.getsize(os.path.join(dp, f)) < 2_000_000:
                    yield os.path.join(dp, f)


for dp, _, fns in os.walk("src"):
    module = dp.split(os.sep)[1] if os.sep in dp else None
    if module not in RANK:
        continue
    for f in fns:
        path = os.path.join(dp, f)
        if not f.endswith((".h", ".cpp")):
            continue
        with open(path, encoding="utf-8") as fh:
            for n, line in enumerate(fh, 1):
                m = INCLUDE.match(line)
                if not m or m.group(1) not in RANK:
                    continue
                dep, rest = m.group(1), m.group(2)
                if dep != module and RANK[dep] <= RANK[module]:
                    problems.append(f"{path}:{n}: {module} includes {dep}/{rest}, which is not below it "
                                    f"(order: {' -> '.join(', '.join(g) for g in ORDER)})")
                if dep != module and rest.startswith("internal/"):
                    problems.append(f"{path}:{n}: includes {dep}/{rest}, internal to {dep}")

for path in text_files():
    if path == SELF:
        continue
    try:
        with open(path, encoding="utf-8") as fh:
            lines = fh.readlines()
    except (UnicodeDecodeError, OSError):
        continue
    for n, line in enumerate(lines, 1):
        if "old style" in line:
            continue
        for m in CITATION.finditer(line):
            problems.append(f"{path}:{n}: equation cited as '{line[m.start():m.start() + 12].strip()}'; "
                            "write Eq. (N) / Eqs. (N)-(M)")

for p in problems:
    print(p)
print(f"{len(problems)} layout problem(s)" if problems else "layout: dependencies one way, citations Eq. (N)")
sys.exit(1 if problems else 0)
