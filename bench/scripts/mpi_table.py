#!/usr/bin/env python3
"""Tables of the MPI reference run: the JSON files that bench/reference/mpi/run.sh writes.

Usage: python3 bench/scripts/mpi_table.py DIR [OUT.json]
Prints one markdown table a dimension (sphaml-solve at 1 and 2 threads, sphaml-solve-mpi at
1 and 2 ranks) and, with OUT.json, writes every run's JSON into one file.
"""
import json
import sys

RUNS = [("s2d_t1", "sphaml, 1 thread"), ("s2d_t2", "sphaml, 2 threads"),
        ("m2d_r1", "hypre over MPI, 1 rank"), ("m2d_r2", "hypre over MPI, 2 ranks"),
        ("s3d_t1", "sphaml, 1 thread"), ("s3d_t2", "sphaml, 2 threads"),
        ("m3d_r1", "hypre over MPI, 1 rank"), ("m3d_r2", "hypre over MPI, 2 ranks")]
HEADER = ("| run | iterations | assembly s | to hypre s | setup s | solve s | setup + solve s | "
          "‖b−Aψ‖/‖b‖ | L∞ error | peak GiB (largest rank) | peak GiB (all) | halo particles (largest rank) |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|---|")


def row(label, d):
    mpi = "ranks" in d
    peak = d["peak_rss_mb_max_rank"] if mpi else d["peak_rss_mb"]
    total = d["peak_rss_mb_all_ranks"] if mpi else d["peak_rss_mb"]
    to_hypre = "%.1f" % d["hypre_matrix_s"] if mpi else "–"
    halo = str(d["halo_particles_max"]) if mpi else "–"
    return "| %s | %d | %.1f | %s | %.1f | %.1f | **%.1f** | %.1e | %.3e | %.2f | %.2f | %s |" % (
        label, d["iterations"], d["assemble_s"], to_hypre, d["setup_s"], d["solve_s"],
        d["setup_s"] + d["solve_s"], d["rel_residual"], d["linf_error"], peak / 1024, total / 1024, halo)


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit("usage: mpi_table.py DIR [OUT.json]")
    runs = {}
    for key, _ in RUNS:
        with open("%s/%s.json" % (sys.argv[1], key)) as f:
            runs[key] = json.load(f)
    for dim, title in (("2d", "2D, Np = 2048"), ("3d", "3D, Np = 128")):
        first = runs["s%s_t1" % dim]
        print("## %s (%d unknowns, %d non-zeros)\n" % (title, first["n"], first["nnz"]))
        print(HEADER)
        for key, label in RUNS:
            if dim in key:
                print(row(label, runs[key]))
        print()
    if len(sys.argv) == 3:
        with open(sys.argv[2] + ".tmp", "w") as f:
            json.dump(runs, f, indent=1)
        import os
        os.replace(sys.argv[2] + ".tmp", sys.argv[2])


if __name__ == "__main__":
    main()
