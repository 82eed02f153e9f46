"""One converged run of sphaml-solve on the C1 scene, to ||b - Ax||/||b||, as its JSON object.

Shared by complexity_order.py and thread_scaling.py. Exits with a message naming the caller
when sphaml-solve fails, does not converge, or runs another thread count than asked for (threads 0: sphaml-solve's default, all).
"""
import json
import resource
import subprocess
import sys
import time


def run(who, solve, np_, eta, threads, args):
    cmd = [solve, "--case", "C1", "--np", str(np_), "--eta", str(eta), "--threads", str(threads),
           "--criterion", "residual", "--json"] + args
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    wall0 = time.monotonic()
    out = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.monotonic() - wall0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if out.returncode != 0:
        sys.exit(f"{who}: {' '.join(cmd)} failed ({out.returncode}): {out.stderr.strip()}")
    d = json.loads(out.stdout)
    if d["status"] != "converged":
        sys.exit(f"{who}: {' '.join(cmd)} ended {d['status']}")
    if threads > 0 and d["threads"] != threads:  # 0: all, as sphaml-solve takes it
        sys.exit(f"{who}: asked for {threads} threads, sphaml-solve ran {d['threads']}")
    # CPU seconds the process got per second of wall time: below the thread count when other
    # jobs on the machine took the cores (the whole process, start-up and output included).
    d["cpu_per_wall"] = (after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime) / wall
    return d
