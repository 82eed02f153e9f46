#!/usr/bin/env python3
"""The table of run.sh's JSON files: CG iterations against Np per configuration and disorder,
with setup and solve seconds, operator complexity and peak memory at the largest Np.
Usage: table.py DIR"""
import glob
import json
import os
import sys

NAMES = {"pmis_V": "PMIS + ext+i P4, V(1,1)", "pmis_W": "PMIS + ext+i P4, W(1,1)",
         "agg_W": "the same with one aggressive level, W(1,1)"}


def main():
    runs = {}
    for path in glob.glob(os.path.join(sys.argv[1], "*.json")):
        config = "_".join(os.path.basename(path).split("_")[:2])
        with open(path) as f:
            r = json.load(f)
        runs.setdefault((config, r["eta"]), {})[r["np"]] = r
    nps = sorted({n for v in runs.values() for n in v})
    print("| configuration | eta | " + " | ".join(f"Np {n}" for n in nps)
          + f" | Np {nps[-1]}: setup s, solve s, op. complexity, peak MB |")
    print("|---" * (3 + len(nps)) + "|")
    for (config, eta), by_np in sorted(runs.items()):
        cells = [f"{by_np[n]['iterations']}" + ("" if by_np[n]["status"] == "converged" else f" {by_np[n]['status']}")
                 if n in by_np else "-" for n in nps]
        last = by_np[nps[-1]]
        print(f"| {NAMES.get(config, config)} | {eta:g} | " + " | ".join(cells)
              + f" | {last['setup_s']:.1f}, {last['solve_s']:.1f}, {last['operator_complexity']:.3f}, "
                f"{last['peak_rss_mb']:.0f} |")


if __name__ == "__main__":
    main()
