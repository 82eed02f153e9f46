#!/usr/bin/env python3
"""sphaml-solve --precision mixed (a float copy of A and a float hierarchy inside the double
Krylov method) against --precision double, side by side: C1, uniform and disordered, both
operators, the Np and thread counts given, every solve to ||b - Ax||/||b|| <= --tol (1e-8, the
issue's target) by --solver auto. The two precisions of one case run interleaved, repetition by
repetition; the tables give medians of setup, solve and their sum, iterations, the true relative
residual, peak resident memory of the process, and the ratio mixed / double.

  bench/scripts/mixed_precision_bench.py --solve build/release/bench/sphaml-solve --np 1024 2048 \
      --threads 1 2 --out bench/reference/mixed/mixed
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
    ap.add_argument("--np", type=int, nargs="+", default=[1024])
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

    rows, table = [], []
    for np_ in a.np:
        for op in a.operators:
            for eta in a.etas:
                for threads in a.threads:
                    runs = {"double": [], "mixed": []}
                    for rep in range(a.repetitions):
                        for p in runs:
                            d = solve_run.run("mixed_precision_bench.py", a.solve, np_, eta, threads,
                                              ["--operator", op, "--tol", str(a.tol), "--solver", "auto",
                                               "--precision", p])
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
                    table.append((np_, op, eta, threads, runs["double"][0]["configuration"], med))

    meta = reference_output.identity("mixed_precision_bench.py", a.machine, np=a.np, tol=a.tol, threads=a.threads,
                                     repetitions=a.repetitions)
    md = ["# Mixed precision (float hierarchy, double Krylov) against double", "",
          f"Commit {meta['commit']}, {meta['date']}, {meta['machine']}; `{meta['command']}`.",
          f"C1, `sphaml-solve --solver auto`, every solve to ||b - Ax||/||b|| <= {a.tol:g}; seconds are medians of "
          f"{a.repetitions} interleaved repetitions; peak resident MiB of the process (the largest of the "
          "repetitions).", "",
          "| Np | operator | eta | threads | configuration | double setup / solve / total (its) | "
          "mixed setup / solve / total (its) | mixed / double | true residual double, mixed | peak MiB double, mixed |",
          "|---|---|---|---|---|---|---|---|---|---|"]
    for np_, op, eta, threads, conf, med in table:
        d, m = med["double"], med["mixed"]
        md.append(f"| {np_} | {op} | {eta:g} | {threads} | {conf} | {d['setup_s']:.3f} / {d['solve_s']:.3f} / "
                  f"{d['total']:.3f} ({d['its']}) | {m['setup_s']:.3f} / {m['solve_s']:.3f} / {m['total']:.3f} "
                  f"({m['its']}) | {m['total'] / d['total']:.2f} | {d['res']:.1e}, {m['res']:.1e} | "
                  f"{d['mib']:.0f}, {m['mib']:.0f} |")
    reference_output.write_json_and_markdown(a.out, meta, rows, "\n".join(md) + "\n")
    print(f"mixed_precision_bench.py: wrote {a.out}.md and {a.out}.json", file=sys.stderr)


if __name__ == "__main__":
    main()
