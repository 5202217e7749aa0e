#!/usr/bin/env bash
# The late phase of the paper run (issue H), side by side: each binary resumes a copy of the
# same cached checkpoint (`aerofrac bench coupled --late` makes it once into CACHE, or any run
# folder with a checkpoint.bin) for STEPS steps, at 1 and 2 threads, the binaries alternating
# within every repeat; the split is the difference of summary.json's cumulative step timers
# between a first resume of 2 steps (list rebuild and warm-up) and a second one of STEPS more.
# Works with any aerofrac binary that has `run --resume`, so an old build can be the baseline.
# Prints one JSON line per run (with the resumed run's state_hash), then the medians.
# A binary given as BIN:KEY=VALUE resumes with --set KEY=VALUE (a key a resume may change, such
# as numerics.path), so one build's two paths compare side by side.
# Usage: bench/late_ab.sh CACHE STEPS REPEATS BIN_A[:KEY=VALUE] [BIN_B[:KEY=VALUE] ...]
set -euo pipefail
cache=$(realpath "$1"); steps=$2; reps=$3; shift 3
bins=(); sets=()
for b in "$@"; do
  bins+=("$(realpath "${b%%:*}")")
  if [[ $b == *:* ]]; then sets+=("--set ${b#*:}"); else sets+=(""); fi
done
work=$(mktemp -d); log=$(mktemp)
trap 'rm -rf "$work" "$log"' EXIT
# The checkpoint header: step (int64 at byte 48) and time (float64 at 56).
read -r ck t0 <<< "$(python3 -c 'import struct,sys; print(*struct.unpack_from("<qd", open(sys.argv[1], "rb").read(88), 48))' "$cache/checkpoint.bin")"
dt=$(python3 -c "print(repr($t0 / $ck))")
warm=$(python3 -c "print(repr(($ck + 2) * $dt))")
end=$(python3 -c "print(repr(($ck + 2 + $steps) * $dt))")
for r in $(seq "$reps"); do
  for t in 1 2; do
    for k in "${!bins[@]}"; do
      rm -rf "$work/run"; cp -r "$cache" "$work/run"
      # shellcheck disable=SC2086 # the set is one --set KEY=VALUE or nothing
      "${bins[$k]}" run --resume "$work/run" --set run.end_time="$warm" ${sets[$k]} --threads "$t" > /dev/null
      cp "$work/run/summary.json" "$work/warm.json"
      # shellcheck disable=SC2086
      "${bins[$k]}" run --resume "$work/run" --set run.end_time="$end" ${sets[$k]} --threads "$t" > /dev/null
      python3 - "$work/warm.json" "$work/run/summary.json" "$k" "$t" "$(uptime | sed 's/.*average: //')" <<'PY' | tee -a "$log"
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
n = b["steps"] - a["steps"]
split = {k: 1e3 * (b["timers_s"][k] - a["timers_s"][k]) / n for k in a["timers_s"]}
split["total"] = sum(split.values())
print(json.dumps({"bin": int(sys.argv[3]), "threads": int(sys.argv[4]), "steps": n,
                  "grains": b["grains"],
                  "ms_per_step": {k: round(v, 3) for k, v in split.items()},
                  "state_hash": b["state_hash"], "load": sys.argv[5]}))
PY
    done
  done
done
python3 - "$log" "$@" <<'PY'
import json, statistics, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
bins = sys.argv[2:]
keys = list(rows[0]["ms_per_step"])
print(f"\nmedians of ms per step over the repeats ({len(rows) // (2 * len(bins))} each):")
print("| binary | threads | " + " | ".join(keys) + " |")
print("|---|---|" + "---|" * len(keys))
for k, b in enumerate(bins):
    for t in (1, 2):
        sel = [r for r in rows if r["bin"] == k and r["threads"] == t]
        med = {key: statistics.median(r["ms_per_step"][key] for r in sel) for key in keys}
        print(f"| {k}: {b} | {t} | " + " | ".join(f"{med[key]:.2f}" for key in keys) + " |")
        print(f"  state hashes: {sorted(set(r['state_hash'] for r in sel))}")
for k, b in enumerate(bins):
    m = lambda t: statistics.median(r["ms_per_step"]["total"] for r in rows if r["bin"] == k and r["threads"] == t)
    print(f"{k}: 2-thread speed-up {m(1) / m(2):.2f}")
PY
