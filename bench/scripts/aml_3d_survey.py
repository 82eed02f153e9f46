#!/usr/bin/env python3
"""The AML on 3D matrices: every C/F splitting x interpolation x P_max on C1-3D.

For each Np and disorder, runs `sphaml-solve --dim 3` once per configuration, AML-CG with
V(1,1) hybrid Gauss-Seidel (forward before, backward after: a symmetric cycle) to
||b - Ax||/||b|| <= tol, and records levels, grid and operator complexity, setup and solve
time, CG iterations and peak resident memory. A run that fails (not converged, an error, more
memory than --memory-gib, longer than --timeout) is kept as a failure with its reason.

    aml_3d_survey.py SOLVE --np 32 64 --out bench/reference/aml_3d/survey
writes SURVEY.json and SURVEY.md.
"""
import argparse
import json
import os
import resource
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from reference_output import identity, write_json_and_markdown  # noqa: E402

SPLITS = [("rs", []), ("rs-1pass", ["--no-second-pass"]), ("pmis", []), ("hmis", [])]
INTERPOLATIONS = ["standard", "direct", "extended-i"]
P_MAX = [0, 4]


def run_one(solve, np_, eta, threads, split, extra, interp, p_max, tol, memory_gib, timeout, operator):
    split_arg = "rs" if split.startswith("rs") else split
    cmd = [solve, "--dim", "3", "--case", "C1", "--np", str(np_), "--eta", str(eta), "--threads", str(threads),
           "--operator", operator,
           "--solver", "aml-cg" if operator == "brookshaw" else "aml-gmres",
           "--criterion", "residual", "--tol", str(tol), "--max-iter", "200",
           "--split", split_arg, "--interpolation", interp, "--p-max", str(p_max),
           "--nu1", "1", "--nu2", "1", "--backward-post", "--smoother", "hybrid-gs", "--json"] + extra
    limit = int(memory_gib * 2**30)

    def cap():
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))

    row = {"np": np_, "eta": eta, "split": split, "interpolation": interp, "p_max": p_max, "operator": operator,
           "command": " ".join(cmd)}
    t0 = time.monotonic()
    try:
        out = subprocess.run(cmd, capture_output=True, text=True, preexec_fn=cap, timeout=timeout)
    except subprocess.TimeoutExpired:
        row.update(status="timeout", reason=f"longer than {timeout} s")
        return row
    row["wall_s"] = time.monotonic() - t0
    if out.returncode not in (0, 3):
        reason = out.stderr.strip().splitlines()[-1] if out.stderr.strip() else f"exit {out.returncode}"
        if "bad_alloc" in out.stderr or out.returncode < 0:
            reason = f"memory: more than {memory_gib} GiB ({reason})"
        row.update(status="error", reason=reason)
        return row
    d = json.loads(out.stdout)
    for k in ("n", "nnz", "status", "iterations", "levels", "grid_complexity", "operator_complexity", "setup_s",
              "solve_s", "assemble_s", "rel_residual", "peak_rss_mb", "linf_error", "threads"):
        row[k] = d.get(k)
    row["setup_phases"] = {k: d.get(k) for k in ("setup_strength_s", "setup_split_s", "setup_interpolation_s",
                                                  "setup_galerkin_s", "setup_smoother_s", "setup_coarse_s")}
    row["level_rows"] = d.get("level_rows")
    if d["status"] != "converged":
        row["reason"] = d.get("message", d["status"])
    return row


def markdown(rows, meta):
    lines = [f"# AML on 3D matrices: C1-3D, {meta['operator']} operator", "",
             f"Commit {meta['commit']}, {meta['date']}, {meta['machine']}, {meta['threads']} threads. Command:", "",
             "```", meta["command"], "```", "",
             "Each run: `sphaml-solve --dim 3` with AML-" + ("CG" if meta["operator"] == "brookshaw" else "GMRES") +
             ", V(1,1) hybrid Gauss-Seidel with backward post-smoothing, to ||b - Ax||/||b|| <= " +
             f"{meta['tol']:g}. Times in seconds, memory is the process's peak resident set.", ""]
    for np_ in sorted({r["np"] for r in rows}):
        for eta in sorted({r["eta"] for r in rows if r["np"] == np_}):
            block = [r for r in rows if r["np"] == np_ and r["eta"] == eta]
            n = next((r["n"] for r in block if r.get("n")), "?")
            nnz = next((r["nnz"] for r in block if r.get("nnz")), "?")
            lines += [f"## Np {np_}, eta {eta:g} (n = {n}, nnz = {nnz})", "",
                      "| split | interpolation | P_max | levels | grid cx | operator cx | setup s | solve s | "
                      "setup + solve s | its | peak MB | status |",
                      "|---|---|---|---|---|---|---|---|---|---|---|---|"]
            for r in block:
                if r.get("status") in ("timeout", "error"):
                    lines.append(f"| {r['split']} | {r['interpolation']} | {r['p_max']} | | | | | | | | | "
                                 f"**{r['status']}**: {r['reason']} |")
                    continue
                total = r["setup_s"] + r["solve_s"]
                status = r["status"] if r["status"] == "converged" else f"**{r['status']}**"
                lines.append(f"| {r['split']} | {r['interpolation']} | {r['p_max']} | {r['levels']} | "
                             f"{r['grid_complexity']:.2f} | {r['operator_complexity']:.2f} | {r['setup_s']:.2f} | "
                             f"{r['solve_s']:.2f} | {total:.2f} | {r['iterations']} | {r['peak_rss_mb']:.0f} | {status} |")
            ok = [r for r in block if r.get("status") == "converged"]
            if ok:
                best = min(ok, key=lambda r: r["setup_s"] + r["solve_s"])
                lines += ["", f"Fastest: {best['split']} + {best['interpolation']}, P_max {best['p_max']}: "
                              f"{best['setup_s'] + best['solve_s']:.2f} s, {best['iterations']} iterations, "
                              f"operator complexity {best['operator_complexity']:.2f}."]
            lines.append("")
    failures = [r for r in rows if r.get("status") != "converged"]
    lines += ["## Failures", ""]
    if not failures:
        lines.append("None.")
    for r in failures:
        lines.append(f"- Np {r['np']}, eta {r['eta']:g}, {r['split']} + {r['interpolation']} P_max {r['p_max']}: "
                     f"{r.get('status')}: {r.get('reason', '')}")
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("solve", help="path of sphaml-solve")
    ap.add_argument("--np", type=int, nargs="+", default=[32, 64])
    ap.add_argument("--eta", type=float, nargs="+", default=[0.0, 0.499999])
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--tol", type=float, default=1e-8)
    ap.add_argument("--operator", default="brookshaw", choices=["brookshaw", "lsq2"])
    ap.add_argument("--splits", nargs="+", default=[s for s, _ in SPLITS])
    ap.add_argument("--interpolations", nargs="+", default=INTERPOLATIONS)
    ap.add_argument("--p-max", type=int, nargs="+", default=P_MAX)
    ap.add_argument("--memory-gib", type=float, default=20.0)
    ap.add_argument("--timeout", type=float, default=900.0)
    ap.add_argument("--machine", default="2-core Debian 12 VM, 24 GiB")
    ap.add_argument("--out", required=True, help="output path without extension")
    a = ap.parse_args()
    meta = identity("aml_3d_survey.py", a.machine, threads=a.threads, tol=a.tol, operator=a.operator)
    rows = []
    extra = dict(SPLITS)
    for np_ in a.np:
        for eta in a.eta:
            for split in a.splits:
                for interp in a.interpolations:
                    for p_max in a.p_max:
                        r = run_one(a.solve, np_, eta, a.threads, split, extra[split], interp, p_max, a.tol,
                                    a.memory_gib, a.timeout, a.operator)
                        rows.append(r)
                        print(f"np {np_} eta {eta:g} {split:8s} {interp:10s} p_max {p_max}: "
                              f"{r.get('status')} its {r.get('iterations')} oc {r.get('operator_complexity')} "
                              f"setup {r.get('setup_s')} solve {r.get('solve_s')} rss {r.get('peak_rss_mb')} "
                              f"{r.get('reason', '')}", flush=True)
    write_json_and_markdown(a.out, meta, rows, markdown(rows, meta))


if __name__ == "__main__":
    main()
