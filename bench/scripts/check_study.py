#!/usr/bin/env python3
"""Checks that a study file holds every group, dataset and attribute the results format
promises. Exit 0 when it does, 1 with the first missing item otherwise.
Usage: check_study.py results/study.h5"""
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


def main():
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
