#!/usr/bin/env bash
# Times aerofrac's grain benchmark and LAMMPS (Debian's `lammps`) on the same scene, side by
# side in one run: bench/lammps/ at 200,000 grains, loose and dense, 1 and 2 threads
# (LAMMPS: 1 and 2 MPI ranks; Debian's build has no OPENMP package), interleaved, REPEATS times;
# the dense runs of both codes start from the same state (the peer's in.dense_prep data file,
# read by `aerofrac bench grains --data`). Each repeat also times the gas stencil against a
# STREAM triad (`aerofrac bench gas`). Prints one line per run, then the medians and ratios.
# Usage: bench/side_by_side.sh AEROFRAC [STEPS] [REPEATS]
set -euo pipefail
bin=$(realpath "$1"); steps=${2:-2000}; reps=${3:-5}
# shellcheck source=bench/lammps_peer.sh
source "$(dirname "$0")/lammps_peer.sh"
cd "$peer_work"
log=$(mktemp)
for r in $(seq "$reps"); do
  for t in 1 2; do
    echo "lammps loose $t $(lammps_rate $t "$steps")" | tee -a "$log"
    echo "aerofrac loose $t $("$bin" bench grains --scene loose --grains 200000 --steps "$steps" --threads $t)" | tee -a "$log"
    echo "lammps dense $t $(lammps_rate $t "$steps" -var init data -var datafile dense_0.07.data)" | tee -a "$log"
    echo "aerofrac dense $t $("$bin" bench grains --scene dense --data dense_0.07.data --steps "$steps" --threads $t)" | tee -a "$log"
    echo "gas stencil $t $("$bin" bench gas --threads $t)" | tee -a "$log"
  done
done
python3 - "$log" <<'PY'
import json, statistics, sys
rows = {}
for line in open(sys.argv[1]):
    code, scene, t, js = line.split(" ", 3)
    rows.setdefault((code, scene, int(t)), []).append(json.loads(js))
med = lambda k, f: statistics.median(d[f] for d in rows[k])
print(f"\nmedians of {len(rows[('lammps', 'loose', 1)])} repeats, grain-steps/s:")
print("| scene | threads / ranks | LAMMPS | aerofrac | ratio |\n|---|---|---|---|---|")
for scene in ("loose", "dense"):
    for t in (1, 2):
        a, b = med(("lammps", scene, t), "grain_steps_per_s"), med(("aerofrac", scene, t), "grain_steps_per_s")
        print(f"| {scene} | {t} | {a:.3g} | {b:.3g} | {b / a:.2f} |")
# Each repeat runs both codes back to back, so its ratio sees the same machine; the median of
# the per-repeat ratios resists a neighbour's load better than the ratio of medians.
for scene in ("loose", "dense"):
    for t in (1, 2):
        rs = [b["grain_steps_per_s"] / a["grain_steps_per_s"]
              for a, b in zip(rows[("lammps", scene, t)], rows[("aerofrac", scene, t)])]
        print(f"{scene} {t}: per-repeat ratios " + ", ".join(f"{x:.2f}" for x in rs) +
              f"; median {statistics.median(rs):.2f}")
for scene in ("loose", "dense"):
    for code in ("lammps", "aerofrac"):
        s = med((code, scene, 2), "grain_steps_per_s") / med((code, scene, 1), "grain_steps_per_s")
        print(f"2-thread speed-up, {code} {scene}: {s:.2f}")
for t in (1, 2):
    k = ("gas", "stencil", t)
    print(f"gas stencil, {t} thread(s): triad {med(k, 'stream_triad_GBps'):.2f} GB/s, "
          f"explicit {med(k, 'explicit_GBps_at_80B'):.2f} GB/s = {med(k, 'explicit_fraction_of_triad'):.2f} of the triad")
PY
rm -f "$log"
