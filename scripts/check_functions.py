#!/usr/bin/env python3
"""No function in src/ is longer than a limit (ctest repo.functions: 150 lines, issue 26).

usage: scripts/check_functions.py [--limit N] [--list N] [PATH ...]   (default: src, limit 150)

A function's length is the lines from its opening brace's line to its closing brace's line, the
way clang-tidy's readability-function-size counts them ("lines including whitespace and
comments"); lambdas and local classes count towards the function around them. The parse is a
brace matcher over the source with comments, strings and character literals removed, which is
enough for this codebase (checked against clang-tidy: scripts/check_functions.py --list 60 and
`clang-tidy --checks=-*,readability-function-size` name the same functions with the same
lengths). It reads files only: about a second for src/. --list N prints every function of at
least N lines, longest first. Exit status 1 when a function is over the limit.
"""
import argparse
import os
import re
import sys

KEYWORD_BLOCKS = ("if", "for", "while", "switch", "catch", "do", "else", "try")


def strip(text):
    """Comments, string and character literals blanked, newlines kept (line numbers stay)."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append("\n" * text.count("\n", i, j))
            i = j
        elif c == "R" and text.startswith('R"', i) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            m = re.match(r'R"([^()\\ ]{0,16})\(', text[i:])
            if not m:
                out.append(c)
                i += 1
                continue
            end = ")" + m.group(1) + '"'
            j = text.find(end, i + m.end())
            j = n if j < 0 else j + len(end)
            out.append('""' + "\n" * text.count("\n", i, j))
            i = j
        elif c in "\"'":
            if c == "'" and i > 0 and text[i - 1].isalnum() and i + 1 < n and text[i + 1].isalnum():
                out.append(" ")  # digit separator: 1'000'000
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            out.append(c + c)
            i = j + 1
        elif c == "#" and (i == 0 or text[i - 1] == "\n"):  # preprocessor line (with continuations)
            j = i
            while True:
                k = text.find("\n", j)
                if k < 0:
                    k = n
                    break
                if text[k - 1] != "\\":
                    break
                j = k + 1
            out.append("\n" * text.count("\n", i, k))
            i = k
        else:
            out.append(c)
            i += 1
    return "".join(out)


def kind_of(head):
    """What a '{' opens, from the text since the previous ';', '{' or '}' at the same level."""
    h = " ".join(head.split())
    if re.search(r"\bnamespace\b", h) or h.startswith('extern ""'):
        return "namespace"
    if re.match(r"^(template\s*<.*>\s*)?(class|struct|union|enum)\b", h) and "(" not in h.split("{")[0]:
        return "class"
    # a function: a parameter list, then qualifiers, a trailing return type, or a constructor's
    # initializer list
    if re.search(r"\)\s*(const|noexcept(\s*\(.*\))?|override|final|mutable|&|&&|\s|->\s*[\w:<>,\s*&]+)*$", h):
        name = re.search(r"([~\w:]+|operator\S+)\s*\(", h)
        if name and name.group(1).split("::")[-1] not in KEYWORD_BLOCKS:
            return "function"
    if re.search(r"\)\s*:\s*\w", h) and re.search(r"\w\s*\(", h):  # Class::Class(...) : a_(..), b_(..)
        return "function"
    return "other"


def functions(path):
    text = strip(open(path, encoding="utf-8", errors="replace").read())
    stack = []  # (kind, line, name)
    head_start = 0
    line = 1
    found = []
    i = 0
    n = len(text)
    in_function = 0
    init_list_depth = None
    while i < n:
        c = text[i]
        if c == "\n":
            line += 1
        elif c == "{":
            head = text[head_start:i]
            if in_function:
                stack.append(("block", line, ""))
            else:
                k = kind_of(head)
                # brace initializers inside a constructor's initializer list: a_{1}, b_{2}
                if k == "other" and re.search(r"\)\s*:\s*[\w:]", " ".join(head.split())) and re.search(r"[\w>]\s*$", head):
                    stack.append(("init", line, ""))
                    i += 1
                    continue
                if k == "function":
                    m = re.search(r"([~\w:]+|operator\S+)\s*\(", " ".join(head.split()))
                    stack.append(("function", line, m.group(1) if m else "?"))
                    in_function += 1
                else:
                    stack.append((k, line, ""))
            head_start = i + 1
        elif c == "}":
            if stack:
                k, start, name = stack.pop()
                if k == "function":
                    in_function -= 1
                    found.append((line - start, path, start, name))
                if k != "init":
                    head_start = i + 1
            else:
                head_start = i + 1
        elif c == ";" and not in_function:
            # a ';' inside parentheses (a for header) does not end the head
            head_start = i + 1
        i += 1
    return found


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("paths", nargs="*", default=["src"])
    ap.add_argument("--limit", type=int, default=150)
    ap.add_argument("--list", type=int, default=None, metavar="N")
    a = ap.parse_args()
    found = []
    for top in a.paths:
        for dp, _, fns in os.walk(top):
            for f in sorted(fns):
                if f.endswith((".h", ".hpp", ".cpp", ".cc")):
                    found += functions(os.path.join(dp, f))
    found.sort(reverse=True)
    if a.list is not None:
        for length, path, start, name in found:
            if length >= a.list:
                print(f"{length:5d}  {path}:{start}  {name}")
        return 0
    over = [x for x in found if x[0] > a.limit]
    for length, path, start, name in over:
        print(f"{path}:{start}: function {name} is {length} lines (limit {a.limit}): split it")
    print(f"{len(found)} functions read, {len(over)} over {a.limit} lines; the longest: "
          f"{found[0][0] if found else 0} lines ({found[0][3] if found else '-'})")
    return 1 if over else 0


if __name__ == "__main__":
    sys.exit(main())
