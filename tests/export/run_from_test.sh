#!/usr/bin/env bash
# `run --from FILE` end to end: a tiny run is exported to a LAMMPS data file and a CSV, LAMMPS
# itself reads that data file and writes its own with write_data, and runs started from each of
# those, from the run's last grain dump, its checkpoint.bin and its folder (at another
# gas.injection_pressure: a branch, not a resume) begin with the source's last grains: positions,
# radii and velocities bitwise (every digit is printed). A run started from a file resumes
# without it to the uninterrupted run's state hash; bad files are refused with exit 2, their
# message, and no run folder.
# Usage: run_from_test.sh AEROFRAC
source "$(dirname "$0")/test_lib.sh"
tiny=(--set cell.width=0.003 --set cell.length=0.003 --set render.enabled=false --threads 1
      --set run.output_interval=1e-5)
"$bin" run "${tiny[@]}" --set run.end_time=2e-5 --set run.dump_grains=true --out src \
  > src.log 2>&1 || { no "source run failed"; cat src.log; exit 1; }
"$bin" export src --format lammps-data --out ex > /dev/null 2>&1 || no "export lammps-data"
"$bin" export src --format csv --out ex > /dev/null 2>&1 || no "export csv"
cat > in.write << 'LMP'
units si
dimension 2
boundary f f p
atom_style sphere
atom_modify map array
read_data ex/grains.data
write_data lammps.data
LMP
lmp -in in.write -log none -echo none -nocite > lmp.log 2>&1 || no "lmp write_data: $(cat lmp.log)"
grep -q "^Atoms # sphere" lammps.data || no "LAMMPS's write_data wrote no Atoms # sphere section"

# Grains of two dumps: positions, radii and velocities, in id order, bitwise.
same_grains() {
  "$py" - "$1" "$2" << 'PY'
import struct, sys
def read(p):
    b = open(p, "rb").read(); n = struct.unpack_from("<Q", b, 16)[0]; at = 72
    ids = struct.unpack_from("<%dI" % n, b, at); at += 4 * n
    a = {}
    for k in ("x", "y", "radius", "mass", "vx", "vy"):
        a[k] = struct.unpack_from("<%dd" % n, b, at); at += 8 * n
    return ids, a
(ia, a), (ib, b) = read(sys.argv[1]), read(sys.argv[2])
bad = [k for k in ("x", "y", "radius", "vx", "vy") if a[k] != b[k]]
if ia != ib or bad or len(ia) == 0:
    print(len(ia), len(ib), "grains; differ in", bad); sys.exit(1)
PY
}
last=src/grains/grains_00002.afg
for case in ex/grains.data:lammps-data ex/grains.csv:csv lammps.data:lammps-data \
            $last:grain-dump src:checkpoint src/checkpoint.bin:checkpoint; do
  f=${case%%:*} kind=${case##*:} out=from_$(tr '/.' '__' <<< "$f")
  "$bin" run "${tiny[@]}" --set run.end_time=1e-5 --set run.dump_grains=true \
    --set gas.injection_pressure=1e5 --from "$f" --out "$out" > "$out.log" 2>&1 ||
    { no "run --from $f: $(tail -3 "$out.log")"; continue; }
  same_grains $last "$out/grains/grains_00000.afg" || no "run --from $f: first grains differ"
  "$py" - "$out/summary.json" "$tmp/$f" "$kind" << 'PY' || no "$out/summary.json: from is not {$tmp/$f, $kind, a hash}"
import json, re, sys
f = json.load(open(sys.argv[1]))["from"]
ok = list(f) == ["path", "kind", "fnv1a64"] and f["path"] == sys.argv[2] and f["kind"] == sys.argv[3]
if not ok or not re.fullmatch("[0-9a-f]{16}", f["fnv1a64"]):
    print(f); sys.exit(1)
PY
  grep -q "^from_kind = \"$kind\"" "$out/scene.toml" || no "$out/scene.toml: no from_kind $kind"
done

# Resume without the file: the state hash of the uninterrupted run.
cp ex/grains.csv p.csv
"$bin" run "${tiny[@]}" --set run.end_time=2e-5 --from p.csv --out whole > /dev/null 2>&1 || no "whole"
"$bin" run "${tiny[@]}" --set run.end_time=1e-5 --from p.csv --out part > /dev/null 2>&1 || no "part"
mv p.csv gone.csv
"$bin" run --resume part --set run.end_time=2e-5 --threads 1 > resume.log 2>&1 ||
  no "resume without the file: $(tail -2 resume.log)"
hash() { sed -n 's/.*"state_hash": "\([0-9a-f]*\)".*/\1/p' "$1/summary.json"; }
[[ -n $(hash whole) && $(hash whole) == $(hash part) ]] ||
  no "resumed --from run: state hash $(hash part), uninterrupted $(hash whole)"
"$bin" export part --format csv --out part_ex > /dev/null 2>&1 || no "export of a resumed --from run"

# Refusals: exit 2, the message, nothing written.
refused() {  # FILE EXPECTED-MESSAGE [more run options]
  local f=$1 want=$2; shift 2
  "$bin" run "${tiny[@]}" --set run.end_time=1e-5 --from "$f" --out bad "$@" > bad.log 2>&1
  local rc=$?
  [[ $rc -eq 2 ]] || no "--from $f: exit $rc, want 2"
  grep -qF -- "$want" bad.log || no "--from $f: message $(cat bad.log), want $want"
  [[ ! -e bad ]] || no "--from $f: a run folder was written"
  rm -rf bad
}
printf 'x,y,radius\n0.001,0.001,7e-5\n0.004,0.001,7e-5\n' > outside.csv
refused outside.csv "aerofrac: $tmp/outside.csv:3: the grain at (0.004, 0.001) m is outside the cell"
printf 'x,y,radius\n0.001,0.001,7e-5\n0.002,1e-3x,7e-5\n' > number.csv
refused number.csv "aerofrac: $tmp/number.csv:3:7: y: '1e-3x' is not a number"
: > empty.csv
refused empty.csv "aerofrac: $tmp/empty.csv: empty file (no header, no grains)"
refused missing.csv "aerofrac: $tmp/missing.csv: cannot open the grain file: No such file"
refused ex/grains.csv "with --set grains.from=x.csv: give one" --set grains.from=x.csv
refused ex/grains.csv "key 'grains.initial_speed': must be 0 with grains.from" \
  --set grains.initial_speed=0.1
# Issue Q 4: a file whose box is not the cell (LAMMPS's own write_data file of the 3 mm run, into
# the default 2 cm cell) is refused with both sizes and the --set that fits; it once ran as a
# 3 mm block in a corner of an empty cell, exit 0, no warning.
"$bin" run --set render.enabled=false --threads 1 --set run.end_time=1e-5 --from lammps.data \
  --out bad > bad.log 2>&1
[[ $? -eq 2 && ! -e bad ]] || no "--from a 3 mm box into a 2 cm cell: not refused: $(cat bad.log)"
grep -qF "lammps.data: the file's box is x 0 to 0.003 m, y 0 to 0.003 m; the cell is x 0 to 0.02 m (cell.width), y 0 to 0.02 m (cell.length): give the file's cell, --set cell.width=0.003 --set cell.length=0.003" bad.log ||
  no "box refusal: $(cat bad.log)"
rm -rf bad
"$bin" run --set render.enabled=false --threads 1 --set run.end_time=1e-5 --from $last --out bad \
  > bad.log 2>&1
[[ $? -eq 2 ]] && grep -qF "the file's box is x 0 to 0.003 m" bad.log || no "--from a dump of another cell: $(cat bad.log)"
rm -rf bad
# Grains twice grains.diameter run, with a warning that the kernel follows the key.
printf 'x,y,radius\n0.001,0.001,1.4e-4\n0.002,0.002,1.4e-4\n' > big.csv
"$bin" run "${tiny[@]}" --set run.end_time=1e-5 --from big.csv --out big > big.log 2>&1 ||
  no "--from big.csv: $(tail -2 big.log)"
grep -qF "warning: the grains of $tmp/big.csv have a mean diameter of 0.00028 m, grains.diameter is 0.00014 m" big.log ||
  no "no diameter warning: $(cat big.log)"
"$bin" run --resume part --from ex/grains.csv > bad.log 2>&1
[[ $? -eq 2 ]] && grep -qF "a resume continues from its checkpoint" bad.log ||
  no "--resume with --from: $(cat bad.log)"
((fail)) && exit 1
echo "run --from: LAMMPS data (ours and write_data's), CSV, grain dump, checkpoint, folder"
