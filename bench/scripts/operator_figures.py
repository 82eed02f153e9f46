#!/usr/bin/env python3
"""Accuracy of the two Laplacians (L-inf, L2, observed order) for C1 and C2 at several
disorders, with AML-GMRES iterations on the least-squares matrices.
Usage: operator_figures.py path/to/sphaml-solve [--max-np 1024]"""
import argparse
import json
import math
import subprocess


def solve(exe, **kw):
    args = [exe, "--json"] + [x for k, v in kw.items() for x in ("--" + k.replace("_", "-"), str(v))]
    out = subprocess.run(args, capture_output=True, text=True, check=False)
    return json.loads(out.stdout)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("exe")
    ap.add_argument("--max-np", type=int, default=1024)
    a = ap.parse_args()
    nps = [n for n in (32, 64, 128, 256, 512, 1024) if n <= a.max_np]
    print("| case | eta | operator | Np | solver | iterations | op cx | assembly s | Linf | order | L2 | order |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for case in ("C1", "C2"):
        for eta in (0, 0.25, 0.499999):
            for op, solver in (("brookshaw", "aml-cg"), ("lsq2", "aml-gmres")):
                prev = None
                for n in nps:
                    d = solve(a.exe, case=case, np=n, eta=eta, operator=op, solver=solver)
                    o1 = o2 = "-"
                    if prev:
                        o1 = f"{math.log2(prev['linf_error'] / d['linf_error']):.2f}"
                        o2 = f"{math.log2(prev['l2_error'] / d['l2_error']):.2f}"
                    print(f"| {case} | {eta} | {op} | {n} | {solver} | {d['iterations']} | "
                          f"{d['operator_complexity']:.2f} | {d['assemble_s']:.3f} | {d['linf_error']:.3e} | {o1} | "
                          f"{d['l2_error']:.3e} | {o2} |", flush=True)
                    prev = d


if __name__ == "__main__":
    main()
