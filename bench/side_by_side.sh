#!/usr/bin/env bash
# Times aerofrac's grain benchmark and LAMMPS (Debian's `lammps`) on the same scene, side by
# side in one run: ../shared/peers/lammps/ at 200,000 grains, loose and dense, 1 and 2 threads
# (LAMMPS: 1 and 2 MPI ranks; Debian's build has no OPENMP package). Prints one line per run.
# Usage: bench/side_by_side.sh AEROFRAC [STEPS] [REPEATS]
set -euo pipefail
bin=$(realpath "$1"); steps=${2:-2000}; reps=${3:-3}
peer=$(cd "$(dirname "$0")/../../shared/peers/lammps" 2>/dev/null && pwd || echo /work/shared/peers/lammps)
work=${BENCH_WORK:-/tmp/aerofrac-lammps}; mkdir -p "$work"; cd "$work"; cp "$peer"/in.* .
[[ -f dense_0.07.data ]] || mpirun --allow-run-as-root -np 2 lmp -in in.dense_prep -var L 0.07 -var phid 0.87 > prep.log
lammps_rate() { # ranks, extra args...
  local np=$1; shift
  local out; out=$(mpirun --allow-run-as-root -np "$np" --bind-to core lmp -in in.disks2d -var L 0.07 -var nsteps "$steps" "$@" | grep "Loop time" | tail -1)
  # "Loop time of T on P procs for S steps with N atoms"
  awk '{printf "{\"grain_steps_per_s\": %.4g, \"loop_s\": %s}\n", $12 * $9 / $4, $4}' <<< "$out"
}
for r in $(seq "$reps"); do
  for t in 1 2; do
    echo "lammps loose np=$t $(lammps_rate $t)"
    echo "aerofrac loose threads=$t $("$bin" bench grains --scene loose --grains 200000 --steps "$steps" --threads $t)"
    echo "lammps dense np=$t $(lammps_rate $t -var init data -var datafile dense_0.07.data)"
    echo "aerofrac dense threads=$t $("$bin" bench grains --scene dense --grains 200000 --steps "$steps" --threads $t)"
  done
done
