#!/usr/bin/env bash
# The Snakemake workflow (workflow/Snakefile) end to end, on a tiny two-pressure sweep (3 mm
# cells): locally with `snakemake -j 2`, then through a real one-node Slurm
# (scripts/local-slurm) with `snakemake --profile workflow/profiles/slurm`. A run job is
# cancelled with scancel in the middle; the workflow run again resumes it from its checkpoint
# (its log says so) to the state hash of the uninterrupted local run, and does not redo the run
# that had finished. Where Slurm cannot be started (no root, no packages) this test FAILS and
# says why: it never passes without having run the scheduler.
# Usage: workflow_test.sh AEROFRAC SOURCE_DIR
set -u
bin=$(realpath "$1")
src=$(realpath "$2")
tmp=$(mktemp -d /tmp/aerofrac-workflow.XXXXXX)
chmod 755 "$tmp"
cleanup() {
  squeue -h -o '%i %j' 2> /dev/null | awk -v d="$tmp" '$2 ~ /^aerofrac\./ {print $1}' |
    xargs -r scancel 2> /dev/null || true
  # The cancelled job's own snakemake is not always ended with it (the local Slurm tracks
  # processes by their parent, and it is orphaned): it was seen waiting for ever, its SIGTERM
  # handler waiting too. Whatever still works in this test's folder is this test's, and ends
  # with it: SIGTERM, then SIGKILL for what is left a second later.
  local p left=()
  for p in /proc/[0-9]*; do
    [[ ${p#/proc/} != "$$" && $(readlink "$p/cwd" 2> /dev/null) == "$tmp"* ]] && left+=("${p#/proc/}")
  done
  if [[ ${#left[@]} -gt 0 ]]; then
    echo "workflow: ending ${#left[@]} process(es) left in $tmp: ${left[*]}"
    kill "${left[@]}" 2> /dev/null
    sleep 1
    kill -KILL "${left[@]}" 2> /dev/null
  fi
  rm -rf "$tmp"
}
trap cleanup EXIT
fail=0
no() { echo "FAIL $*"; fail=$((fail + 1)); }
hash_of() { sed -n 's/.*"state_hash": "\([0-9a-f]*\)".*/\1/p' "$1/summary.json"; }
for tool in snakemake sbatch; do
  command -v "$tool" > /dev/null || { echo "FAIL: $tool is not installed (scripts/install-deps installs it)"; exit 1; }
done

cd "$tmp"
export USER=${USER:-$(id -un)}  # Snakemake's Slurm executor reads it
t0=$SECONDS
# b runs long enough (about 300,000 steps, some 30 s) to be cancelled in the middle.
printf '[gas]\ninjection_pressure = 1e5\n[run]\nend_time = 2e-4\noutput_interval = 1e-4\n' > a.toml
printf '[gas]\ninjection_pressure = 2e5\n[run]\nend_time = 2e-2\noutput_interval = 1e-3\ncheckpoint_wall_minutes = 0\n' > b.toml
cat > s.toml << 'TOML'
scenes = ["a.toml", "b.toml"]
cell = 0.003
set = ["render.long_side_px=256", "render.movie=false"]
TOML
# One --config with every key: a second --config replaces the first.
smk=(snakemake -s "$src/workflow/Snakefile")
cfg=(sweep="$tmp/s.toml" aerofrac="$bin" threads=1)

# ---- the plan is aerofrac's ----
plan=$("$bin" sweep s.toml --plan --threads 1 --out "$tmp/local")
[[ $plan == *'"name": "a-s1"'* && $plan == *'"name": "b-s1"'* ]] || no "plan: $plan"

# ---- locally ----
if ! "${smk[@]}" -j 2 --config "${cfg[@]}" out="$tmp/local" > local.log 2>&1; then
  no "local snakemake failed:"
  tail -n 30 local.log
fi
for f in local/a-s1/summary.json local/b-s1/summary.json local/sweep.csv local/figures/figures.json; do
  [[ -s $f ]] || no "local: $f missing"
done

echo "workflow: local part in $((SECONDS - t0)) s"
# ---- on Slurm ----
if ! "$src/scripts/local-slurm" start > slurm-start.log 2>&1; then
  echo "FAIL: could not start a local Slurm (needs root and Debian's slurm-wlm, munge):"
  cat slurm-start.log
  exit 1
fi
echo "workflow: Slurm up at $((SECONDS - t0)) s"
# A status check every second rather than the profile's every 10 s: most of this test's time
# was Snakemake waiting to look again at jobs that had ended.
prof=(--profile "$src/workflow/profiles/slurm" --max-status-checks-per-second 1 --config "${cfg[@]}" out="$tmp/slurm")
"${smk[@]}" "${prof[@]}" > slurm1.log 2>&1 &
wf=$!
# Wait until b's job runs and has written its first output, then cancel it.
jid=""
for _ in $(seq 240); do
  jid=$(squeue -h -t R -o '%i %j' 2> /dev/null | awk '$2 == "aerofrac.b-s1" {print $1; exit}')
  rows=$(grep -c . slurm/b-s1/metrics.csv 2> /dev/null || echo 0)
  [[ -n $jid && $rows -ge 3 ]] && break
  sleep 0.5
done
if [[ -z $jid ]]; then
  no "no running Slurm job for b-s1 was seen"
  squeue
else
  scancel "$jid"
  echo "workflow: b-s1 cancelled at $((SECONDS - t0)) s"
fi
wait $wf
rc1=$?
[[ $rc1 -ne 0 ]] || no "the first workflow run should report the cancelled job (exit $rc1)"
[[ -s slurm/a-s1/summary.json ]] || no "slurm: a-s1 did not finish in the first workflow run"
[[ ! -e slurm/b-s1/summary.json ]] || no "slurm: b-s1 finished before it was cancelled; make it longer"
[[ -s slurm/b-s1/checkpoint.bin ]] || no "slurm: the cancelled b-s1 left no checkpoint"
a_mtime=$(stat -c %Y slurm/a-s1/summary.json 2> /dev/null)
echo "workflow: first Slurm workflow run ended at $((SECONDS - t0)) s"

# Run the workflow again: b resumes, a is not redone.
if ! "${smk[@]}" "${prof[@]}" > slurm2.log 2>&1; then
  no "second workflow run failed:"
  tail -n 30 slurm2.log
fi
grep -rqs "resuming" .snakemake/slurm_logs/rule_run/ || no "no Slurm log says a run resumed"
[[ $(stat -c %Y slurm/a-s1/summary.json 2> /dev/null) == "$a_mtime" ]] || no "a-s1 was redone"
for r in a-s1 b-s1; do
  h_local=$(hash_of "local/$r")
  h_slurm=$(hash_of "slurm/$r" 2> /dev/null)
  [[ -n $h_local && $h_local == "$h_slurm" ]] || no "$r: state hash $h_slurm on Slurm, $h_local locally"
done
for f in slurm/sweep.csv slurm/figures/figures.json; do
  [[ -s $f ]] || no "slurm: $f missing"
done
grep -q "submitted with SLURM jobid" slurm1.log || no "the Slurm run did not go through sbatch"

if ((fail)); then
  echo "--- slurm1.log"; tail -n 40 slurm1.log
  echo "--- slurm2.log"; tail -n 40 slurm2.log
  exit 1
fi
echo "workflow: local and Slurm runs agree; the cancelled job resumed ($((SECONDS - t0)) s)"
