#!/usr/bin/env python3
"""Tables of the heat-conduction reference run (bench/reference/conductivity/run.sh): iterations of
the facade's solver against Np and the contrast k2, and the L-inf error with its observed order
between successive sizes, for every operator and treatment.

Usage: conductivity_table.py DIR OUT.md [RUN_SCRIPT]   (DIR holds the run's JSON files, made by
RUN_SCRIPT: bench/reference/conductivity/run.sh, the facade's run, unless another is named)
"""
import datetime
import glob
import json
import math
import os
import subprocess
import sys


def load(directory):
    runs = []
    for path in sorted(glob.glob(os.path.join(directory, "*.json"))):
        with open(path) as f:
            text = f.read().strip()
        if not text:
            continue
        runs.append(json.loads(text))
    return runs


def key(r):
    """A table per scene, operator, treatment, disorder and, where the run names them, solver and cycle."""
    return (r["case"], r["operator"], r.get("conductivity", "-"), r["eta"], r["solver"], r.get("cycle", "-"),
            r.get("interpolation", "-"))


def main(argv):
    if len(argv) not in (3, 4):
        print(__doc__, file=sys.stderr)
        return 2
    runs = load(argv[1])
    if not runs:
        print(f"conductivity_table.py: no JSON files in {argv[1]}", file=sys.stderr)
        return 1
    nps = sorted({r["np"] for r in runs})
    lines = []
    for combo in sorted({key(r) for r in runs}):
        case, op, tr, eta, _, cycle, interpolation = combo
        rs = [r for r in runs if key(r) == combo]
        k2s = sorted({r.get("k2", 1.0) for r in rs})
        solver = rs[0].get("configuration", rs[0]["solver"]) + ("" if cycle == "-" else f", {cycle}-cycle")
        if interpolation not in ("-", "standard"):
            solver += f", {interpolation} interpolation"
        lines.append(f"\n### {case}, {op}, {tr}, eta = {eta:g} ({solver})\n")
        lines.append("| k2 | " + " | ".join(f"Np {n}: iterations" for n in nps) + " | "
                     + " | ".join(f"Np {n}: Linf (order)" for n in nps) + " |")
        lines.append("|---" * (1 + 2 * len(nps)) + "|")
        for k2 in k2s:
            row = {r["np"]: r for r in rs if r.get("k2", 1.0) == k2}
            its, errs, prev = [], [], None
            for n in nps:
                r = row.get(n)
                if r is None:
                    its.append("-")
                    errs.append("-")
                    prev = None
                    continue
                st = "" if r["status"] == "converged" else f" {r['status']}"
                its.append(f"{r['iterations']}{st}")
                e = r["linf_error"]
                order = f" ({math.log2(prev / e):.2f})" if prev and e > 0 else ""
                errs.append(f"{e:.2e}{order}")
                prev = e
            label = f"{k2:g}" if case == "two-materials" else "-"
            lines.append(f"| {label} | " + " | ".join(its) + " | " + " | ".join(errs) + " |")
    revision = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    model = next((line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo") if line.startswith("model name")), "?")
    machine = f"{os.cpu_count()} cores, {model}"
    script = argv[3] if len(argv) == 4 else "bench/reference/conductivity/run.sh"
    if len(argv) == 4:
        rules = sorted({f"{r['criterion']} <= {r['tol']:g}" for r in runs})
        how = f"the solvers named in each title, stopping rule {', '.join(rules)}"
    else:
        how = "the facade (`--solver auto`) with its default stopping rule"
    threads = ", ".join(str(t) for t in sorted({r["threads"] for r in runs}))
    head = ["# Heat-conduction scenes: iterations and accuracy against Np and contrast", "",
            f"Made by `bash {script} DIR` and `python3 bench/scripts/conductivity_table.py DIR OUT.md"
            f"{'' if len(argv) == 3 else ' ' + script}`; {how}, at {threads} threads; the order is log2 of the "
            "error ratio to the previous Np.",
            ""]
    head.append(f"Commit {revision}, {datetime.date.today().isoformat()}, {machine}.")
    with open(argv[2], "w") as f:
        f.write("\n".join(head + lines) + "\n")
    print(f"wrote {argv[2]} ({len(runs)} runs)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
