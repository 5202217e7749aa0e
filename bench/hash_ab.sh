#!/usr/bin/env bash
# Exactness check for grain-side speed work: the state_hash (and gas_hash) of the test scenes
# (tests/physics/test_determinism.cpp, tests/reliability/test_snapshot.cpp, the sleeping test)
# and of a default-scene run, through `aerofrac run`, for each binary at 1, 2 and 4 threads.
# Every line of one scene must carry one hash. Usage: bench/hash_ab.sh BIN_A [BIN_B ...]
set -euo pipefail
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
r="--set render.enabled=false --set render.movie=false"
scenes=(
  "grains_only|--set cell.width=5e-3 --set cell.length=5e-3 --set gas.mode=off --set grains.initial_speed=0.3 --set run.end_time=4e-5"
  "coupled_explicit|--set cell.width=6e-3 --set cell.length=6e-3 --set run.end_time=5.4e-5"
  "coupled_implicit|--set cell.width=6e-3 --set cell.length=6e-3 --set gas.solver=implicit --set run.end_time=5.4e-5"
  "sleeping|--set cell.width=6e-3 --set cell.length=8e-3 --set run.end_time=2e-4"
  "sleeping_off|--set cell.width=6e-3 --set cell.length=8e-3 --set run.end_time=2e-4 --set grains.sleeping=false"
  "snap_explicit|--set cell.width=0.003 --set cell.length=0.003 --set grains.initial_speed=1.0 --set run.end_time=3e-5"
  "snap_implicit_every_3|--set cell.width=0.003 --set cell.length=0.003 --set grains.initial_speed=1.0 --set gas.solver=implicit --set gas.update_interval=3 --set run.end_time=3e-5"
  "snap_linear_sealed|--set cell.width=0.003 --set cell.length=0.003 --set grains.initial_speed=1.0 --set gas.mode=linear --set gas.outlet_open=false --set run.end_time=3e-5"
  "snap_gas_off|--set cell.width=0.003 --set cell.length=0.003 --set grains.initial_speed=1.0 --set gas.mode=off --set run.end_time=3e-5"
  "snap_no_friction|--set cell.width=0.003 --set cell.length=0.003 --set grains.initial_speed=1.0 --set plates.friction=false --set gas.update_interval=4 --set run.end_time=3e-5"
  "kernel_fine_grid|--set cell.width=6e-3 --set cell.length=6e-3 --set gas.dx=1.4e-4 --set run.end_time=3e-5"
  "kernel_threaded_grid|--set cell.width=0.02 --set cell.length=0.02 --set gas.dx=7e-5 --set run.end_time=2.7e-6"
  "default_5e-4|--set run.end_time=5e-4"
)
for s in "${scenes[@]}"; do
  name=${s%%|*}; sets=${s#*|}
  for b in "$@"; do
    for t in 1 2 4; do
      [[ $name == default_5e-4 && $t == 4 ]] && continue
      rm -rf "$work/run"
      # shellcheck disable=SC2086
      "$b" run $sets $r --threads "$t" --out "$work/run" > /dev/null
      h=$(python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); print(s["steps"], s["state_hash"], s["gas_hash"])' "$work/run/summary.json")
      echo "$name $t $h $b"
    done
  done
done
