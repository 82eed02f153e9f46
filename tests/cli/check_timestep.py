"""Checks what sphaml-timestep --order --json --out wrote: every step of every policy converged
with its reuse and reason; the fresh policy set up afresh on every step, the others only on the
first; every policy reached the fresh one's error at every step (they solve the same systems to
the same tolerance); the temporal order of the scheme from the --order runs (the quadratic field,
which the least-squares operator reproduces exactly, leaves the time error alone); the HDF5
snapshots (positions, psi, exact, error = psi - exact, the walls fixed, the free particles moved)
and the XDMF sidecar (a temporal collection over those snapshots, times increasing); no
temporary file left.

usage: check_timestep.py TIMESTEP.json FILE.h5 EXPECTED_ORDER
"""
import json
import os
import sys
import xml.etree.ElementTree as ET

import h5py
import numpy as np


def main():
    json_path, h5_path, expected = sys.argv[1], sys.argv[2], float(sys.argv[3])
    with open(json_path) as f:
        data = json.load(f)
    runs = {p["policy"]: p for p in data["policies"]}
    assert "fresh" in runs, "no fresh policy to compare with"
    fresh = runs["fresh"]["steps"]
    assert len(fresh) == data["steps"], (len(fresh), data["steps"])
    for name, run in runs.items():
        steps = run["steps"]
        assert len(steps) == data["steps"], (name, len(steps))
        for k, s in enumerate(steps):
            assert s["status"] == "converged", (name, s)
            assert s["reason"], (name, s)
            assert s["iterations"] > 0, (name, s)
            if name == "fresh" or name == "hypre" or k == 0:
                assert s["reuse"] == "none", (name, s)
            elif name != "auto":
                assert s["reuse"] == name, (name, s)
            rel = abs(s["error_relative"] - fresh[k]["error_relative"])
            assert rel <= 1e-6 * fresh[k]["error_relative"] + 1e-14, (name, k, s["error_relative"], fresh[k])
    order = data["order"]
    errors = order["error_relative"]
    for e1, e2 in zip(errors, errors[1:]):
        p = np.log2(e1 / e2)
        assert expected - 0.15 < p < expected + 0.3, (errors, p)
    assert not os.path.exists(h5_path + ".tmp"), "temporary file left behind"
    with h5py.File(h5_path, "r") as f:
        names = sorted(f.keys())
        assert names[0] == "step_000000" and len(names) >= 2, names
        first = f[names[0]]
        moved = 0.0
        times = []
        for n in names:
            g = f[n]
            times.append(g.attrs["time"])
            psi, exact, error = g["psi"][()], g["exact"][()], g["error"][()]
            assert np.array_equal(error, psi - exact), n
            x, y = g["x"][()], g["y"][()]
            assert ((x >= 0) & (x <= 1) & (y >= 0) & (y <= 1)).all(), n
            moved = max(moved, float(np.abs(x - first["x"][()]).max()))
        assert moved > 0.0, "the particles did not move"
        wall = (first["x"][()] == 0) | (first["x"][()] == 1) | (first["y"][()] == 0) | (first["y"][()] == 1)
        last = f[names[-1]]
        assert np.array_equal(last["x"][()][wall], first["x"][()][wall]), "a wall particle moved"
        assert np.array_equal(last["y"][()][wall], first["y"][()][wall]), "a wall particle moved"
    assert times == sorted(times) and times[0] == 0.0, times
    xdmf = os.path.splitext(h5_path)[0] + ".xdmf"
    root = ET.parse(xdmf).getroot()
    collection = root.find("Domain/Grid")
    assert collection.get("CollectionType") == "Temporal", collection.attrib
    grids = collection.findall("Grid")
    assert [g.get("Name") for g in grids] == names, [g.get("Name") for g in grids]
    assert [float(g.find("Time").get("Value")) for g in grids] == times
    for g in grids:
        for item in g.iter("DataItem"):
            file_name, dataset = item.text.split(":")
            assert file_name == os.path.basename(h5_path), item.text
    print(f"{len(runs)} policies x {data['steps']} steps converged; orders of {errors}; {len(names)} snapshots")
    return 0


if __name__ == "__main__":
    sys.exit(main())
