#!/usr/bin/env python3
"""sphaml-solve's mixed precisions against --precision double, side by side: `mixed` (a float copy
of A and a float hierarchy inside the double Krylov method) and `coarse-float` (the finest level
on the double A, the coarse levels in float). C1, uniform and disordered, both operators, the
dimension, Np and thread counts given, every solve to ||b - Ax||/||b|| <= --tol (1e-8, the
issue's target) by --solver auto, or by the solver options after --solver-args. The precisions
of one case run interleaved, repetition by repetition; the tables give medians of setup, solve
and their sum, iterations, the true relative residual, peak resident memory of the process, and
the ratio to double.

  bench/scripts/mixed_precision_bench.py --solve build/release/bench/sphaml-solve --np 1024 2048 \
      --threads 1 2 --out bench/reference/mixed/mixed
  bench/scripts/mixed_precision_bench.py --solve build/release/bench/sphaml-solve --dim 3 --np 64 128 \
      --operators brookshaw --precisions double coarse-float --out bench/reference/mixed/mixed_3d \
      --solver-args "--solver aml-cg --split pmis --aggressive-levels 1 --interpolation extended-i --p-max 4 \
      --nu1 1 --nu2 1 --smoother hybrid-gs --backward-post"
"""
import argparse
import statistics
import sys

sys.path.insert(0, __import__("os").path.dirname(__file__))
import reference_output  # noqa: E402
import solve_run  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--solve", required=True, help="the sphaml-solve executable")
    ap.add_argument("--dim", type=int, default=2, choices=[2, 3])
    ap.add_argument("--np", type=int, nargs="+", default=[1024])
    ap.add_argument("--precisions", nargs="+", default=["double", "mixed", "coarse-float"],
                    choices=["double", "mixed", "coarse-float"], help="double first: the ratios are to it")
    ap.add_argument("--solver-args", default="--solver auto",
                    help="sphaml-solve's solver options, one string (default: --solver auto)")
    ap.add_argument("--etas", type=float, nargs="+", default=[0.0, 0.499999])
    ap.add_argument("--operators", nargs="+", default=["brookshaw", "lsq2"], choices=["brookshaw", "lsq2"])
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--repetitions", type=int, default=3)
    ap.add_argument("--tol", type=float, default=1e-8)
    ap.add_argument("--machine", default="2-core Debian 12 VM, 24 GiB, GCC 12.2")
    ap.add_argument("--out", required=True, help="OUT.json and OUT.md are written")
    a = ap.parse_args()
    if a.repetitions < 1 or min(a.np) < 2:
        sys.exit("mixed_precision_bench.py: --repetitions >= 1 and --np >= 2 expected")
    if a.precisions[0] != "double" or len(set(a.precisions)) != len(a.precisions) or len(a.precisions) < 2:
        sys.exit("mixed_precision_bench.py: --precisions double P ... expected (double first, no repeats)")
    solver_args = a.solver_args.split()
    others = a.precisions[1:]

    rows, table = [], []
    for np_ in a.np:
        for op in a.operators:
            for eta in a.etas:
                for threads in a.threads:
                    runs = {p: [] for p in a.precisions}
                    for rep in range(a.repetitions):
                        for p in runs:
                            d = solve_run.run("mixed_precision_bench.py", a.solve, np_, eta, threads,
                                              ["--dim", str(a.dim), "--operator", op, "--tol", str(a.tol),
                                               "--precision", p] + solver_args)
                            d["repetition"] = rep
                            runs[p].append(d)
                            rows.append(d)
                            print(f"mixed_precision_bench.py: Np {np_} {op} eta={eta} {threads} threads {p}: "
                                  f"{d['setup_s'] + d['solve_s']:.3f} s ({d['iterations']} its)", file=sys.stderr)
                    med = {}
                    for p, rs in runs.items():
                        med[p] = {k: statistics.median(r[k] for r in rs) for k in ("setup_s", "solve_s")}
                        med[p]["total"] = statistics.median(r["setup_s"] + r["solve_s"] for r in rs)
                        med[p]["its"] = rs[0]["iterations"]
                        med[p]["res"] = max(r["rel_residual"] for r in rs)
                        med[p]["mib"] = max(r["peak_rss_mb"] for r in rs)
                    conf = runs["double"][0].get("configuration", runs["double"][0]["solver"])
                    table.append((np_, op, eta, threads, conf, med))

    meta = reference_output.identity("mixed_precision_bench.py", a.machine, dim=a.dim, np=a.np, tol=a.tol,
                                     threads=a.threads, repetitions=a.repetitions, precisions=a.precisions,
                                     solver_args=a.solver_args)
    md = [f"# Mixed precision against double, {a.dim}D", "",
          f"Commit {meta['commit']}, {meta['date']}, {meta['machine']}; `{meta['command']}`.",
          f"C1, `sphaml-solve {a.solver_args}`, every solve to ||b - Ax||/||b|| <= {a.tol:g}; seconds are medians of "
          f"{a.repetitions} interleaved repetitions; peak resident MiB of the process (the largest of the "
          "repetitions). mixed: a float copy of A and a float hierarchy; coarse-float: the finest level on the "
          "double A, the coarse levels cast to float after a double setup.", "",
          "| Np | operator | eta | threads | configuration | double setup / solve / total (its) | " +
          " | ".join(f"{p} setup / solve / total (its) | {p} / double" for p in others) +
          " | true residual " + ", ".join(a.precisions) + " | peak MiB " + ", ".join(a.precisions) + " |",
          "|---|---|---|---|---|---|" + "---|---|" * len(others) + "---|---|"]
    for np_, op, eta, threads, conf, med in table:
        d = med["double"]
        cells = [f"{np_}", op, f"{eta:g}", f"{threads}", conf,
                 f"{d['setup_s']:.3f} / {d['solve_s']:.3f} / {d['total']:.3f} ({d['its']})"]
        for p in others:
            m = med[p]
            cells += [f"{m['setup_s']:.3f} / {m['solve_s']:.3f} / {m['total']:.3f} ({m['its']})",
                      f"{m['total'] / d['total']:.2f}"]
        cells += [", ".join(f"{med[p]['res']:.1e}" for p in a.precisions),
                  ", ".join(f"{med[p]['mib']:.0f}" for p in a.precisions)]
        md.append("| " + " | ".join(cells) + " |")
    reference_output.write_json_and_markdown(a.out, meta, rows, "\n".join(md) + "\n")
    print(f"mixed_precision_bench.py: wrote {a.out}.md and {a.out}.json", file=sys.stderr)


if __name__ == "__main__":
    main()
