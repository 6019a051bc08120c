#!/usr/bin/env python3
"""Lemke's method in exact rational arithmetic (fractions.Fraction): the reference pivot path.

Covering vector e, lexicographic ratio test on [x | B^-1], z0 leaves as soon as it ties (the rules
of src/sim/lcp.cpp). With exact arithmetic there is no tolerance to choose, so its pivot counts
are the ground truth for the floating-point solver; sim_lcp_tests compares against the table it
prints (kExactPivots in siconos_lcp_test.cpp). Counts include the first pivot (z0 entering).

usage: /usr/bin/python3 tests/sim/exact_lemke.py FILE.dat...   (Siconos .dat, dense or block)
Slow for large problems (lcp_tobenna: about a minute).
"""
import sys
from fractions import Fraction as F


def read_dat(path):
    tok = open(path).read().split()
    n, storage = int(tok[0]), int(tok[1])
    M = [[F(0)] * n for _ in range(n)]
    if storage == 0:
        p = 6
        for j in range(n):  # column-major
            for i in range(n):
                M[i][j] = F(tok[p])
                p += 1
    else:
        p = 4
        nb, br, bc = int(tok[p]), int(tok[p + 1]), int(tok[p + 2])
        p += 3
        row_end = [int(t) for t in tok[p:p + br]]
        p += br
        col_end = [int(t) for t in tok[p:p + bc]]
        p += bc + 2
        row_ptr = [int(t) for t in tok[p:p + br + 1]]
        p += br + 1
        block_col = [int(t) for t in tok[p:p + nb]]
        p += nb
        for r in range(br):
            r0, r1 = (0 if r == 0 else row_end[r - 1]), row_end[r]
            for b in range(row_ptr[r], row_ptr[r + 1]):
                p += 1  # block number
                c = block_col[b]
                c0, c1 = (0 if c == 0 else col_end[c - 1]), col_end[c]
                for j in range(c0, c1):
                    for i in range(r0, r1):
                        M[i][j] = F(tok[p])
                        p += 1
    q = [F(tok[p + i]) for i in range(n)]
    return n, M, q


def lemke(n, M, q, max_pivots=100000):
    """Returns (status, pivots, z) with status 'solved' | 'ray' | 'max-pivots'."""
    if min(q) >= 0:
        return "solved", 0, [F(0)] * n
    Z0 = 2 * n
    binv = [[F(int(i == j)) for j in range(n)] for i in range(n)]
    x = q[:]
    basis = list(range(n))

    def column(v):  # of A = [I | -M | -e]
        if v < n:
            return [F(int(i == v)) for i in range(n)]
        if v == Z0:
            return [F(-1)] * n
        return [-M[i][v - n] for i in range(n)]

    def pivot(r, col, entering):
        piv = col[r]
        row_r = [b / piv for b in binv[r]]
        x_r = x[r] / piv
        for i in range(n):
            if i != r and col[i] != 0:
                c = col[i]
                binv[i] = [binv[i][k] - c * row_r[k] for k in range(n)]
                x[i] -= c * x_r
        binv[r], x[r] = row_r, x_r
        left, basis[r] = basis[r], entering
        return left

    def lexkey(i, c):
        return [x[i] / c] + [binv[i][k] / c for k in range(n)]

    r = min(range(n), key=lambda i: [q[i]] + [F(int(i == k)) for k in range(n)])
    left = pivot(r, [F(-1)] * n, Z0)
    pivots = 1
    while pivots < max_pivots:
        entering = left + n if left < n else left - n
        a = column(entering)
        col = [sum(binv[i][k] * a[k] for k in range(n) if a[k] != 0) for i in range(n)]
        cand = [i for i in range(n) if col[i] > 0]
        if not cand:
            return "ray", pivots, None
        theta = min(x[i] / col[i] for i in cand)
        rz = basis.index(Z0) if Z0 in basis else -1
        if rz in cand and x[rz] / col[rz] == theta:
            r = rz
        else:
            r = min(cand, key=lambda i: lexkey(i, col[i]))
        left = pivot(r, col, entering)
        pivots += 1
        if left == Z0:
            z = [F(0)] * n
            for i, v in enumerate(basis):
                if n <= v < 2 * n:
                    z[v - n] = x[i]
            return "solved", pivots, z
    return "max-pivots", pivots, None


if __name__ == "__main__":
    for path in sys.argv[1:]:
        n, M, q = read_dat(path)
        status, pivots, _ = lemke(n, M, q)
        print(f"{path.split('/')[-1]} {status} {pivots}", flush=True)
