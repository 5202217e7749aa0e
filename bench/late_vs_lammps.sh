#!/usr/bin/env bash
# Issue H item 3, in one run: the coupled step of a late paper-run state (bench/late_ab.sh: a
# cached checkpoint resumed for STEPS steps, the step timers' difference) against LAMMPS's
# grains alone on its dense 200k state (bench/lammps/, as bench/side_by_side.sh runs it), at 1
# and 2 threads / MPI ranks, back to back within every repeat. Prints one line per run, then
# per thread count the medians, the median of the per-repeat ratios (aerofrac coupled
# grain-steps/s over LAMMPS grain-steps/s) and the 2-thread speed-ups.
# AEROFRAC may be BIN:KEY=VALUE, as for bench/late_ab.sh (numerics.path=fast: the fast path).
# Usage: bench/late_vs_lammps.sh CACHE STEPS REPEATS AEROFRAC[:KEY=VALUE] [LAMMPS_STEPS]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
cache=$(realpath "$1"); steps=$2; reps=$3; lsteps=${5:-2000}
bin=$(realpath "${4%%:*}"); if [[ $4 == *:* ]]; then bin+=":${4#*:}"; fi
# shellcheck source=bench/lammps_peer.sh
source "$here/lammps_peer.sh"
log=$(mktemp); trap 'rm -f "$log"' EXIT
for r in $(seq "$reps"); do
  for t in 1 2; do
    echo "lammps $t $(lammps_rate "$t" "$lsteps" -var init data -var datafile dense_0.07.data)" | tee -a "$log"
  done
  # One repeat of the late state, 1 and 2 threads; its JSON lines carry ms_per_step.total.
  bash "$here/late_ab.sh" "$cache" "$steps" 1 "$bin" | grep '^{' | sed 's/^/aerofrac 0 /' | tee -a "$log"
done
python3 - "$log" <<'PY'
import json, statistics, sys
rows = {"lammps": {1: [], 2: []}, "aerofrac": {1: [], 2: []}}
for line in open(sys.argv[1]):
    code, t, js = line.split(" ", 2)
    d = json.loads(js)
    if code == "lammps":
        rows[code][int(t)].append(d["grain_steps_per_s"])
    else:
        rows[code][d["threads"]].append(d["grains"] / (1e-3 * d["ms_per_step"]["total"]))
med = statistics.median
print(f"\nmedians of {len(rows['lammps'][1])} repeats, grain-steps/s:")
print("| threads / ranks | LAMMPS dense 200k, grains alone | aerofrac late state, coupled | ratio (median of per-repeat ratios) |")
print("|---|---|---|---|")
for t in (1, 2):
    a, b = rows["lammps"][t], rows["aerofrac"][t]
    ratios = [y / x for x, y in zip(a, b)]
    print(f"| {t} | {med(a):.3g} | {med(b):.3g} | {med(ratios):.2f} ({', '.join(f'{x:.2f}' for x in ratios)}) |")
for code in rows:
    print(f"2-thread speed-up, {code}: {med(rows[code][2]) / med(rows[code][1]):.2f}")
PY
