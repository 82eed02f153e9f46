#!/usr/bin/env python3
"""Thread scaling of every phase of sphaml-solve: particles, neighbour search, operator
weights, the AML setup's phases (strength, splitting, interpolation, Galerkin product,
smoother, coarsest factorisation) and the solve, at each thread count.

The thread counts are alternated inside every repetition, so that a slow spell of the shared
machine falls on all of them; medians over the repetitions. Markdown on stdout.

    thread_scaling.py --solve build/release/bench/sphaml-solve --np 2048 \\
        --config 'fast=--solver aml-cg --split hmis --interpolation extended-i --p-max 4 --nu1 1 --nu2 1 --backward-post --smoother hybrid-gs'
"""
import argparse
import os
import statistics
import sys

from solve_run import run

# (label, how to get the seconds from sphaml-solve's JSON)
PHASES = [
    ("particles", lambda d: d["particles_s"]),
    ("neighbour search", lambda d: d["neighbours_s"]),
    ("operator weights", lambda d: d["assemble_s"] - d["neighbours_s"]),
    ("setup: strength", lambda d: d["setup_strength_s"]),
    ("setup: C/F splitting", lambda d: d["setup_split_s"]),
    ("setup: interpolation", lambda d: d["setup_interpolation_s"]),
    ("setup: Galerkin R·A·P", lambda d: d["setup_galerkin_s"]),
    ("setup: smoother", lambda d: d["setup_smoother_s"]),
    ("setup: coarsest LU", lambda d: d["setup_coarse_s"]),
    ("setup, total", lambda d: d["setup_s"]),
    ("solve", lambda d: d["solve_s"]),
    ("setup + solve", lambda d: d["setup_s"] + d["solve_s"]),
    ("particles to solution", lambda d: d["particles_s"] + d["assemble_s"] + d["setup_s"] + d["solve_s"]),
]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--solve", required=True, help="path of sphaml-solve")
    ap.add_argument("--np", type=int, default=2048)
    ap.add_argument("--eta", type=float, nargs="+", default=[0.0, 0.499999])
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--repetitions", type=int, default=3)
    ap.add_argument("--config", action="append", required=True, metavar="LABEL=ARGS",
                    help="a label and the sphaml-solve options of one configuration (repeatable)")
    o = ap.parse_args()
    if o.repetitions < 1:
        sys.exit("thread_scaling: --repetitions must be >= 1")
    if any(t < 1 for t in o.threads):
        sys.exit("thread_scaling: every --threads value must be >= 1")
    configs = []
    for c in o.config:
        label, sep, args = c.partition("=")
        if not sep or not label:
            sys.exit(f"thread_scaling: --config '{c}' is not LABEL=ARGS")
        configs.append((label, args.split()))

    print(f"# Thread scaling per phase, C1, Np {o.np}\n")
    print(f"sphaml-solve, tolerance 1e-8 on ||b - Ax||/||b||; medians of {o.repetitions} repetitions, thread "
          f"counts alternated inside each; {os.cpu_count()} CPUs; load average at start "
          f"{' '.join('%.2f' % x for x in os.getloadavg())}. Speed-up = time at {o.threads[0]} thread(s) / time. CPU/wall: CPU seconds the "
          f"process got per second (about the thread count when it had the cores to itself).\n")
    for label, args in configs:
        for eta in o.eta:
            runs = {t: [] for t in o.threads}
            for _ in range(o.repetitions):
                for t in o.threads:
                    runs[t].append(run("thread_scaling", o.solve, o.np, eta, t, args))
            first = runs[o.threads[0]][0]
            print(f"## {label}, η = {eta}\n")
            print(f"`{' '.join(args)}`: {first['iterations']} iterations, {first['levels']} levels, operator "
                  f"complexity {first['operator_complexity']:.3f}; iterations at each thread count: "
                  + ", ".join(f"{t}: {sorted({d['iterations'] for d in runs[t]})}" for t in o.threads) + "\n")
            head = "| phase | " + " | ".join(f"{t} thr s" for t in o.threads) + " | " + \
                " | ".join(f"speed-up {t} thr" for t in o.threads[1:]) + " |"
            print(head)
            print("|" + "---|" * (1 + 2 * len(o.threads) - 1))
            for name, get in PHASES:
                med = {t: statistics.median(get(d) for d in runs[t]) for t in o.threads}
                base = med[o.threads[0]]
                ups = [f"{base / med[t]:.2f}" if med[t] > 0 else "—" for t in o.threads[1:]]
                print(f"| {name} | " + " | ".join(f"{med[t]:.3f}" for t in o.threads) + " | " + " | ".join(ups) + " |")
            rss = {t: max(d["peak_rss_mb"] for d in runs[t]) for t in o.threads}
            print("| CPU/wall, whole process | " + " | ".join(
                f"{statistics.median(d['cpu_per_wall'] for d in runs[t]):.2f}" for t in o.threads) + " | " +
                " | ".join("" for _ in o.threads[1:]) + " |")
            print("| peak RSS MB | " + " | ".join(f"{rss[t]:.0f}" for t in o.threads) + " | " +
                  " | ".join("" for _ in o.threads[1:]) + " |\n")
            sys.stdout.flush()


if __name__ == "__main__":
    main()
