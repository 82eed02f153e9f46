#!/usr/bin/env python3
"""Charts of the stability sweeps (sphaml-study --stability), from results/stability.h5:

  stability_theta_epsilon.png  heat maps of convergence factor and time over (theta, epsilon)
  stability_eta_kappa.png      heat maps of convergence factor and time over (eta, kappa), both operators
  stability_accuracy.png       L-inf error against eta and against kappa (operators, kernels, sizes)
  stability_smoothers.png      convergence factor of every smoother x cycle x nu
  stability_gss_threads.png    the racy parallel G-S-S repeated at 1 and 2 threads: cycles and deviation
  stability_conductivity.png   two materials: iterations of every solver and L-inf error of every
                               operator x treatment against the contrast k2, uniform and disordered

A cell of a heat map whose run did not converge is marked with its status; a factor >= 0.5 is
outlined (the limit the summary flags).

Usage: plot_stability.py results/stability.h5 [output directory, default: the file's directory]
"""
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

SHORT_STATUS = {"max_iterations": "max", "diverged": "div", "stagnated": "stag", "breakdown": "brk",
                "non_finite": "nan", "error": "err"}


def load(path):
    with h5py.File(path, "r") as f:
        st = f["stability"]
        limit = float(st.attrs["factor_limit"])
        runs = []
        for g in st["runs"].values():
            r = {}
            for k, v in g.attrs.items():
                r[k] = v.decode() if isinstance(v, bytes) else v.item() if hasattr(v, "item") else v
            r["total_s"] = r["setup_s"] + r["solve_s"]
            runs.append(r)
    return runs, limit


def select(runs, **kw):
    return [r for r in runs if all(r[k] == v for k, v in kw.items())]


def median(values):
    values = [v for v in values if np.isfinite(v)]
    return float(np.median(values)) if values else np.nan


def heat(ax, xs, ys, cell, title, xlabel, ylabel, limit=None, log=False, cmap="viridis"):
    """cell(x, y) -> (value, status) ; draws values with the status of failed cells."""
    z = np.full((len(ys), len(xs)), np.nan)
    marks = {}
    for j, y in enumerate(ys):
        for i, x in enumerate(xs):
            v, status = cell(x, y)
            z[j, i] = v
            if status != "converged":
                marks[(j, i)] = SHORT_STATUS.get(status, status)
    data = np.log10(z) if log else z
    im = ax.imshow(data, origin="lower", aspect="auto", cmap=cmap)
    plt.colorbar(im, ax=ax, label=("log10 " if log else "") + title.split(",")[0])
    ax.set_xticks(range(len(xs)), [f"{x:g}" for x in xs])
    ax.set_yticks(range(len(ys)), [f"{y:g}" for y in ys])
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=9)
    for j in range(len(ys)):
        for i in range(len(xs)):
            text = marks.get((j, i), "-" if np.isnan(z[j, i]) else f"{z[j, i]:.2g}")
            ax.text(i, j, text, ha="center", va="center", fontsize=6, color="white" if (j, i) in marks else "black",
                    bbox=dict(facecolor="red", alpha=0.6, lw=0) if (j, i) in marks else None)
            if limit is not None and np.isfinite(z[j, i]) and z[j, i] >= limit:
                ax.add_patch(plt.Rectangle((i - 0.5, j - 0.5), 1, 1, fill=False, ec="red", lw=1.5))


def worst_status(rs):
    bad = [r["status"] for r in rs if r["status"] != "converged"]
    return bad[0] if bad else ("converged" if rs else "missing")


def factor_and_time_maps(runs, limit, panel_keys, x_key, y_key, labels, title, path):
    """One column of heat maps per value of panel_keys: convergence factor on top, time below,
    over (x_key, y_key); several runs in a cell (seeds) give their median."""
    combos = sorted({tuple(r[k] for k in panel_keys) for r in runs})
    xs = sorted({r[x_key] for r in runs})
    ys = sorted({r[y_key] for r in runs})
    fig, axes = plt.subplots(2, len(combos), figsize=(4.6 * len(combos), 7.5), squeeze=False)
    for c, combo in enumerate(combos):
        panel = select(runs, **dict(zip(panel_keys, combo)))
        name = ", ".join(f"{k}={v:g}" if isinstance(v, (int, float)) else f"{v}" for k, v in zip(panel_keys, combo))

        def cell(key):
            def f(x, y):
                rs = select(panel, **{x_key: x, y_key: y})
                return median([r[key] for r in rs if r["status"] == "converged"]), worst_status(rs)
            return f
        heat(axes[0][c], xs, ys, cell("convergence_factor"), f"factor, {name}", labels[0], labels[1], limit=limit)
        heat(axes[1][c], xs, ys, cell("total_s"), f"setup+solve s, {name}", labels[0], labels[1], log=True,
             cmap="magma_r")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def theta_epsilon(runs, limit, out):
    factor_and_time_maps(select(runs, sweep="theta_epsilon"), limit, ("np", "eta"), "epsilon", "theta",
                         ("epsilon (Eq. 28)", "theta (Eq. 24)"),
                         "AML V(2,2) serial GS, C1: strength threshold theta against interpolation test epsilon",
                         os.path.join(out, "stability_theta_epsilon.png"))


def eta_kappa(runs, limit, out):
    factor_and_time_maps(select(runs, sweep="eta_kappa"), limit, ("np", "operator"), "eta", "kappa",
                         ("eta", "kappa"),
                         "AML V(2,2) serial GS, C1: disorder eta against smoothing length kappa (median of seeds)",
                         os.path.join(out, "stability_eta_kappa.png"))


def accuracy(runs, out):
    ek = select(runs, sweep="eta_kappa", status="converged")
    kn = select(runs, sweep="kernel", status="converged")
    nps = sorted({r["np"] for r in ek})
    fig, axes = plt.subplots(1, 3, figsize=(16, 4.8))
    styles = {"brookshaw": "-", "lsq2": "--"}
    for np_, marker in zip(nps, "os^v"):
        for op in ("brookshaw", "lsq2"):
            for kappa in sorted({r["kappa"] for r in ek}):
                rs = select(ek, np=np_, operator=op, kappa=kappa)
                etas = sorted({r["eta"] for r in rs})
                if not etas:
                    continue
                err = [median([r["linf_error"] for r in rs if r["eta"] == e]) for e in etas]
                axes[0].semilogy(etas, err, styles[op], marker=marker, label=f"{op}, kappa={kappa:g}, Np={np_}")
            for eta in (0.0, max(r["eta"] for r in ek)):
                rs = select(ek, np=np_, operator=op, eta=eta)
                ks = sorted({r["kappa"] for r in rs})
                err = [median([r["linf_error"] for r in rs if r["kappa"] == k]) for k in ks]
                axes[1].semilogy(ks, err, styles[op], marker=marker, label=f"{op}, eta={eta:g}, Np={np_}")
        for kernel in sorted({r["kernel"] for r in kn}):
            for eta in sorted({r["eta"] for r in kn}):
                rs = sorted(select(kn, np=np_, kernel=kernel, eta=eta), key=lambda r: r["kappa"])
                axes[2].semilogy([r["kappa"] for r in rs], [r["linf_error"] for r in rs], marker=marker,
                                 ls="-" if eta == 0 else ":", label=f"{kernel}, eta={eta:g}, Np={np_}")
    axes[0].set(xlabel="disorder eta", ylabel="L-inf error (median of seeds)", title="accuracy against disorder")
    axes[1].set(xlabel="kappa (h = kappa dx)", ylabel="L-inf error", title="accuracy against smoothing length")
    axes[2].set(xlabel="kappa", ylabel="L-inf error", title="kernels (Brookshaw operator)")
    for ax in axes:
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=5.5, ncol=2)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "stability_accuracy.png"), dpi=110)
    plt.close(fig)


def smoothers(runs, limit, out):
    sc = select(runs, sweep="smoother_cycle")
    combos = sorted({(r["np"], r["eta"]) for r in sc})
    methods = []
    for r in sc:
        key = (r["smoother"], r["omega"] if r["smoother"] == "jacobi" else None)
        if key not in methods:
            methods.append(key)
    cols = [(c, nu) for c in ("V", "W", "F") for nu in sorted({r["nu"] for r in sc})]
    fig, axes = plt.subplots(1, len(combos), figsize=(4.8 * len(combos), 4.2), squeeze=False)
    for c, (np_, eta) in enumerate(combos):
        def cell(ci, mi):
            cycle, nu = cols[ci]
            sm, om = methods[mi]
            rs = [r for r in select(sc, np=np_, eta=eta, cycle=cycle, nu=nu, smoother=sm)
                  if om is None or r["omega"] == om]
            return (rs[0]["convergence_factor"] if rs else np.nan), worst_status(rs)
        ax = axes[0][c]
        heat(ax, list(range(len(cols))), list(range(len(methods))), cell, f"factor, Np={np_}, eta={eta:g}",
             "cycle(nu, nu)", "smoother", limit=limit)
        ax.set_xticks(range(len(cols)), [f"{cy}({nu},{nu})" for cy, nu in cols], fontsize=7)
        ax.set_yticks(range(len(methods)), [sm if om is None else f"{sm} w={om:g}" for sm, om in methods], fontsize=7)
    fig.suptitle("AML convergence factor by smoother and cycle, C1")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "stability_smoothers.png"), dpi=110)
    plt.close(fig)


def gss_threads(runs, out):
    gt = select(runs, sweep="gss_threads")
    combos = sorted({(r["solver"], r["np"], r["eta"]) for r in gt})
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.4))
    for k, (solver, np_, eta) in enumerate(combos):
        for t in sorted({r["threads"] for r in gt}):
            rs = sorted(select(gt, solver=solver, np=np_, eta=eta, threads=t), key=lambda r: r["repetition"])
            x = [k + 0.15 * (t - 1.5) + 0.02 * r["repetition"] for r in rs]
            label = f"{t} thread{'s' if t > 1 else ''}" if k == 0 else None
            color = "tab:blue" if t == 1 else "tab:orange"
            axes[0].scatter(x, [r["iterations"] for r in rs], color=color, label=label, s=14)
            axes[1].scatter(x, [max(r["deviation"], 1e-17) for r in rs], color=color, label=label, s=14)
    names = [f"{'AML' if s == 'aml' else 'single'} Np={n}\neta={e:g}" for s, n, e in combos]
    for ax in axes:
        ax.set_xticks(range(len(combos)), names, fontsize=7)
        ax.grid(True, alpha=0.3)
        ax.legend()
    axes[0].set(ylabel="iterations / cycles to 1e-8", title="parallel G-S-S: iteration count per repetition")
    axes[1].set_yscale("log")
    axes[1].set(ylabel="max |psi - psi(first 1-thread run)| / max |psi|  (1e-17 = identical)",
                title="run-to-run deviation of the solution")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "stability_gss_threads.png"), dpi=110)
    plt.close(fig)


def conductivity(runs, out):
    cs = select(runs, sweep="conductivity")
    if not cs:
        return False
    np_ = max(r["np"] for r in cs if r["solver"] != "gs")
    etas = sorted({r["eta"] for r in cs})
    fig, axes = plt.subplots(2, len(etas), figsize=(6.5 * len(etas), 8.4), squeeze=False)
    styles = {"harmonic": "-", "arithmetic": ":", "interface": "--"}
    colors = {"brookshaw": "tab:blue", "lsq2": "tab:green"}
    markers = {"aml gs": "o", "aml jacobi": "s", "aml-cg sgs": "^", "aml-gmres gs": "D", "gs gs": "x"}
    for col, eta in enumerate(etas):
        ax_it, ax_err = axes[0][col], axes[1][col]
        for op in ("brookshaw", "lsq2"):
            for tr in ("harmonic", "arithmetic", "interface"):
                rs = select(cs, eta=eta, operator=op, conductivity=tr)
                for key, mk in markers.items():
                    solver, smoother = key.split()
                    pts = sorted((r["k2"], r["iterations"], r["status"]) for r in rs
                                 if r["solver"] == solver and r["smoother"] == smoother
                                 and (r["np"] == np_) == (solver != "gs"))
                    if not pts or tr != "harmonic" and solver != "aml-cg" and solver != "aml-gmres":
                        continue
                    ax_it.plot([p[0] for p in pts], [p[1] for p in pts], marker=mk, ls=styles[tr], color=colors[op],
                               label=f"{op} {tr}: {key}", ms=5)
                    for k2, it, st in pts:
                        if st != "converged":
                            ax_it.annotate(SHORT_STATUS.get(st, st), (k2, it), fontsize=7, color="red")
                pts = sorted((r["k2"], r["linf_error"]) for r in rs
                             if r["solver"] in ("aml-gmres", "aml-cg") and r["np"] == np_ and r["status"] == "converged")
                seen = {}
                for k2, e in pts:
                    seen.setdefault(k2, e)
                if seen:
                    ax_err.plot(list(seen), list(seen.values()), marker="o", ls=styles[tr], color=colors[op],
                                label=f"{op} {tr}")
        gs_np = sorted({r["np"] for r in cs if r["solver"] == "gs"})
        ax_it.set(xscale="log", yscale="log", xlabel="k2 (k = 1 | k2 at x = 1/2)", ylabel="iterations / cycles to 1e-8",
                  title=f"two materials, Np={np_} (single-level GS: Np={','.join(map(str, gs_np))}), eta={eta:g}")
        ax_err.set(xscale="log", yscale="log", xlabel="k2", ylabel="L-inf error",
                   title=f"accuracy against contrast, Np={np_}, eta={eta:g}")
        for ax in (ax_it, ax_err):
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "stability_conductivity.png"), dpi=110)
    plt.close(fig)
    return True


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    path = argv[1]
    out = argv[2] if len(argv) > 2 else os.path.dirname(os.path.abspath(path))
    os.makedirs(out, exist_ok=True)
    runs, limit = load(path)
    sweeps = {r["sweep"] for r in runs}
    drawn = 0
    # each chart from its sweeps (a run of --stability-sweeps may have only some)
    for needs, draw in ((("theta_epsilon",), lambda: theta_epsilon(runs, limit, out)),
                        (("eta_kappa",), lambda: eta_kappa(runs, limit, out)),
                        (("eta_kappa", "kernel"), lambda: accuracy(runs, out)),
                        (("smoother_cycle",), lambda: smoothers(runs, limit, out)),
                        (("gss_threads",), lambda: gss_threads(runs, out)),
                        (("conductivity",), lambda: conductivity(runs, out))):
        if all(n in sweeps for n in needs):
            draw()
            drawn += 1
    print(f"wrote {drawn} stability charts to {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
