#!/usr/bin/env python3
"""Complexity order p of t = c N^p (setup + solve seconds of sphaml-solve, N unknowns).

Runs sphaml-solve at each Np `--repetitions` times, takes the median of setup + solve and
fits log t against log N by least squares; prints one line per (configuration, eta).

    complexity_order.py --solve build/release/bench/sphaml-solve --threads 1 \
        --config 'K22-exti=--solver aml --cycle K --interpolation extended-i'
"""
import argparse
import math
import statistics
import sys

from solve_run import run


def fit(ns, ts):
    xs, ys = [math.log(n) for n in ns], [math.log(t) for t in ts]
    mx, my = statistics.fmean(xs), statistics.fmean(ys)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--solve", required=True, help="path of sphaml-solve")
    ap.add_argument("--np", type=int, nargs="+", default=[64, 128, 256, 512, 1024, 2048])
    ap.add_argument("--eta", type=float, nargs="+", default=[0.0, 0.499999])
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--repetitions", type=int, default=3)
    ap.add_argument("--config", action="append", required=True, help="NAME=sphaml-solve options")
    a = ap.parse_args()
    if a.repetitions < 1 or len(a.np) < 2:
        sys.exit("complexity_order: need --repetitions >= 1 and at least two --np")
    for config in a.config:
        name, _, opts = config.partition("=")
        for eta in a.eta:
            ns, ts, cells, rss = [], [], [], 0.0
            for np_ in a.np:
                runs = [run("complexity_order", a.solve, np_, eta, a.threads, opts.split()) for _ in range(a.repetitions)]
                t = statistics.median(r["setup_s"] + r["solve_s"] for r in runs)
                ns.append(runs[0]["n"])
                ts.append(t)
                rss = max(r["peak_rss_mb"] for r in runs)
                cells.append(f"{np_}: {t:.3g}s/{runs[0]['iterations']}it")
            tail = f"  p({a.np[2]}..{a.np[-1]}) = {fit(ns[2:], ts[2:]):.3f}" if len(ns) > 3 else ""
            print(f"{name:10s} eta {eta:<9g} p({a.np[0]}..{a.np[-1]}) = {fit(ns, ts):.3f}{tail}  | "
                  + "  ".join(cells) + f"  rss{a.np[-1]} {rss:.0f} MB", flush=True)


if __name__ == "__main__":
    main()
