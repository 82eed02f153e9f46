#!/usr/bin/env python3
"""Regenerates the AML figures of the issue tracker (Table 8 history, convergence factors,
second pass, V/W/F cycles, complexities, time against levels, speed-up over single level)
by calling sphaml-solve --json. Usage: aml_figures.py path/to/sphaml-solve [--max-np 1024]"""
import argparse
import json
import subprocess
import sys


def solve(exe, **kw):
    args = [exe, "--json"]
    for k, v in kw.items():
        flag = "--" + k.replace("_", "-")
        if v is True:
            args.append(flag)
        else:
            args += [flag, str(v)]
    out = subprocess.run(args, capture_output=True, text=True)
    if out.returncode not in (0, 3):
        sys.exit(f"{' '.join(args)} failed: {out.stderr.strip()}")
    return json.loads(out.stdout)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("exe")
    ap.add_argument("--max-np", type=int, default=1024)
    ap.add_argument("--sl-max-np", type=int, default=256)
    ap.add_argument("--only", default="table8,cycles,second,levels,speedup,matrix",
                    help="comma-separated sections to run")
    a = ap.parse_args()
    nps = [n for n in (64, 128, 256, 512, 1024, 2048) if n <= a.max_np]
    dis = 0.499999

    only = set(a.only.split(","))
    if "table8" in only:
        table8(a, nps)
    if "cycles" in only:
        cycles(a, nps, dis)
    if "second" in only:
        second(a, nps, dis)
    if "levels" in only:
        levels(a, nps, dis)
    if "speedup" in only:
        speedup(a, nps, dis)
    if "matrix" in only:
        matrix(a, nps, dis)


def table8(a, nps):
    print("## Table 8: stand-alone AML V(2,2), theta = 0.25, eps = 0.35, C1 uniform, Np = %d\n" % nps[-1])
    d = solve(a.exe, case="C1", np=nps[-1], eta=0, solver="aml")
    print("| cycle | iteration error (Eq. 21) | ratio | rel. residual |\n|---|---|---|---|")
    prev = None
    for k, (h, r) in enumerate(zip(d["history"], d["residual_history"])):
        print(f"| {k+1} | {h:.3e} | {'' if prev is None else f'{h/prev:.4f}'} | {r:.3e} |")
        prev = h
    print(f"\nconvergence factor (residual, geometric mean) {d['convergence_factor']:.4f}, "
          f"{d['cycles']} cycles, setup {d['setup_s']:.3f} s, solve {d['solve_s']:.3f} s\n")



def cycles(a, nps, dis):
    for cyc in ("V", "W", "F"):
        print(f"## Stand-alone AML {cyc}(2,2) and AML-CG ({cyc}(2,2), sgs): residual 1e-8\n")
        print("| case | eta | Np | n | AML cycles | AML factor | CG iterations | CG factor | grid cx | op cx | levels | AML setup+solve s | CG setup+solve s |")
        print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
        for case in ("C1", "C2"):
            for eta in (0, dis):
                for n in nps:
                    s = solve(a.exe, case=case, np=n, eta=eta, solver="aml", cycle=cyc, criterion="residual")
                    c = solve(a.exe, case=case, np=n, eta=eta, solver="aml-cg", cycle=cyc)
                    print(f"| {case} | {eta} | {n} | {s['n']} | {s['cycles']} | {s['convergence_factor']:.3f} | "
                          f"{c['iterations']} | {c['convergence_factor']:.3f} | {s['grid_complexity']:.2f} | "
                          f"{s['operator_complexity']:.2f} | {s['levels']} | {s['setup_s']+s['solve_s']:.3f} | "
                          f"{c['setup_s']+c['solve_s']:.3f} |")
        print()



def second(a, nps, dis):
    print("## Second pass of the splitting and the interpolation policy (C1, V(2,2), residual 1e-8)\n")
    print("| eta | Np | interpolation | second pass | cycles | factor | op cx |\n|---|---|---|---|---|---|---|")
    for eta in (0, dis):
        for n in nps:
            for interp in ("standard", "extended-i"):
                for second in (True, False):
                    kw = dict(case="C1", np=n, eta=eta, solver="aml", criterion="residual", interpolation=interp)
                    if not second:
                        kw["no_second_pass"] = True
                    s = solve(a.exe, **kw)
                    print(f"| {eta} | {n} | {interp} | {'yes' if second else 'no'} | {s['cycles']} | "
                          f"{s['convergence_factor']:.3f} | {s['operator_complexity']:.2f} |")
    print()



def levels(a, nps, dis):
    n512 = 512 if a.max_np >= 512 else nps[-1]
    print(f"## AML time against number of levels (C1, Np = {n512}, V(2,2), paper's stopping rule)\n")
    print("| eta | levels | sublevels N_L | coarsest rows | coarse solver | cycles | setup s | solve s | total s |")
    print("|---|---|---|---|---|---|---|---|---|")
    for eta in (0, dis):
        for lv in (3, 4, 5, 6, 8, 30):  # 2 levels leave a 65k-row coarsest level: minutes per cycle
            s = solve(a.exe, case="C1", np=n512, eta=eta, solver="aml", max_levels=lv, max_iter=2000)
            print(f"| {eta} | {s['levels']} | {s['levels']-1} | {s['level_rows'][-1]} | {s['coarse_solver']} | "
                  f"{s['cycles']} | {s['setup_s']:.3f} | {s['solve_s']:.3f} | {s['setup_s']+s['solve_s']:.3f} |")
    print()



def speedup(a, nps, dis):
    print("## Speed-up of AML (V(2,2), serial GS smoother) over single-level serial GS (C1, paper's rule)\n")
    print("| eta | Np | SL gs iterations | SL s | AML cycles | AML setup+solve s | S_p |\n|---|---|---|---|---|---|---|")
    for eta in (0, dis):
        for n in [n for n in nps if n <= a.sl_max_np]:
            sl = solve(a.exe, case="C1", np=n, eta=eta, solver="gs", threads=1)
            am = solve(a.exe, case="C1", np=n, eta=eta, solver="aml", threads=1)
            t_am = am["setup_s"] + am["solve_s"]
            print(f"| {eta} | {n} | {sl['iterations']} | {sl['solve_s']:.3f} | {am['cycles']} | {t_am:.4f} | "
                  f"{sl['solve_s']/t_am:.0f} |")


MATRIX_VARIANTS = [  # (row label, sphaml-solve options)
    ("aml V std", dict(solver="aml")),
    ("aml V std, last-changed ties", dict(solver="aml", rs_ties="last-changed")),
    ("aml K std", dict(solver="aml", cycle="K")),
    ("aml V exti", dict(solver="aml", interpolation="extended-i")),
    ("aml K exti", dict(solver="aml", cycle="K", interpolation="extended-i")),
    ("cg V sgs std", dict(solver="aml-cg")),
    ("cg V sgs exti", dict(solver="aml-cg", interpolation="extended-i")),
    ("aml V nopass", dict(solver="aml", no_second_pass=True)),
    ("aml K nopass", dict(solver="aml", cycle="K", no_second_pass=True)),
]


def matrix(a, nps, dis):
    print("## Cycles (factor) against Np, one thread, ||b-Ax||/||b|| <= 1e-8, (2,2) sweeps\n")
    print("| case | η | solver | " + " | ".join(f"Np {n}: cycles (factor)" for n in nps) +
          f" | op cx at {nps[-1]} |")
    print("|---|---|---|" + "---|" * (len(nps) + 1))
    for case in ("C1", "C2"):
        for eta in (0, dis):
            for label, kw in MATRIX_VARIANTS:
                cells, oc = [], 0.0
                for n in nps:
                    s = solve(a.exe, case=case, np=n, eta=eta, criterion="residual", threads=1, **kw)
                    cells.append(f"{s['iterations']} ({s['convergence_factor']:.3f})")
                    oc = s["operator_complexity"]
                print(f"| {case} | {eta} | {label} | " + " | ".join(cells) + f" | {oc:.2f} |", flush=True)
    print()


if __name__ == "__main__":
    main()
