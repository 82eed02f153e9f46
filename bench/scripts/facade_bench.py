#!/usr/bin/env python3
"""sphaml-solve --solver auto against the paper's configuration and the hand-picked ones, on the
bench matrices: C1 at one Np, uniform and disordered, both operators, every solve to the same
||b - Ax||/||b|| (1e-10: reached by every configuration at Np 1024, where the attainable
relative residual is about 7e-12; auto's own default is 1e-12 with its backward-error rule). The configurations of one matrix run interleaved,
repetition by repetition, so the machine's drift falls on all of them alike; the tables give
medians of setup + solve seconds, iterations, the configuration auto chose, and the ratios
auto / paper and auto / best hand-picked.

  bench/scripts/facade_bench.py --solve build/release/bench/sphaml-solve --np 1024 --repetitions 3 \
      --out bench/reference/facade/facade_np1024
"""
import argparse
import statistics
import sys

sys.path.insert(0, __import__("os").path.dirname(__file__))
import reference_output  # noqa: E402
import solve_run  # noqa: E402

FAST = ["--split", "hmis", "--interpolation", "extended-i", "--p-max", "4", "--nu1", "1", "--nu2", "1",
        "--backward-post", "--smoother", "hybrid-gs"]
FAST_RS = ["--interpolation", "direct", "--nu1", "1", "--nu2", "1", "--backward-post", "--smoother", "hybrid-gs"]

# label -> sphaml-solve options; "paper" is the paper's AML V(2,2) stand-alone, stopped on the
# same residual as the others.
CONFIGS = {
    "brookshaw": {
        "auto": ["--solver", "auto"],
        "paper": ["--solver", "aml"],
        "AML-CG fast (HMIS ext+i P4)": ["--solver", "aml-cg"] + FAST,
        "AML-CG fast RS (direct)": ["--solver", "aml-cg"] + FAST_RS,
        "AML-CG V(2,2) SGS": ["--solver", "aml-cg"],
    },
    "lsq2": {
        "auto": ["--solver", "auto"],
        "paper": ["--solver", "aml"],
        "AML-GMRES fast (HMIS ext+i P4)": ["--solver", "aml-gmres"] + FAST,
        "AML-BiCGStab fast (HMIS ext+i P4)": ["--solver", "aml-bicgstab"] + FAST,
        "AML-GMRES fast RS (direct)": ["--solver", "aml-gmres"] + FAST_RS,
    },
}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--solve", required=True, help="the sphaml-solve executable")
    ap.add_argument("--np", type=int, default=1024)
    ap.add_argument("--etas", type=float, nargs="+", default=[0.0, 0.499999])
    ap.add_argument("--operators", nargs="+", default=["brookshaw", "lsq2"], choices=sorted(CONFIGS))
    ap.add_argument("--threads", type=int, default=0, help="OpenMP threads (0: all)")
    ap.add_argument("--repetitions", type=int, default=3)
    ap.add_argument("--tol", type=float, default=1e-10)
    ap.add_argument("--machine", default="2-core Debian 12 VM, 24 GiB, GCC 12.2")
    ap.add_argument("--out", required=True, help="OUT.json and OUT.md are written")
    a = ap.parse_args()
    if a.repetitions < 1 or a.np < 2:
        sys.exit("facade_bench.py: --repetitions >= 1 and --np >= 2 expected")

    rows, blocks = [], []
    for op in a.operators:
        for eta in a.etas:
            runs = {label: [] for label in CONFIGS[op]}
            for rep in range(a.repetitions):
                for label, opts in CONFIGS[op].items():
                    d = solve_run.run("facade_bench.py", a.solve, a.np, eta, a.threads,
                                      ["--operator", op, "--tol", str(a.tol)] + opts)
                    d["label"], d["repetition"] = label, rep
                    runs[label].append(d)
                    rows.append(d)
                    print(f"facade_bench.py: {op} eta={eta} {label}: {d['setup_s'] + d['solve_s']:.3f} s "
                          f"({d['iterations']} its)", file=sys.stderr)
            med = {label: statistics.median(r["setup_s"] + r["solve_s"] for r in rs) for label, rs in runs.items()}
            hand = {k: v for k, v in med.items() if k not in ("auto", "paper")}
            best = min(hand, key=hand.get)
            chosen = runs["auto"][0]["configuration"]
            blocks.append((op, eta, runs, med, best, chosen))

    meta = reference_output.identity("facade_bench.py", a.machine, np=a.np, tol=a.tol, threads=a.threads,
                                     repetitions=a.repetitions)
    md = [f"# sphaml-solve --solver auto against the paper's and the hand-picked configurations, Np {a.np}", "",
          f"Commit {meta['commit']}, {meta['date']}, {meta['machine']}; `{meta['command']}`.",
          f"C1, every solve to ||b - Ax||/||b|| <= {a.tol:g}; setup + solve seconds, medians of {a.repetitions} "
          "interleaved repetitions (iterations; peak resident MiB of the process).", "",
          "| operator | eta | auto chose | auto | paper | best hand-picked | auto / paper | auto / best |",
          "|---|---|---|---|---|---|---|---|"]
    for op, eta, runs, med, best, chosen in blocks:
        md.append(f"| {op} | {eta:g} | {chosen} | {med['auto']:.3g} ({runs['auto'][0]['iterations']}) | "
                  f"{med['paper']:.3g} ({runs['paper'][0]['iterations']}) | {best}: {med[best]:.3g} "
                  f"({runs[best][0]['iterations']}) | {med['auto'] / med['paper']:.2f} | "
                  f"{med['auto'] / med[best]:.2f} |")
    md += ["", "Every configuration:", "", "| operator | eta | configuration | median s | all s | its | peak MiB |",
           "|---|---|---|---|---|---|---|"]
    for op, eta, runs, med, best, chosen in blocks:
        for label, rs in runs.items():
            md.append(f"| {op} | {eta:g} | {label} | {med[label]:.3g} | "
                      + ", ".join(f"{r['setup_s'] + r['solve_s']:.3g}" for r in rs)
                      + f" | {rs[0]['iterations']} | {max(r['peak_rss_mb'] for r in rs):.0f} |")
    reference_output.write_json_and_markdown(a.out, meta, rows, "\n".join(md) + "\n")
    print(f"facade_bench.py: wrote {a.out}.md and {a.out}.json", file=sys.stderr)


if __name__ == "__main__":
    main()
