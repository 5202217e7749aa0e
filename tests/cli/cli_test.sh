#!/usr/bin/env bash
# End-to-end checks of the command line: bad input exits 2 and writes nothing; every shipped
# scene parses; a tiny run writes the run-folder contract. Usage: cli_test.sh AEROFRAC SOURCE_DIR
set -u
bin=$1; src=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0; pass=0
check() { # name, expected exit code, expected message fragment, command...
  local name=$1 want=$2 msg=$3; shift 3
  local out rc; out=$("$@" 2>&1); rc=$?
  if [[ $rc -ne $want || "$out" != *"$msg"* ]]; then
    echo "FAIL $name: exit $rc (want $want), output: $out"; fail=$((fail + 1))
  else pass=$((pass + 1)); fi
}
# --version names the version, the commit and the flags that change results.
check version 0 "-ffp-contract=off" "$bin" --version
ver=$("$bin" --version 2>&1)
[[ $ver =~ ^aerofrac\ [0-9]+\.[0-9]+\.[0-9]+\ \(([0-9a-f]{7,}|unknown) ]] ||
  { echo "FAIL version: '$ver'"; fail=$((fail + 1)); }
printf '[gas\n' > "$tmp/malformed.toml"
printf '[gas]\nviscosty = 1\n' > "$tmp/unknown.toml"
printf '[grains]\nrho_s0 = 0.6\n' > "$tmp/range.toml"
printf '[run]\nseed = 1.5\n' > "$tmp/type.toml"
for f in malformed unknown range type; do
  check "$f" 2 "$tmp/$f.toml:" "$bin" run "$tmp/$f.toml" --out "$tmp/out_$f"
  [[ -e "$tmp/out_$f" ]] && { echo "FAIL $f: wrote $tmp/out_$f"; fail=$((fail + 1)); }
done
check set 2 "--set run.end_time=soon" "$bin" run --set run.end_time=soon --out "$tmp/out_set"
check missing 2 "cannot open" "$bin" run "$tmp/none.toml" --out "$tmp/out_missing"
[[ -e "$tmp/out_set" || -e "$tmp/out_missing" ]] && { echo "FAIL: bad input wrote a folder"; fail=$((fail + 1)); }
# Every shipped scene parses (zero-length run through the same parser: keys only).
for f in "$src"/configs/*.toml "$src"/configs/paper/*.toml "$src"/configs/verify/*.toml; do
  check "parse $(basename "$f")" 0 "" "$bin" run "$f" --set run.end_time=1e-12 --set render.enabled=false \
    --set cell.width=0.002 --set cell.length=0.002 --out "$tmp/parse_$(basename "$f")"
done
# The grains bench with no warm-up (it measured the contacts before any list was built).
check bench_warmup0 0 '"bench"' "$bin" bench grains --grains 1000 --steps 2 --warmup 0
check bench_warmup_neg 2 "--warmup" "$bin" bench grains --grains 1000 --steps 2 --warmup -1
# A tiny coupled run with frames: the run-folder contract.
check tiny 0 "state_hash" "$bin" run --set cell.width=0.003 --set cell.length=0.003 \
  --set run.end_time=2e-5 --set run.output_interval=1e-5 --set render.long_side_px=256 \
  --set render.movie=false --set render.movie_fps=10 --dump-fields --out "$tmp/tiny" --threads 2
for f in scene.toml metrics.csv summary.json frames/density_00002.png frames/pressure_00002.png \
         fields/pressure_00002.npy fields/solid_fraction_00002.npy; do
  [[ -s "$tmp/tiny/$f" ]] || { echo "FAIL tiny: missing $f"; fail=$((fail + 1)); }
done
# The fields' sidecar: the output's time (metrics.csv's, to its 9 digits), origin and spacing.
/usr/bin/python3 - "$tmp/tiny" << 'PY' || { echo "FAIL tiny: fields sidecar"; fail=$((fail + 1)); }
import json, sys
d = sys.argv[1]
m = json.load(open(d + "/fields/fields_00002.json"))
t = float(open(d + "/metrics.csv").read().splitlines()[3].split(",")[0])
s = json.load(open(d + "/summary.json"))["grid"]
near = lambda a, b: abs(a - b) <= 1e-8 * abs(b)  # summary.json and metrics.csv keep 9 digits
ok = near(m["t"], t) and m["origin"] == [0.0, 0.0] and near(m["spacing"][0], s["dx"]) and near(m["spacing"][1], s["dy"])
ok = ok and m["shape"] == [s["ny"], s["nx"]] and m["files"] == ["pressure_00002.npy", "solid_fraction_00002.npy"]
sys.exit(0 if ok else print(m, t, s) or 1)
PY
rows=$(($(wc -l < "$tmp/tiny/metrics.csv") - 1))
[[ $rows -eq 3 ]] || { echo "FAIL tiny: $rows metrics rows, want 3"; fail=$((fail + 1)); }
# `aerofrac movie` encodes at the run's render.movie_fps unless told otherwise.
if command -v ffprobe > /dev/null; then
  fps() { ffprobe -v error -select_streams v:0 -show_entries stream=r_frame_rate -of csv=p=0 "$1"; }
  check movie 0 "" "$bin" movie "$tmp/tiny"
  [[ $(fps "$tmp/tiny/density.mp4") == "10/1" ]] || { echo "FAIL movie fps: $(fps "$tmp/tiny/density.mp4")"; fail=$((fail + 1)); }
  check movie-fps 0 "" "$bin" movie "$tmp/tiny" --fps 5
  [[ $(fps "$tmp/tiny/pressure.mp4") == "5/1" ]] || { echo "FAIL movie --fps: $(fps "$tmp/tiny/pressure.mp4")"; fail=$((fail + 1)); }
fi
# Another scene into the same folder is refused.
check other 2 "different scene" "$bin" run --set cell.width=0.004 --set cell.length=0.003 \
  --set run.end_time=1e-5 --out "$tmp/tiny"
# tradeoff on a tiny scene, two seeds: the reference against itself is exactly 0; a 1e-9 d
# perturbation moves the pressure field, but only a little this early; the table has every row.
check tradeoff 0 "Convergence of the reference" "$bin" tradeoff --size 0.003 --end-time 2e-5 --seeds 2 \
  --threads 1 --only finer perturbed n5 --out "$tmp/trade"
csv="$tmp/trade/tradeoff.csv"
row() { grep "^$1," "$csv" | sed 's/"[^"]*"//' ; }  # drop the quoted description
col() { row "$1" | awk -F, -v c="$2" '{print $c}'; }  # fields: 1 name, 2 (empty), 3 grains, ...
[[ $(grep -c . "$csv") -eq 5 ]] || { echo "FAIL tradeoff rows: $(cat "$csv")"; fail=$((fail + 1)); }
[[ "$(col reference 8) $(col reference 9) $(col reference 12)" == "0 0 0" ]] ||
  { echo "FAIL tradeoff: reference against itself: $(row reference)"; fail=$((fail + 1)); }
awk -v e="$(col perturbed 9)" 'BEGIN { exit !(e > 0 && e < 1e-3) }' ||
  { echo "FAIL tradeoff: perturbed P error $(col perturbed 9) not in (0, 1e-3)"; fail=$((fail + 1)); }
[[ "$(col n5 14)" == "2" && -s "$tmp/trade/tradeoff.md" && -d "$tmp/trade/runs/n5-s2" ]] ||
  { echo "FAIL tradeoff: seeds column or files: $(row n5)"; fail=$((fail + 1)); }
# --replot draws the plot again from tradeoff.dat alone, to the same script; it names a missing
# or foreign tradeoff.dat and its line.
cp "$tmp/trade/tradeoff.gp" "$tmp/trade.gp"
mkdir -p "$tmp/replot" && cp "$tmp/trade/tradeoff.dat" "$tmp/replot/"
# (without gnuplot it writes the script, says so, and exits 1: nothing was drawn)
check replot "$(command -v gnuplot > /dev/null && echo 0 || echo 1)" "" "$bin" tradeoff --replot \
  --out "$tmp/replot"
cmp -s "$tmp/replot/tradeoff.gp" "$tmp/trade.gp" ||
  { echo "FAIL tradeoff --replot: another tradeoff.gp"; fail=$((fail + 1)); }
grep -q "set label ' 3  n5'" "$tmp/trade.gp" ||
  { echo "FAIL tradeoff.gp: no list entry for n5 (3rd plotted)"; fail=$((fail + 1)); }
check replot-missing 2 "tradeoff.dat: cannot read it" "$bin" tradeoff --replot --out "$tmp/nothing"
printf '# wall_s ...; reference_wall_s 1 seeds 2\n1 0.1 0.1 finer\n' > "$tmp/replot/tradeoff.dat"
check replot-bad 2 "tradeoff.dat:2: not a row of six fields" "$bin" tradeoff --replot --out "$tmp/replot"

echo "$pass passed, $fail failed"
[[ $fail -eq 0 ]]
