#!/usr/bin/env python3
"""Checks sphaml-richardson's JSON against independent truth.

  check_richardson.py all RICHARDSON_JSON   the --all section on a small range: every case is
      there, the least-squares uniform cases' first extrapolation lowers the sensor error
      measured against the exact solution, and every case that is not trusted says why
  check_richardson.py unit-source JSON      --case unit-source (no exact solution in the
      library): the finest plain centre value lies within the reported uncertainty of the
      Fourier-series value Psi(1/2, 1/2) = -(1/8 - 4/pi^3 sum_{n odd} (-1)^((n-1)/2) / (n^3 cosh(n pi/2)))
"""
import json
import math
import sys


def fail(msg):
    print("check_richardson: " + msg, file=sys.stderr)
    sys.exit(1)


def check_all(path):
    with open(path) as f:
        cases = json.load(f)["cases"]
    keys = {(c["case"], c["operator"], c["eta"] > 0, c["precision"], c["orders"]) for c in cases}
    for case in ("C1", "C2"):
        for op in ("lsq2", "brookshaw"):
            for disordered in (False, True):
                if (case, op, disordered, "double", "given") not in keys:
                    fail(f"missing case {case} {op} disordered={disordered}")
        for extra in (("double", "apparent"), ("quad", "given")):
            if (case, "lsq2", False) + extra not in keys:
                fail(f"missing case {case} lsq2 uniform {extra}")
    for c in cases:
        name = f"{c['case']} {c['operator']} eta={c['eta']} {c['precision']} {c['orders']}"
        err = c["sensor_linf"]
        if c["trusted_levels"] < 0 or c["trusted_levels"] >= c["levels"]:
            fail(f"{name}: trusted_levels {c['trusted_levels']} outside 0 ... {c['levels'] - 1}")
        if any(e is None or not e > 0 for e in err[0]):
            fail(f"{name}: a plain solution without a sensor error: {err[0]}")
        if c["trusted_levels"] < c["levels"] - 1 and not c["warnings"]:
            fail(f"{name}: levels above {c['trusted_levels']} are untrusted but no warning says so")
        if c["operator"] == "lsq2" and c["eta"] == 0 and c["orders"] == "given":
            if not err[1][-1] < err[0][-1] / 4:
                fail(f"{name}: the first extrapolation at the finest Np gives {err[1][-1]:.3e}, "
                     f"the plain solution {err[0][-1]:.3e}: expected at least 4 x lower")
    print(f"check_richardson: {len(cases)} cases checked")


def check_unit_source(path):
    with open(path) as f:
        c = json.load(f)
    if c["has_exact"]:
        fail("unit-source reports an exact solution")
    series = sum((-1) ** ((n - 1) // 2) / (n ** 3 * math.cosh(n * math.pi / 2)) for n in range(1, 80, 2))
    psi = -(1.0 / 8.0 - 4.0 / math.pi ** 3 * series)
    plain, uncertainty = c["centre_plain"], c["uncertainty_linf"][-1]
    error = abs(plain - psi)
    print(f"check_richardson: centre {plain:.12e}, series {psi:.12e}, error {error:.3e}, uncertainty {uncertainty:.3e}")
    if not error <= uncertainty:
        fail("the uncertainty does not bracket the centre's true error")
    if not uncertainty <= 10 * error:
        fail("the uncertainty is more than 10 x the centre's true error")


if __name__ == "__main__":
    if len(sys.argv) != 3 or sys.argv[1] not in ("all", "unit-source"):
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    (check_all if sys.argv[1] == "all" else check_unit_source)(sys.argv[2])
