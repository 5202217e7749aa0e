#!/usr/bin/env python3
"""Reads aerofrac's VTK files with VTK's own readers (vtkmodules: Debian's python3-paraview
or python3-vtk9) and checks them
against the numbers the test wrote beside them (expect.txt: key = value lines).

Usage: check_vtk.py DIR   (DIR holds grains.pvd, fields.pvd, their .vtp/.vti files, expect.txt)
Exit 0 when every check holds; otherwise prints each failure and exits 1.
"""
import os
import sys
import xml.etree.ElementTree as ET

try:
    from vtkmodules.vtkIOXML import vtkXMLImageDataReader, vtkXMLPolyDataReader
except ImportError as e:  # the readers are the point of the test: no reader is a failure
    print(f"FAIL: VTK's Python readers are missing ({e}); install python3-paraview (or python3-vtk9)")
    sys.exit(1)

d = sys.argv[1]
expect = dict(l.split(" = ", 1) for l in open(os.path.join(d, "expect.txt")).read().splitlines())
fails = []


def check(cond, what):
    if not cond:
        fails.append(what)


def series(pvd):
    root = ET.parse(os.path.join(d, pvd)).getroot()
    check(root.get("type") == "Collection", f"{pvd}: not a Collection")
    return [(float(e.get("timestep")), e.get("file")) for e in root.iter("DataSet")]


def time_value(data):
    arr = data.GetFieldData().GetArray("TimeValue")
    return arr.GetValue(0) if arr else None


n = int(expect["grains"])
times = [float(t) for t in expect["times"].split()]
grains = series("grains.pvd")
check([t for t, _ in grains] == times, f"grains.pvd times {[t for t, _ in grains]} != {times}")
for k, (t, f) in enumerate(grains):
    r = vtkXMLPolyDataReader()
    r.SetFileName(os.path.join(d, f))
    r.Update()
    pd = r.GetOutput()
    check(pd.GetNumberOfPoints() == n, f"{f}: {pd.GetNumberOfPoints()} points, want {n}")
    check(pd.GetNumberOfVerts() == n, f"{f}: {pd.GetNumberOfVerts()} verts, want {n}")
    check(time_value(pd) == t, f"{f}: TimeValue {time_value(pd)}, the .pvd says {t}")
    names = {pd.GetPointData().GetArrayName(i) for i in range(pd.GetPointData().GetNumberOfArrays())}
    for a in ("id", "radius", "mass", "velocity", "force", "fluid_force", "contact_force", "contacts", "P_par"):
        check(a in names, f"{f}: no point array {a} (has {sorted(names)})")
    if pd.GetNumberOfPoints() == n and "velocity" in names:
        i = int(expect["probe"])
        x, y, z = pd.GetPoint(i)
        want = [float(v) for v in expect[f"probe_{k}"].split()]
        check((x, y, z) == (want[0], want[1], 0.0), f"{f}: point {i} at {(x, y, z)}, want {want[:2]}")
        vx, vy, _ = pd.GetPointData().GetArray("velocity").GetTuple3(i)
        check((vx, vy) == (want[2], want[3]), f"{f}: velocity {i} {(vx, vy)}, want {want[2:4]}")
        check(pd.GetPointData().GetArray("id").GetValue(i) == int(want[4]), f"{f}: id {i}")

fields = series("fields.pvd")
check([t for t, _ in fields] == times, f"fields.pvd times {[t for t, _ in fields]} != {times}")
nx, ny = (int(v) for v in expect["grid"].split())
dx, dy = (float(v) for v in expect["spacing"].split())
for t, f in fields:
    r = vtkXMLImageDataReader()
    r.SetFileName(os.path.join(d, f))
    r.Update()
    im = r.GetOutput()
    check(im.GetNumberOfCells() == nx * ny, f"{f}: {im.GetNumberOfCells()} cells, want {nx * ny}")
    check(tuple(im.GetSpacing()[:2]) == (dx, dy), f"{f}: spacing {im.GetSpacing()}, want {dx} {dy}")
    check(tuple(im.GetOrigin()) == (0.0, 0.0, 0.0), f"{f}: origin {im.GetOrigin()}")
    check(time_value(im) == t, f"{f}: TimeValue {time_value(im)}, the .pvd says {t}")
    for name in expect["fields"].split():
        a = im.GetCellData().GetArray(name)
        check(a is not None and a.GetNumberOfTuples() == nx * ny, f"{f}: cell array {name}")
    # Cell (i, j) of the first field: value i + 100 j + 1000 t_index, as the test wrote.
    a = im.GetCellData().GetArray(expect["fields"].split()[0])
    if a is not None:
        k = times.index(t)
        i, j = 3, 2
        check(a.GetValue(j * nx + i) == i + 100 * j + 1000 * k, f"{f}: cell ({i}, {j}) value")

for m in fails:
    print("FAIL", m)
print(f"check_vtk: {len(grains)} grain files, {len(fields)} field files, {len(fails)} failures")
sys.exit(1 if fails else 0)
