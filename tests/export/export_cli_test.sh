#!/usr/bin/env bash
# `aerofrac export` end to end on a tiny run with grain dumps and fields, read by the real
# readers: VTK's Python readers count the points and cells and read the times; LAMMPS reads the
# data file and the dump with the run's grain count and the first grain where the run put it.
# Usage: export_cli_test.sh AEROFRAC
source "$(dirname "$0")/test_lib.sh"
"$bin" run --set cell.width=0.003 --set cell.length=0.003 --set run.end_time=2e-5 \
  --set run.output_interval=1e-5 --set render.enabled=false --set run.dump_grains=true \
  --dump-fields --out run --threads 1 > run.log 2>&1 || { no "run failed"; cat run.log; exit 1; }
n=$(sed -n 's/.*"grains": \([0-9]*\).*/\1/p' run/summary.json)
[[ $(ls run/grains/grains_*.afg | wc -l) -eq 3 ]] || no "3 grain dumps expected: $(ls run/grains)"
"$bin" export run --format vtk --out vtk > vtk.log 2>&1 || no "export vtk: $(cat vtk.log)"
"$bin" export run --format lammps-dump --out lmp > d.log 2>&1 || no "export dump: $(cat d.log)"
"$bin" export run --format lammps-data --out lmp > a.log 2>&1 || no "export data: $(cat a.log)"
"$py" - "$n" << 'PY' || no "VTK readers"
import sys, xml.etree.ElementTree as ET
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader, vtkXMLImageDataReader
n = int(sys.argv[1])
times = [float(l.split(",")[0]) for l in open("run/metrics.csv").read().splitlines()[1:]]
bad = 0
for name, reader, count in (("grains.pvd", vtkXMLPolyDataReader, lambda d: d.GetNumberOfPoints()),
                            ("fields.pvd", vtkXMLImageDataReader, lambda d: d.GetNumberOfCells())):
    sets = [(float(e.get("timestep")), e.get("file")) for e in ET.parse("vtk/" + name).getroot().iter("DataSet")]
    # metrics.csv and the .pvd both carry every digit of the double (issue Q 6): equal
    if len(sets) != len(times) or any(t != m for (t, _), m in zip(sets, times)):
        print("FAIL", name, "times", [t for t, _ in sets], "metrics", times); bad += 1
    for t, f in sets:
        r = reader(); r.SetFileName("vtk/" + f); r.Update(); d = r.GetOutput()
        if name == "grains.pvd" and count(d) != n:
            print("FAIL", f, count(d), "points, the run has", n); bad += 1
        if name == "fields.pvd" and (count(d) == 0 or d.GetCellData().GetArray("pressure") is None):
            print("FAIL", f, "no pressure cells"); bad += 1
sys.exit(1 if bad else 0)
PY
# The first grain (id 1) where the run's last dump put it.
x0=$("$py" -c "
import struct,sys
b=open('run/grains/grains_00002.afg','rb').read(); n=struct.unpack_from('<Q',b,16)[0]
print(repr(struct.unpack_from('<d',b,72+4*n)[0]))")
cd lmp && cat > in.check << 'LMP'
units si
dimension 2
boundary f f p
atom_style sphere
atom_modify map array
read_data grains.data
variable n equal count(all)
variable x1 equal x[1]
print "DATA ${n} ${x1}"
read_dump grains.dump 0 x y vx vy box yes
print "DUMP ${n} ${x1}"
LMP
out=$(lmp -in in.check -log none -echo none -nocite 2>&1) || no "lmp failed: $out"
grep -q "DATA $n " <<< "$out" || no "LAMMPS read_data: $(grep DATA <<< "$out"), want $n atoms"
grep -q "DUMP $n " <<< "$out" || no "LAMMPS read_dump: $(grep DUMP <<< "$out"), want $n atoms"
"$py" -c "import sys; a=float('$(grep '^DATA' <<< "$out" | awk '{print $3}')'); b=$x0; sys.exit(abs(a-b) > 1e-12*abs(b))" ||
  no "LAMMPS x[1] $(grep '^DATA' <<< "$out") against the dump's $x0"
cd ..
# Issue R 6 / Q 3: with run.metrics_interval the metrics table is denser than the outputs; the
# fields were once stamped with metrics rows' times (fields_00002 at 2.0e-5 s instead of
# 1.0e-4 s) and ParaView showed grains and fields of different outputs at one time step. Every
# exported file carries its own output's time: the two PVDs hold one set of time steps, the
# fields sidecars' (full precision), and VTK's readers find the same time in each file.
"$bin" run --set cell.width=0.003 --set cell.length=0.003 --set run.end_time=3e-5 \
  --set run.output_interval=1e-5 --set run.metrics_interval=2.5e-6 --set render.enabled=false \
  --set run.dump_grains=true --dump-fields --out run2 --threads 1 > run2.log 2>&1 ||
  { no "run2 failed"; cat run2.log; }
"$bin" export run2 --format vtk --out vtk2 > vtk2.log 2>&1 || no "export vtk run2: $(cat vtk2.log)"
"$py" - << 'PY' || no "run2: grains and fields at different times"
import glob, json, sys, xml.etree.ElementTree as ET
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader, vtkXMLImageDataReader
side = [json.load(open(f))["t"] for f in sorted(glob.glob("run2/fields/fields_*.json"))]
bad = 0
for name, reader in (("grains.pvd", vtkXMLPolyDataReader), ("fields.pvd", vtkXMLImageDataReader)):
    sets = [(float(e.get("timestep")), e.get("file")) for e in ET.parse("vtk2/" + name).getroot().iter("DataSet")]
    if [t for t, _ in sets] != side:
        print("FAIL", name, "times", [t for t, _ in sets], "sidecars", side); bad += 1
    for t, f in sets:
        r = reader(); r.SetFileName("vtk2/" + f); r.Update()
        a = r.GetOutput().GetFieldData().GetArray("TimeValue")
        if a is None or a.GetValue(0) != t:
            print("FAIL", f, "TimeValue", a and a.GetValue(0), "pvd", t); bad += 1
if len(side) != 4:
    print("FAIL", len(side), "outputs, want 4"); bad += 1
sys.exit(1 if bad else 0)
PY
((fail)) && exit 1
echo "export: $n grains, VTK and LAMMPS read them; grains and fields share their times"
