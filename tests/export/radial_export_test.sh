#!/usr/bin/env bash
# A radial run follows its domain out of aerofrac (issue P, item 6): exported, VTK's readers read
# its grains and fields and LAMMPS its data file with the run's grain count, every grain inside
# the annulus; a run started from that file (at another P_I) begins with its grains bitwise; a
# channel's grains given to a radial scene are refused naming the first grain outside the disk,
# with exit 2 and no run folder.
# Usage: radial_export_test.sh AEROFRAC
source "$(dirname "$0")/test_lib.sh"
radial=(--set 'cell.shape="radial"' --set cell.radius=0.003 --set cell.hole_radius=6e-4
        --set render.enabled=false --threads 1 --set run.output_interval=1e-5)
"$bin" run "${radial[@]}" --set run.end_time=2e-5 --set run.dump_grains=true --dump-fields \
  --out src > src.log 2>&1 || { no "radial run failed"; cat src.log; exit 1; }
n=$(sed -n 's/.*"grains": \([0-9]*\).*/\1/p' src/summary.json)
"$bin" export src --format vtk --out vtk > vtk.log 2>&1 || no "export vtk: $(cat vtk.log)"
"$bin" export src --format lammps-data --out ex > a.log 2>&1 || no "export data: $(cat a.log)"
"$py" - "$n" << 'PY' || no "VTK readers on the radial export"
import math, sys, xml.etree.ElementTree as ET
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader, vtkXMLImageDataReader
n = int(sys.argv[1])
last = [e.get("file") for e in ET.parse("vtk/grains.pvd").getroot().iter("DataSet")][-1]
r = vtkXMLPolyDataReader(); r.SetFileName("vtk/" + last); r.Update(); d = r.GetOutput()
bad = 0
if d.GetNumberOfPoints() != n:
    print("FAIL", last, d.GetNumberOfPoints(), "points, the run has", n); bad += 1
for i in range(d.GetNumberOfPoints()):
    x, y, _ = d.GetPoint(i)
    rr = math.hypot(x - 0.003, y - 0.003)
    if not 6e-4 < rr < 0.003:
        print("FAIL grain", i, "at r =", rr, "outside the annulus"); bad += 1; break
f = [e.get("file") for e in ET.parse("vtk/fields.pvd").getroot().iter("DataSet")][-1]
g = vtkXMLImageDataReader(); g.SetFileName("vtk/" + f); g.Update()
if g.GetOutput().GetNumberOfCells() <= 0:
    print("FAIL", f, "has no cells"); bad += 1
sys.exit(bad)
PY
cat > in.read << 'LMP'
units si
dimension 2
boundary f f p
atom_style sphere
read_data ex/grains.data
LMP
lmp -in in.read -log none -echo none -nocite > lmp.log 2>&1 || no "lmp read_data: $(cat lmp.log)"
grep -q "^ *$n atoms" lmp.log || no "LAMMPS did not read $n atoms: $(grep atoms lmp.log)"
"$bin" run "${radial[@]}" --set run.end_time=1e-5 --set run.dump_grains=true \
  --set gas.injection_pressure=1e5 --from ex/grains.data --out from > from.log 2>&1 ||
  no "run --from the radial data file: $(tail -3 from.log)"
"$py" - src/grains/grains_00002.afg from/grains/grains_00000.afg << 'PY' || no "run --from: first grains differ"
import struct, sys
def read(p):
    b = open(p, "rb").read(); n = struct.unpack_from("<Q", b, 16)[0]; at = 72 + 4 * n
    return n, [struct.unpack_from("<%dd" % n, b, at + 8 * n * k) for k in range(6)]
(na, a), (nb, b) = read(sys.argv[1]), read(sys.argv[2])
if na != nb or any(a[k] != b[k] for k in (0, 1, 2, 4, 5)):  # x, y, radius, vx, vy
    print(na, nb, "grains; differ"); sys.exit(1)
PY
# A channel's grains (a 6 mm square fills the disk's corners) into the radial scene: refused.
"$bin" run --set cell.width=0.006 --set cell.length=0.006 --set render.enabled=false --threads 1 \
  --set run.end_time=1e-5 --out chan > chan.log 2>&1 || no "channel run failed"
"$bin" export chan --format lammps-data --out chan_ex > /dev/null 2>&1 || no "export channel"
"$bin" run "${radial[@]}" --set run.end_time=1e-5 --from chan_ex/grains.data --out refused \
  > refused.log 2>&1
rc=$?
[[ $rc -eq 2 ]] || no "a channel's grains in a radial scene: exit $rc, not 2"
grep -q "chan_ex/grains.data:[0-9]*: the grain is outside the radial cell" refused.log ||
  no "the refusal does not name the file, line and what is wrong: $(cat refused.log)"
[[ ! -e refused ]] || no "the refused run left a folder"
((fail == 0)) && echo "radial export: VTK and LAMMPS read it, run --from starts bitwise, a channel's grains are refused"
exit $((fail > 0))
