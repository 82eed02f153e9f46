#!/usr/bin/env python3
"""Checks that a study file holds every group, dataset and attribute the results format
promises. Exit 0 when it does, 1 with the first missing item otherwise.
Usage: check_study.py results/study.h5
       check_study.py --heat results/heat.h5   (the heat section: its scenes, dimensions and methods,
                                               and the least-squares operator's order in 2D)"""
import sys

import h5py

RUN_ATTRS = ["case", "np", "eta", "kappa", "seed", "theta", "epsilon", "cycle", "nu1", "nu2", "threads",
             "compiler", "git_revision", "date", "method", "status", "iterations", "setup_s", "solve_s",
             "assemble_s", "linf_error", "l2_error", "sensor_linf_error", "observed_order_linf", "scene", "operator"]
RUN_DATA = ["x", "y", "boundary", "sensor", "exact", "psi", "error", "history", "residual_history", "sensor_errors"]
AML_DATA = ["level_rows", "level_nonzeros"]
SCENE_DATA = ["x", "y", "boundary", "sensor", "exact"]
METHODS = {"sl-gs", "sl-gss", "aml-gs", "aml-gss", "aml-cg", "lsq2-aml-gmres"}


def fail(msg):
    print("check_study: " + msg)
    sys.exit(1)


HEAT_CASES = {"insulated", "heated-wall", "insulated-box", "smooth-k", "two-materials"}
HEAT_METHODS = {2: {"sl-gss", "aml-cg", "lsq2-aml-gmres"}, 3: {"aml-cg-fast", "lsq2-aml-gmres-fast"}}


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def check_heat(path):
    """Every heat scene in 2D and 3D with its methods; the Krylov runs converged; the
    least-squares operator's observed L-inf order in 2D above 1.3 from Np 16 on for the
    scenes of smooth data (second order in the unit tests; the tiny sizes are noisy)."""
    with h5py.File(path, "r") as f:
        for g in ("runs", "scenes"):
            if g not in f:
                fail(f"missing group /{g}")
        seen = {}
        for name, g in f["runs"].items():
            a = g.attrs
            for key in RUN_ATTRS + ["dim"]:
                if key not in a:
                    fail(f"run {name} lacks attribute {key}")
            for d in RUN_DATA:
                if d not in g:
                    fail(f"run {name} lacks dataset {d}")
            case, dim, method = text(a["case"]), int(a["dim"]), text(a["method"])
            if case in ("smooth-k", "two-materials") and "conductivity" not in a:
                fail(f"run {name} lacks attribute conductivity")
            seen.setdefault(case, {}).setdefault(dim, set()).add(method)
            if not method.startswith("sl-") and text(a["status"]) != "converged":
                fail(f"run {name}: {text(a['status'])}")
            order = float(a["observed_order_linf"])
            if (dim == 2 and method == "lsq2-aml-gmres" and case in ("insulated", "heated-wall", "smooth-k")
                    and int(a["np"]) >= 16 and not order > 1.3):
                fail(f"run {name}: observed L-inf order {order:.2f}, expected > 1.3")
        if set(seen) != HEAT_CASES:
            fail(f"scenes {sorted(seen)} differ from {sorted(HEAT_CASES)}")
        for case, dims in seen.items():
            for dim, methods in dims.items():
                if methods != HEAT_METHODS[dim]:
                    fail(f"{case} in {dim}D: methods {sorted(methods)} differ from {sorted(HEAT_METHODS[dim])}")
        for name, g in f["scenes"].items():
            if text(g.attrs["case"]) == "two-materials" and "k2" not in g.attrs:
                fail(f"scene {name} lacks attribute k2")
        print(f"check_study: heat section, {len(f['runs'])} runs, {len(f['scenes'])} scenes: complete")


def main():
    if len(sys.argv) == 3 and sys.argv[1] == "--heat":
        check_heat(sys.argv[2])
        return
    with h5py.File(sys.argv[1], "r") as f:
        for g in ("runs", "scenes", "fits", "thread_scaling", "levels_study"):
            if g not in f:
                fail(f"missing group /{g}")
        for a in ("compiler", "git_revision", "date"):
            if a not in f.attrs:
                fail(f"missing root attribute {a}")
        methods = set()
        for name, g in f["runs"].items():
            for a in RUN_ATTRS:
                if a not in g.attrs:
                    fail(f"run {name} lacks attribute {a}")
            for d in RUN_DATA + (AML_DATA if g.attrs["method"].decode().startswith("aml") else []):
                if d not in g:
                    fail(f"run {name} lacks dataset {d}")
            scene = f["scenes"][g.attrs["scene"].decode()]
            if scene["x"].shape != g["psi"].shape:
                fail(f"run {name}: psi and particles differ in size")
            methods.add(g.attrs["method"].decode())
            if g.attrs["status"].decode() == "converged" and len(g["history"]) == 0:
                fail(f"run {name}: empty history")
        if methods != METHODS:
            fail(f"methods {sorted(methods)} differ from {sorted(METHODS)}")
        for name, g in f["scenes"].items():
            for d in SCENE_DATA:
                if d not in g:
                    fail(f"scene {name} lacks dataset {d}")
            if int(sum(g["sensor"][()])) != 49:
                fail(f"scene {name} has {int(sum(g['sensor'][()]))} sensors, expected 49")
        for name, g in f["thread_scaling"].items():
            for a in ("parallel_fraction", "predicted_speedup_28"):
                if a not in g.attrs:
                    fail(f"thread_scaling/{name} lacks {a}")
        print(f"check_study: {len(f['runs'])} runs, {len(f['scenes'])} scenes: complete")


if __name__ == "__main__":
    main()
