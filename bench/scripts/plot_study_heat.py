#!/usr/bin/env python3
"""The heat section's charts from heat.h5 (sphaml-study --sections heat).

    plot_study_heat.py results/heat.h5 results
writes, one panel per scene (insulated, heated-wall, insulated-box, smooth-k, two-materials):
  results/speed_accuracy_heat.png  L-inf error against setup + solve time, a line per method,
                                   dimension and disorder, each point labelled with its Np;
  results/iterations_heat.png      iterations against Np for the same lines (single level
                                   left out: thousands of sweeps).
Runs that did not converge are left out of both charts (the summary lists them).
"""
import os
import sys

import h5py

CASES = ("insulated", "heated-wall", "insulated-box", "smooth-k", "two-materials")
COLOURS = {"sl-gss": "tab:grey", "aml-cg": "tab:blue", "aml-cg-fast": "tab:blue",
           "lsq2-aml-gmres": "tab:red", "lsq2-aml-gmres-fast": "tab:red"}


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def read_runs(path):
    rows = []
    with h5py.File(path, "r") as f:
        for g in f["runs"].values():
            a = g.attrs
            if text(a["status"]) != "converged":
                continue
            rows.append({"case": text(a["case"]), "dim": int(a["dim"]), "method": text(a["method"]),
                         "eta": float(a["eta"]), "np": int(a["np"]), "iterations": int(a["iterations"]),
                         "seconds": float(a["setup_s"]) + float(a["solve_s"]),
                         "linf_error": float(a["linf_error"])})
    rows.sort(key=lambda r: (r["case"], r["dim"], r["method"], r["eta"], r["np"]))
    return rows


def lines(rows, case):
    """The runs of one scene grouped by (dim, method, eta), in Np order."""
    out = {}
    for r in rows:
        if r["case"] == case:
            out.setdefault((r["dim"], r["method"], r["eta"]), []).append(r)
    return out


def draw(rows, path, x_of, y_of, xlabel, ylabel, title, logx, skip_single, label_np):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(2, 3, figsize=(15, 8.5))
    axes = axes.ravel()
    for ax, case in zip(axes, CASES):
        for (dim, method, eta), pts in sorted(lines(rows, case).items()):
            if skip_single and method.startswith("sl-"):
                continue
            style = ("-" if eta == 0.0 else "--") if dim == 2 else (":" if eta == 0.0 else "-.")
            marker = "o" if dim == 2 else "^"
            xs, ys = [x_of(r) for r in pts], [y_of(r) for r in pts]
            ax.plot(xs, ys, style, marker=marker, color=COLOURS.get(method, "tab:green"),
                    label=f"{dim}D {method}, eta {eta:g}")
            if label_np:
                for r, x, y in zip(pts, xs, ys):
                    ax.annotate(str(r["np"]), (x, y), fontsize=6, textcoords="offset points", xytext=(2, 2))
        if logx:
            ax.set_xscale("log")
        ax.set_yscale("log" if ylabel.startswith("L-inf") else "linear")
        ax.set_title(f"{case}: {title}", fontsize=9)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.grid(True, which="both", alpha=0.3)
    handles, labels = [], []
    for ax in axes[:len(CASES)]:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            if lab not in labels:
                handles.append(h)
                labels.append(lab)
    axes[-1].axis("off")
    axes[-1].legend(handles, labels, fontsize=8, loc="center")
    fig.tight_layout()
    fig.savefig(path + ".tmp.png", dpi=100)
    os.replace(path + ".tmp.png", path)


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: plot_study_heat.py HEAT_H5 OUT_DIR")
    rows = read_runs(sys.argv[1])
    if not rows:
        sys.exit(f"plot_study_heat: no converged run in {sys.argv[1]}")
    os.makedirs(sys.argv[2], exist_ok=True)
    draw(rows, os.path.join(sys.argv[2], "speed_accuracy_heat.png"), lambda r: r["seconds"],
         lambda r: r["linf_error"], "setup + solve s", "L-inf error", "error against time (labels: Np)",
         True, False, True)
    draw(rows, os.path.join(sys.argv[2], "iterations_heat.png"), lambda r: r["np"], lambda r: r["iterations"],
         "Np", "iterations", "iterations against Np", True, True, False)


if __name__ == "__main__":
    main()
