#!/usr/bin/env python3
"""Charts of sphaml-timestep --json: iterations and seconds (setup + solve) per step against the
step, one line per reuse policy, and, when the run had --order, the error at the end against dt
with the slopes 1 and 2 for reference.

usage: plot_timestep.py NAME.json OUT_DIR   (writes OUT_DIR/NAME.png, and OUT_DIR/NAME_order.png
                                             when the run had --order)
"""
import json
import os
import sys


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("SKIP: matplotlib is not installed")
        return 0
    with open(sys.argv[1]) as f:
        data = json.load(f)
    policies = data.get("policies", [])
    if not policies:
        print("plot_timestep: no policy in " + sys.argv[1], file=sys.stderr)
        return 1
    title = "%s%s, Np %d, %s, %s, dt %g, single vortex U = %g" % (
        data["scene"], "-3D" if data["dim"] == 3 else "", data["np"], data["operator"], data["scheme"], data["dt"],
        data["speed"])
    fig, (ax_it, ax_s) = plt.subplots(1, 2, figsize=(12, 4.2))
    for p in policies:
        steps = [s["step"] for s in p["steps"]]
        ax_it.plot(steps, [s["iterations"] for s in p["steps"]], label=p["policy"], lw=1.2)
        ax_s.plot(steps, [s["setup_seconds"] + s["solve_seconds"] for s in p["steps"]], label=p["policy"], lw=1.0)
    ax_it.set_xlabel("step")
    ax_it.set_ylabel("iterations of the inner solve")
    ax_s.set_xlabel("step")
    ax_s.set_ylabel("setup + solve seconds")
    ax_s.set_yscale("log")
    for ax in (ax_it, ax_s):
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    stem = os.path.splitext(os.path.basename(sys.argv[1]))[0]
    os.makedirs(sys.argv[2], exist_ok=True)
    out = os.path.join(sys.argv[2], stem + ".png")
    fig.savefig(out, dpi=120)
    print("wrote " + out)
    order = data.get("order")
    if order:
        fig, ax = plt.subplots(figsize=(5.5, 4.2))
        dts, errors = order["dt"], order["error_relative"]
        ax.loglog(dts, errors, "o-", label=data["scheme"])
        for slope, style in ((1, ":"), (2, "--")):
            ax.loglog(dts, [errors[0] * (d / dts[0]) ** slope for d in dts], "k" + style, lw=0.8,
                      label="slope %d" % slope)
        ax.set_xlabel("dt")
        ax.set_ylabel("max |psi - Psi| / max |Psi| at the end")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
        ax.set_title(title, fontsize=8)
        fig.tight_layout()
        out = os.path.join(sys.argv[2], stem + "_order.png")
        fig.savefig(out, dpi=120)
        print("wrote " + out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
