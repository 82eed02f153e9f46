"""ParaView reads the VTK XML files sphaml writes (tests/io/write_vtk_xml_samples.cpp): each
.vtu is a vtkUnstructuredGrid and each .vtp a vtkPolyData with one vertex cell per point, the
points and every array of expected.csv bit for bit, in every encoding. Prints one line a file.

    pvpython paraview_reads_vtk_xml.py DIR
"""
import csv
import glob
import os
import sys

from paraview import servermanager
from paraview.simple import OpenDataFile

VTK_VERTEX = 1


def check(path, expected):
    names = list(expected)
    n = len(expected["x"])
    data = servermanager.Fetch(OpenDataFile(path))
    kind = "vtkUnstructuredGrid" if path.endswith(".vtu") else "vtkPolyData"
    problems = []
    if data.GetClassName() != kind:
        problems.append("a %s, expected a %s" % (data.GetClassName(), kind))
    if data.GetNumberOfPoints() != n:
        problems.append("%d points, expected %d" % (data.GetNumberOfPoints(), n))
    if data.GetNumberOfCells() != n:
        problems.append("%d cells, expected %d" % (data.GetNumberOfCells(), n))
    elif any(data.GetCellType(i) != VTK_VERTEX for i in range(n)):
        problems.append("a cell that is not a VTK_VERTEX")
    point_data = data.GetPointData()
    arrays = [point_data.GetArrayName(k) for k in range(point_data.GetNumberOfArrays())]
    wanted = [a for a in names if a not in ("x", "y", "z")]
    if arrays != wanted:
        problems.append("arrays %s, expected %s" % (arrays, wanted))
    if not problems:
        for i in range(n):
            point = data.GetPoint(i)
            for axis, name in enumerate(("x", "y", "z")):
                if repr(point[axis]) != repr(expected[name][i]):
                    problems.append("point %d: %s = %r, expected %r" % (i, name, point[axis], expected[name][i]))
            for name in wanted:
                value = point_data.GetArray(name).GetValue(i)
                if repr(value) != repr(expected[name][i]):
                    problems.append("%s[%d] = %r, expected %r" % (name, i, value, expected[name][i]))
    summary = "%s: %s, %d points, %d cells, arrays %s, psi[36] = %r" % (
        os.path.basename(path), data.GetClassName(), data.GetNumberOfPoints(), data.GetNumberOfCells(), arrays,
        point_data.GetArray("psi").GetValue(n - 1) if point_data.GetArray("psi") else None)
    return summary, problems[:5]


def main():
    directory = sys.argv[1]
    with open(os.path.join(directory, "expected.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    expected = {name: [float(row[name]) for row in rows] for name in rows[0]}
    files = sorted(glob.glob(os.path.join(directory, "*.vtu")) + glob.glob(os.path.join(directory, "*.vtp")))
    if len(files) != 8:
        print("FAILED: %d files in %s, expected 8" % (len(files), directory))
        return 1
    failed = 0
    for path in files:
        summary, problems = check(path, expected)
        print(summary + (": ok" if not problems else ": FAILED: " + "; ".join(problems)))
        failed += bool(problems)
    print("%s: %d of %d files read bit for bit" % (servermanager.vtkSMProxyManager.GetParaViewSourceVersion(),
                                                 len(files) - failed, len(files)))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
