#!/usr/bin/env python3
"""Charts of a sphaml study, made from its HDF5 file (results/study.h5):

  speed_accuracy.png   L-inf error against time to solution, one curve per method (the user's chart)
  time_vs_particles.png  time against N_t with the fitted complexity order p (Fig. 8)
  speedup.png          speed-up over single-level serial G-S-S against N_t (Fig. 9)
  history.png          iteration error (Eq. 21) against iteration / cycle (Fig. 5)
  levels.png           AML time against number of sublevels (Figs. 6, 11)
  fields.png           analytical, numerical and error fields on disordered particles (Figs. 10, 12)
  thread_scaling.png   parallel G-S-S speed-up with the Amdahl curve (Fig. 7)

Usage: plot_study.py results/study.h5 [output directory, default: the file's directory]
"""
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

METHOD_STYLE = {
    "sl-gs": ("single level, serial G-S-S", "tab:gray", "s"),
    "sl-gss": ("single level, parallel G-S-S", "tab:brown", "D"),
    "aml-gs": ("AML V(2,2), serial G-S-S", "tab:blue", "o"),
    "aml-gss": ("AML V(2,2), parallel G-S-S", "tab:green", "^"),
    "aml-cg": ("AML-CG (sym. GS)", "tab:red", "v"),
    "lsq2-aml-gmres": ("least-squares operator, AML-GMRES", "tab:purple", "*"),
}


def attr(g, name):
    v = g.attrs[name]
    return v.decode() if isinstance(v, bytes) else v


def load_runs(f):
    runs = []
    for name, g in f["runs"].items():
        r = {k: attr(g, k) for k in g.attrs}
        r["group"] = g
        r["total_s"] = r["setup_s"] + r["solve_s"]
        runs.append(r)
    return runs


def select(runs, **kw):
    out = [r for r in runs if all(r[k] == v for k, v in kw.items())]
    return sorted(out, key=lambda r: r["np"])


def etas(runs):
    return sorted({float(r["eta"]) for r in runs})


def eta_label(eta):
    return "uniform (η = 0)" if eta == 0 else f"disordered (η = {eta:g})"


def speed_accuracy(runs, out):
    cases = sorted({r["case"] for r in runs})
    es = etas(runs)
    fig, axes = plt.subplots(len(cases), len(es), figsize=(6.2 * len(es), 4.8 * len(cases)), squeeze=False)
    for i, c in enumerate(cases):
        for j, eta in enumerate(es):
            ax = axes[i][j]
            for m, (label, color, marker) in METHOD_STYLE.items():
                rs = [r for r in select(runs, case=c, method=m) if float(r["eta"]) == eta and r["total_s"] > 0]
                if not rs:
                    continue
                t = [r["total_s"] for r in rs]
                e = [r["linf_error"] for r in rs]
                ax.loglog(t, e, marker=marker, color=color, label=label)
                for r in rs:
                    ax.annotate(str(r["np"]), (r["total_s"], r["linf_error"]), textcoords="offset points",
                                xytext=(4, 3), fontsize=7, color=color)
            ax.set_xlabel("time to solution: setup + solve [s]")
            ax.set_ylabel("L∞ error against Ψ")
            ax.set_title(f"{c}, {eta_label(eta)}; labels: Np")
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize=8)
    fig.suptitle("Speed against accuracy (quintic spline, κ = 1; Brookshaw operator unless labelled least-squares)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "speed_accuracy.png"), dpi=110)
    plt.close(fig)


def time_vs_particles(f, runs, out):
    es = etas(runs)
    fig, axes = plt.subplots(1, len(es), figsize=(6.2 * len(es), 4.8), squeeze=False)
    for j, eta in enumerate(es):
        ax = axes[0][j]
        for m, (label, color, marker) in METHOD_STYLE.items():
            rs = [r for r in select(runs, case="C1", method=m) if float(r["eta"]) == eta and r["total_s"] > 0]
            if not rs:
                continue
            nt = [r["group"]["psi"].shape[0] for r in rs]
            fit_name = f"C1_eta{'0' if eta == 0 else format(eta, 'g')}_{m}"
            p = f["fits"][fit_name].attrs["p"] if fit_name in f["fits"] else float("nan")
            ax.loglog(nt, [r["total_s"] for r in rs], marker=marker, color=color, label=f"{label}: p = {p:.3f}")
        ax.set_xlabel("N_t, particles including the boundary")
        ax.set_ylabel("setup + solve time [s]")
        ax.set_title(f"C1, {eta_label(eta)}: t = c N_t^p, fitted over Np ≥ 32")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "time_vs_particles.png"), dpi=110)
    plt.close(fig)


def speedup(runs, out):
    es = etas(runs)
    fig, axes = plt.subplots(1, len(es), figsize=(6.2 * len(es), 4.8), squeeze=False)
    for j, eta in enumerate(es):
        ax = axes[0][j]
        base = {r["np"]: r for r in select(runs, case="C1", method="sl-gs") if float(r["eta"]) == eta}
        for m, (label, color, marker) in METHOD_STYLE.items():
            if m == "sl-gs":
                continue
            rs = [r for r in select(runs, case="C1", method=m) if float(r["eta"]) == eta and r["np"] in base]
            if not rs:
                continue
            nt = [r["group"]["psi"].shape[0] for r in rs]
            ax.semilogy(nt, [base[r["np"]]["total_s"] / r["total_s"] for r in rs], marker=marker, color=color,
                        label=label)
        ax.set_xscale("log")
        ax.set_xlabel("N_t, particles including the boundary")
        ax.set_ylabel("S_p = t(single level serial G-S-S) / t(method)")
        ax.set_title(f"C1, {eta_label(eta)}")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "speedup.png"), dpi=110)
    plt.close(fig)


def history(runs, out):
    es = etas(runs)
    fig, axes = plt.subplots(1, 2, figsize=(12.4, 4.8), squeeze=False)
    for k, (methods, xlabel) in enumerate(((("sl-gs", "sl-gss"), "iteration"), (("aml-gs", "aml-cg"), "cycle / iteration"))):
        ax = axes[0][k]
        for m in methods:
            label, color, _ = METHOD_STYLE[m]
            for eta, ls in zip(es, ("-", "--")):
                rs = [r for r in select(runs, case="C1", method=m) if float(r["eta"]) == eta]
                if not rs:
                    continue
                r = rs[-1]
                h = np.asarray(r["group"]["history"])
                ax.semilogy(np.arange(1, len(h) + 1), h, ls, color=color,
                            label=f"{label}, Np = {r['np']}, η = {eta:g}")
        ax.set_xlabel(xlabel)
        ax.set_ylabel("iteration error L2^l / L2^1 (Eq. 21); CG: relative residual")
        ax.set_title("C1: single level" if k == 0 else "C1: AML")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "history.png"), dpi=110)
    plt.close(fig)


def levels(f, out):
    if "levels_study" not in f:
        return
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    for name, g in f["levels_study"].items():
        eta = float(g.attrs["eta"])
        ax.semilogy(np.asarray(g["sublevels"]), np.asarray(g["seconds"]), "o-" if eta == 0 else "s--",
                    label=f"{attr(g, 'case')}, {eta_label(eta)}, Np = {g.attrs['np']}")
    ax.set_xlabel("number of AML sublevels N_L")
    ax.set_ylabel("setup + solve time [s]")
    ax.set_title("AML V(2,2), serial G-S-S, against sublevels (Figs. 6, 11)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "levels.png"), dpi=110)
    plt.close(fig)


def fields(f, runs, out):
    es = [e for e in etas(runs) if e > 0]
    if not es:
        return
    eta = es[-1]
    cases = sorted({r["case"] for r in runs})
    fig, axes = plt.subplots(len(cases), 3, figsize=(15, 4.4 * len(cases)), squeeze=False)
    for i, c in enumerate(cases):
        rs = [r for r in select(runs, case=c, method="aml-gs") if float(r["eta"]) == eta]
        rs = [r for r in rs if r["np"] <= 64] or rs
        r = rs[-1]
        sc = f["scenes"][attr(r["group"], "scene")]
        x, y = np.asarray(sc["x"]), np.asarray(sc["y"])
        panels = ((np.asarray(sc["exact"]), "analytical Ψ"), (np.asarray(r["group"]["psi"]), "numerical ψ"),
                  (np.asarray(r["group"]["error"]), "error ψ − Ψ"))
        lim = max(abs(panels[0][0]).max(), abs(panels[1][0]).max())
        for j, (v, title) in enumerate(panels):
            ax = axes[i][j]
            kw = dict(vmin=-lim, vmax=lim, cmap="viridis") if j < 2 else dict(cmap="coolwarm",
                                                                               vmin=-abs(v).max(), vmax=abs(v).max())
            s = ax.scatter(x, y, c=v, s=9, **kw)
            ax.set_aspect("equal")
            ax.set_xlabel("x")
            ax.set_ylabel("y")
            ax.set_title(f"{c}: {title}, Np = {r['np']}, η = {eta:g}")
            fig.colorbar(s, ax=ax, shrink=0.85)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fields.png"), dpi=100)
    plt.close(fig)


def thread_scaling(f, out):
    if "thread_scaling" not in f:
        return
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    taus = np.arange(1, 29)
    for (name, g), color in zip(f["thread_scaling"].items(), ("tab:blue", "tab:red")):
        t = np.asarray(g["threads"])
        s = np.asarray(g["speedup"])
        fp = float(g.attrs["parallel_fraction"])
        eta = float(g.attrs["eta"])
        ax.plot(t, s, "o", color=color, label=f"measured, {eta_label(eta)}, Np = {g.attrs['np']}")
        ax.plot(taus, 1 / ((1 - fp) + fp / taus), "--", color=color, label=f"Amdahl fit f_p = {fp:.2f}")
    ax.plot(taus, 1 / (0.1 + 0.9 / taus), ":", color="k", label="paper: f_p = 0.90")
    ax.set_xlabel("threads τ")
    ax.set_ylabel("S_τ = t(serial G-S-S) / t(parallel G-S-S, τ threads)")
    ax.set_title("Thread scaling of single-level G-S-S (Fig. 7)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "thread_scaling.png"), dpi=110)
    plt.close(fig)


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    path = sys.argv[1]
    out = sys.argv[2] if len(sys.argv) > 2 else os.path.dirname(os.path.abspath(path))
    os.makedirs(out, exist_ok=True)
    with h5py.File(path, "r") as f:
        runs = load_runs(f)
        if not runs:
            sys.exit(f"plot_study: {path} holds no runs")
        speed_accuracy(runs, out)
        time_vs_particles(f, runs, out)
        speedup(runs, out)
        history(runs, out)
        levels(f, out)
        fields(f, runs, out)
        thread_scaling(f, out)
    print(f"plot_study: wrote 7 charts to {out}")


if __name__ == "__main__":
    main()
