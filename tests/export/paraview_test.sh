#!/usr/bin/env bash
# ParaView opens a run's VTK export (issue Q 3): scripts/paraview_view.py under pvbatch, with an
# X server of its own (Xvfb: Debian's ParaView renders through GLX), loads grains.pvd and
# fields.pvd, finds one shared set of time steps, draws the pressure field beneath the grains as
# disks of their true radius and writes a 900 x 900 PNG. Skipped (exit 77) where pvbatch, its
# Python module (Debian's python3-paraview) or Xvfb is missing. `scripts/install-deps
# --with-tests` installs all three; python3-paraview replaces python3-vtk9 (Debian 12 makes them
# conflict) and its vtkmodules are the readers the other export tests use.
# Usage: paraview_test.sh AEROFRAC SOURCE_DIR
source "$(dirname "$0")/test_lib.sh"
src=$2
command -v pvbatch > /dev/null && command -v Xvfb > /dev/null || { echo "SKIP: no pvbatch or Xvfb"; exit 77; }
[[ -d /usr/lib/python3/dist-packages/paraview ]] || { echo "SKIP: no ParaView Python module (python3-paraview)"; exit 77; }
"$bin" run --set cell.width=0.004 --set cell.length=0.004 --set run.end_time=1e-3 \
  --set run.output_interval=2.5e-4 --set render.enabled=false --set run.metrics_interval=5e-5 \
  --set run.dump_grains=true --dump-fields --out run --threads 1 --quiet || { no "run failed"; exit 1; }
"$bin" export run --format vtk --out vtk > export.log 2>&1 || { no "export: $(cat export.log)"; exit 1; }
# An X server on a free display; it goes with the test.
exec 3> display.txt
Xvfb -displayfd 3 -screen 0 1024x1024x24 -nolisten tcp > xvfb.log 2>&1 &
xpid=$!
trap 'kill $xpid 2> /dev/null; rm -rf "$tmp"' EXIT
for _ in $(seq 50); do [[ -s display.txt ]] && break; sleep 0.1; done
export DISPLAY=:$(head -1 display.txt)
# GLX on a just-started Xvfb sometimes refuses the first client ("bad X server connection").
for try in 1 2 3; do
  pvbatch "$src/scripts/paraview_view.py" vtk view.png > pv.log 2>&1 && break
  sleep 1
done
grep -q "grains and fields at the same times" pv.log || no "pvbatch: $(grep -v '^ *[0-9]* *0x' pv.log | tail -5)"
"$py" - << 'PY' || no "view.png is not a 900 x 900 picture of grains over a field"
import struct, sys, zlib
b = open("view.png", "rb").read()
if b[:8] != b"\x89PNG\r\n\x1a\n":
    sys.exit("not a PNG")
w, h = struct.unpack(">II", b[16:24])
# The pixels: the IDAT chunks inflated, each row's filter undone (RGB or RGBA, 8 bits).
at, data = 8, b""
while at < len(b):
    n, kind = struct.unpack(">I4s", b[at:at + 8]); data += b[at + 8:at + 8 + n] if kind == b"IDAT" else b""; at += 12 + n
raw, bpp = zlib.decompress(data), b[25] == 6 and 4 or 3
stride, rows, prev = w * bpp, [], bytearray(w * bpp)
for y in range(h):
    f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
    for i in range(stride):
        a = line[i - bpp] if i >= bpp else 0; up = prev[i]; c = prev[i - bpp] if i >= bpp else 0
        p = a + up - c; pa, pb, pc = abs(p - a), abs(p - up), abs(p - c)
        line[i] = (line[i] + (0, a, up, (a + up) // 2, a if pa <= pb and pa <= pc else up if pb <= pc else c)[f]) & 255
    rows.append(line); prev = line
grey = colour = 0
for line in rows[::3]:
    for x in range(0, stride, 3 * bpp):
        r, g, bl = line[x], line[x + 1], line[x + 2]
        if r == g == bl and r < 250: grey += 1
        elif not (r == g == bl): colour += 1
total = len(rows[::3]) * len(range(0, stride, 3 * bpp))
print(f"view.png: {w} x {h}, grains {grey / total:.2f}, field {colour / total:.2f} of the picture")
sys.exit(0 if (w, h) == (900, 900) and grey > 0.1 * total and colour > 0.05 * total else 1)
PY
((fail)) && exit 1
echo "paraview: grains and fields of one output at one time, drawn"
