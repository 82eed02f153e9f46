#!/usr/bin/env python3
"""The 3D study: C1-3D and C2-3D, uniform and disordered, Np = 8 ... N, both operators.

Runs `sphaml-solve --dim 3` for every case, disorder, Np and operator: the Brookshaw operator
with AML-CG, the least-squares operator with AML-GMRES, both on the fast hierarchy (HMIS,
extended+i interpolation with P_max 4, V(1,1) hybrid Gauss-Seidel with backward
post-smoothing), to ||b - Ax||/||b|| <= tol. Writes OUT.json (every run), OUT.md (speed beside
accuracy, observed orders in L-inf and L2 between successive Np) and OUT.png (error against
setup + solve time, the speed-against-accuracy chart).

    study_3d.py SOLVE --np 8 16 32 64 128 --out bench/reference/three_d/study_3d
"""
import argparse
import json
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from reference_output import identity, write_json_and_markdown  # noqa: E402

FAST = ["--split", "hmis", "--interpolation", "extended-i", "--p-max", "4", "--nu1", "1", "--nu2", "1",
        "--backward-post", "--smoother", "hybrid-gs"]
OPERATORS = {"brookshaw": "aml-cg", "lsq2": "aml-gmres"}


def run(solve, case, np_, eta, operator, threads, tol):
    cmd = [solve, "--dim", "3", "--case", case, "--np", str(np_), "--eta", str(eta), "--operator", operator,
           "--solver", OPERATORS[operator], "--threads", str(threads), "--criterion", "residual", "--tol",
           str(tol), "--json"] + FAST
    out = subprocess.run(cmd, capture_output=True, text=True)
    if out.returncode not in (0, 3):
        sys.exit(f"study_3d: {' '.join(cmd)} failed ({out.returncode}): {out.stderr.strip()}")
    d = json.loads(out.stdout)
    d["command"] = " ".join(cmd)
    return d


def orders(rows):
    """Observed orders log2(e(Np/2) / e(Np)) in place, per case, disorder and operator."""
    prev = {}
    for r in rows:
        key = (r["case"], r["eta"], r["operator"])
        p = prev.get(key)
        for norm in ("linf_error", "l2_error"):
            r["order_" + norm] = (math.log2(p[norm] / r[norm])
                                  if p and p["np"] * 2 == r["np"] and r[norm] > 0 else None)
        prev[key] = r


def markdown(rows, meta):
    f = lambda v, spec: "-" if v is None else format(v, spec)
    lines = ["# 3D study: C1-3D and C2-3D on the unit cube", "",
             f"Commit {meta['commit']}, {meta['date']}, {meta['machine']}, {meta['threads']} threads. Command:", "",
             "```", meta["command"], "```", "",
             "Brookshaw operator with AML-CG, least-squares operator (lsq2) with AML-GMRES, both preconditioned by "
             "one V(1,1) cycle of the fast hierarchy (HMIS, extended+i, P_max 4, hybrid Gauss-Seidel, backward "
             f"post-smoothing), to ||b - Ax||/||b|| <= {meta['tol']:g}. Times in seconds (setup + solve, assembly "
             "apart); orders are log2 of the error ratio between successive Np.", "",
             "| case | eta | operator | Np | unknowns | nnz | its | assembly s | setup s | solve s | setup + solve s "
             "| Linf error | order | L2 error | order | sensor Linf | peak MB |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        status = "" if r["status"] == "converged" else f" ({r['status']})"
        lines.append(f"| {r['case']}-3D | {r['eta']:g} | {r['operator']} | {r['np']} | {r['n']} | {r['nnz']} | "
                     f"{r['iterations']}{status} | {r['assemble_s']:.3f} | {r['setup_s']:.3f} | {r['solve_s']:.3f} | "
                     f"{r['setup_s'] + r['solve_s']:.3f} | {r['linf_error']:.3e} | {f(r['order_linf_error'], '.2f')} | "
                     f"{r['l2_error']:.3e} | {f(r['order_l2_error'], '.2f')} | {r['sensor_linf_error']:.3e} | "
                     f"{r['peak_rss_mb']:.0f} |")
    return "\n".join(lines) + "\n"


def chart(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5), sharey=True)
    for ax, case in zip(axes, ("C1", "C2")):
        for operator, colour in (("brookshaw", "tab:blue"), ("lsq2", "tab:red")):
            for eta, style in ((0.0, "-"), (0.499999, "--")):
                pts = [r for r in rows if r["case"] == case and r["operator"] == operator and r["eta"] == eta]
                if not pts:
                    continue
                ax.loglog([r["setup_s"] + r["solve_s"] for r in pts], [r["linf_error"] for r in pts], style,
                          color=colour, marker="o", label=f"{operator}, eta {eta:g}")
                for r in pts:
                    ax.annotate(str(r["np"]), (r["setup_s"] + r["solve_s"], r["linf_error"]), fontsize=7,
                                textcoords="offset points", xytext=(3, 3))
        ax.set_title(f"{case}-3D: L-inf error against setup + solve time (labels: Np)")
        ax.set_xlabel("setup + solve s")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("L-inf error")
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path + ".tmp.png", dpi=110)
    os.replace(path + ".tmp.png", path)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("solve")
    ap.add_argument("--np", type=int, nargs="+", default=[8, 16, 32, 64])
    ap.add_argument("--eta", type=float, nargs="+", default=[0.0, 0.499999])
    ap.add_argument("--cases", nargs="+", default=["C1", "C2"])
    ap.add_argument("--operators", nargs="+", default=["brookshaw", "lsq2"])
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--tol", type=float, default=1e-10)
    ap.add_argument("--machine", default="2-core Debian 12 VM, 24 GiB")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    meta = identity("study_3d.py", a.machine, threads=a.threads, tol=a.tol)
    rows = []
    for case in a.cases:
        for eta in a.eta:
            for operator in a.operators:
                for np_ in sorted(a.np):
                    d = run(a.solve, case, np_, eta, operator, a.threads, a.tol)
                    rows.append(d)
                    print(f"{case} eta {eta:g} {operator} Np {np_}: {d['status']} its {d['iterations']} "
                          f"Linf {d['linf_error']:.3e} setup {d['setup_s']:.3f} solve {d['solve_s']:.3f}", flush=True)
    orders(rows)
    write_json_and_markdown(a.out, meta, rows, markdown(rows, meta))
    chart(rows, a.out + ".png")


if __name__ == "__main__":
    main()
