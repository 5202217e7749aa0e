# Sourced by bench/side_by_side.sh and bench/late_vs_lammps.sh: the one way they run the peer
# (bench/lammps/, Debian's `lmp` under mpirun). Sets `peer_work` (BENCH_WORK, default
# /tmp/aerofrac-lammps), copies the peer's inputs there and makes its dense 200k state once
# (dense_0.07.data: about 7 minutes; kept for later runs).
peer_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")/lammps" && pwd)
peer_work=${BENCH_WORK:-/tmp/aerofrac-lammps}
mkdir -p "$peer_work"
cp "$peer_dir"/in.* "$peer_work"/
( cd "$peer_work" && { [[ -f dense_0.07.data ]] ||
  mpirun --allow-run-as-root -np 2 lmp -in in.dense_prep -var L 0.07 -var phid 0.87 > prep.log; } )

# lammps_rate RANKS STEPS [LMP ARGS...]: one run of in.disks2d in the 7 cm cell, printed as
# {"grain_steps_per_s": ..., "loop_s": ...} from LAMMPS's own "Loop time" line.
lammps_rate() {
  local np=$1 nsteps=$2; shift 2
  local out
  out=$(cd "$peer_work" && mpirun --allow-run-as-root -np "$np" --bind-to core lmp -in in.disks2d \
    -var L 0.07 -var nsteps "$nsteps" "$@" | grep "Loop time" | tail -1)
  # "Loop time of T on P procs for S steps with N atoms"
  awk '{printf "{\"grain_steps_per_s\": %.4g, \"loop_s\": %s}\n", $12 * $9 / $4, $4}' <<< "$out"
}
