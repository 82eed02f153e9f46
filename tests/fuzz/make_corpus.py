#!/usr/bin/env python3
"""Writes the seed corpus of fuzz_aml (tests/fuzz/corpus/seed-*) in the byte layout that
fuzz_aml.cpp documents: well-formed Laplacians that coarsen over several levels with every
cycle, interpolation and smoother, one mutated, one raw and one dense matrix. Crash
reproducers (crash-*) in the same directory are kept as regression inputs and left alone.

    /usr/bin/python3 tests/fuzz/make_corpus.py [corpus-dir]
"""
import os
import sys

THETA_025, EPSILON_036, TRUNC_DEFAULT, OMEGA_08 = 68, 24, 255, 104


def header(mode, nu1, nu2, max_levels, coarse_size, cycle, interp, smoother, second_pass, criterion, n,
           theta=THETA_025, epsilon=EPSILON_036):
    shape = cycle + 3 * interp + 9 * smoother + 36 * (0 if second_pass else 1) + 72 * criterion
    return bytes([mode, theta, epsilon, nu1 + 1, nu2 + 1, max_levels + 1, coarse_size + 3, shape, n,
                  TRUNC_DEFAULT, OMEGA_08])


def diag_code(off_sum, diag):
    """Code of diagonal_value(): the factor diag / off_sum (code 0 is exactly the sum)."""
    f = diag / off_sum
    if abs(f - 1.0) < 1e-12:
        return 0
    return max(1, min(223, round((f - 0.5) * 223 / 2)))


def structured_rows(n, neighbours, diag=4.0, coupling=160):  # code 160: a_ij = -1
    out = bytearray()
    for i in range(n):
        cols = neighbours(i)
        out.append(len(cols))
        for j in cols:
            out += bytes([(j - i - 1) % n, coupling])
        out.append(diag_code(float(len(cols)), diag))
    return bytes(out)


def grid(k):
    def nb(i):
        r, c = divmod(i, k)
        return [j for ok, j in ((c > 0, i - 1), (c < k - 1, i + 1), (r > 0, i - k), (r < k - 1, i + k)) if ok]
    return nb


def line(n):
    return lambda i: [j for j in (i - 1, i + 1) if 0 <= j < n]


def rhs(n):
    return bytes((7 * i) % 96 for i in range(n))


def seeds():
    yield "seed-grid8-V-standard-gs", header(0, 2, 2, 30, 8, 0, 0, 0, True, 0, 64) + \
        structured_rows(64, grid(8)) + rhs(64)
    yield "seed-line32-W-direct-gss", header(8, 1, 1, 30, 4, 1, 1, 1, True, 0, 32) + \
        structured_rows(32, line(32), diag=2.0) + rhs(32)
    yield "seed-grid8-F-extended-sgs", header(0, 1, 2, 30, 2, 2, 2, 2, False, 2, 64) + \
        structured_rows(64, grid(8)) + rhs(64)
    yield "seed-grid6-V-standard-jacobi", header(0, 3, 3, 4, 1, 0, 0, 3, True, 1, 36) + \
        structured_rows(36, grid(6), diag=4.5) + rhs(36)
    # A 1D Laplacian with two columns of a row swapped (unsorted), then a truncated value array.
    yield "seed-line16-mutated", header(1, 2, 2, 30, 4, 0, 0, 0, True, 0, 16) + \
        structured_rows(16, line(16), diag=2.0) + bytes([2, 3, 0, 3, 5, 1, 0, 0])
    # Raw arrays: 3 x 3, cumulative row pointers 0 2 3 5, columns 0 1 1 0 2, values 4 on the diagonal, -1 off it.
    yield "seed-raw3", header(2, 2, 2, 30, 1, 0, 0, 0, True, 0, 0) + \
        bytes([3 | 2 | 4, 3, 4, 0, 2, 1, 2, 5, 0, 1, 1, 0, 2, 159, 160, 159, 160, 159])
    # The paper's 5 x 5 example (Eqs. 12-16) as a dense matrix.
    a = [3, 4, 0, 0, 0, 2, 5, 2, 0, 0, 0, 7, 9, 3, 0, 0, 0, 6, 1, 8, 0, 0, 0, 7, 3]
    dense = bytearray()
    for v in a:  # code 95 + 16 v is +v for 1 <= v <= 4 (entry_value); larger ones saturate at 4
        dense += bytes([0]) if v == 0 else bytes([200, 95 + 16 * min(v, 4)])
    yield "seed-dense5", header(3, 2, 2, 30, 1, 0, 0, 0, True, 0, 5) + bytes(dense) + bytes([255] * 5) + rhs(5)


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus")
    os.makedirs(out, exist_ok=True)
    for name, data in seeds():
        with open(os.path.join(out, name), "wb") as f:
            f.write(data)


if __name__ == "__main__":
    main()
