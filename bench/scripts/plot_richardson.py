#!/usr/bin/env python3
"""Chart of sphaml-richardson --all: the sensor Linf error against Np, one line per
extrapolation level m (solid while trusted, dotted above the trusted levels), one panel per
case, quadruple precision overlaid on the least-squares uniform panels.

usage: plot_richardson.py richardson.json OUT_DIR   (writes OUT_DIR/richardson.png)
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
    cases = [c for c in data["cases"] if c["has_exact"] and c["orders"] == "given"]
    if not cases:
        print("plot_richardson: no case with an exact solution and given orders", file=sys.stderr)
        return 1
    panels = []  # (operator, eta, case) in the order met
    for c in cases:
        key = (c["operator"], c["eta"], c["case"])
        if key not in panels:
            panels.append(key)
    cols = 2
    rows = (len(panels) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(11, 3.6 * rows), squeeze=False)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, key in enumerate(panels):
        ax = axes[i // cols][i % cols]
        for c in cases:
            if (c["operator"], c["eta"], c["case"]) != key:
                continue
            quad = c["precision"] == "quad"
            for m, errors in enumerate(c["sensor_linf"]):
                pts = [(n, e) for n, e in zip(c["np"], errors) if e is not None and e > 0]
                if not pts:
                    continue
                xs, ys = zip(*pts)
                style = "-" if m <= c["trusted_levels"] else ":"
                ax.plot(xs, ys, style, marker="x" if quad else "o", markersize=3 if quad else 4,
                        color=colours[m % len(colours)], alpha=0.6 if quad else 1.0,
                        label=("quad " if quad else "") + f"m = {m}")
        op = "least squares" if key[0] == "lsq2" else "Brookshaw"
        ax.set_title(f"{key[2]}, {op}, eta = {key[1]:g}", fontsize=10)
        ax.set_xscale("log", base=2)
        ax.set_yscale("log")
        ax.set_xlabel("Np")
        ax.set_ylabel("sensor Linf error")
        ax.grid(True, which="major", alpha=0.3)
        ax.legend(fontsize=6, ncol=2)
    for j in range(len(panels), rows * cols):
        axes[j // cols][j % cols].axis("off")
    fig.suptitle("Repeated Richardson extrapolation at the 49 sensors (dotted: above the trusted levels)",
                 fontsize=11)
    fig.tight_layout()
    os.makedirs(sys.argv[2], exist_ok=True)
    out = os.path.join(sys.argv[2], "richardson.png")
    tmp = out + ".tmp.png"
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, out)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
