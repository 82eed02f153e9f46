#!/usr/bin/env python3
"""The 3D section's speed-against-accuracy chart from study3d.h5 (sphaml-study --dim 3).

    plot_study_3d.py results/study3d.h5 results
writes results/speed_accuracy_3d.png: L-inf error against setup + solve time for C1-3D and
C2-3D, one line per operator and disorder, each point labelled with its Np (the chart of
study_3d.py, drawn from the study's file).
"""
import os
import sys

import h5py

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from study_3d import chart  # noqa: E402


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: plot_study_3d.py STUDY3D_H5 OUT_DIR")
    rows = []
    with h5py.File(sys.argv[1], "r") as f:
        for name, g in f["runs"].items():
            a = g.attrs
            if a["status"] != b"converged" and a["status"] != "converged":
                continue
            text = lambda v: v.decode() if isinstance(v, bytes) else str(v)
            rows.append({"case": text(a["case"]), "operator": text(a["operator"]), "eta": float(a["eta"]),
                         "np": int(a["np"]), "setup_s": float(a["setup_s"]), "solve_s": float(a["solve_s"]),
                         "linf_error": float(a["linf_error"])})
    if not rows:
        sys.exit(f"plot_study_3d: no converged run in {sys.argv[1]}")
    rows.sort(key=lambda r: (r["case"], r["operator"], r["eta"], r["np"]))
    os.makedirs(sys.argv[2], exist_ok=True)
    chart(rows, os.path.join(sys.argv[2], "speed_accuracy_3d.png"))


if __name__ == "__main__":
    main()
