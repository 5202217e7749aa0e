#!/usr/bin/env bash
# `aerofrac sweep` end to end, on tiny scenes (3 mm cells, about 370 grains): bad sweep files exit
# 2 naming file, line and key and write nothing; a sweep stopped by SIGTERM during its second run
# and started again skips the finished run (its files untouched), resumes the stopped one from
# its checkpoint and runs the one never started, with the state hash of an uninterrupted run;
# broken runs (no summary.json, with or without a checkpoint) are resumed or restarted; a changed
# sweep file reruns, a longer end time extends; an unreadable checkpoint needs --restart and a
# user's file stops the clearing; the figures are made.
# Usage: sweep_test.sh AEROFRAC [SCRIPTS_DIR] (with SCRIPTS_DIR also scripts/keep_runs: the
# kept runs of a sweep carried to a new output folder count as finished and give the same figures)
set -u
bin=$(realpath "$1")
scripts=${2:+$(realpath "$2")}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0; pass=0
ok() { pass=$((pass + 1)); }
no() { echo "FAIL $*"; fail=$((fail + 1)); }
check() { # name, expected exit code, expected message fragment, command...
  local name=$1 want=$2 msg=$3; shift 3
  local out rc; out=$("$@" 2>&1); rc=$?
  if [[ $rc -ne $want || "$out" != *"$msg"* ]]; then no "$name: exit $rc (want $want), output: $out"; else ok; fi
}
has() { # name, file, fragment
  if grep -qF -- "$3" "$2"; then ok; else no "$1: '$3' not in $2:"; cat "$2"; fi
}
hash_of() { sed -n 's/.*"state_hash": "\([0-9a-f]*\)".*/\1/p' "$1/summary.json"; }
mtime() { stat -c %y "$1"; }

cd "$tmp"
# Three scenes; b runs long enough (about 75,000 steps) to be stopped in the middle.
printf '[gas]\ninjection_pressure = 1e5\n[run]\nend_time = 2e-5\noutput_interval = 1e-5\n' > a.toml
printf '[gas]\ninjection_pressure = 2e5\n[run]\nend_time = 5e-3\noutput_interval = 1e-3\ncheckpoint_wall_minutes = 0\n' > b.toml
printf '[gas]\ninjection_pressure = 3e5\n[run]\nend_time = 2e-5\noutput_interval = 1e-5\n' > c.toml
cat > s.toml <<'EOF'
scenes = ["a.toml", "b.toml", "c.toml"]
cell = 0.003
set = ["render.long_side_px=256", "render.movie=false"]
EOF
sets=(--set cell.width=0.003 --set cell.length=0.003 --set render.long_side_px=256 --set render.movie=false)

# ---- bad sweep files: exit 2, file:line and key, nothing written ----
printf 'cell = "big"\n' > e1.toml
printf 'scenes = ["a.toml"]\ncels = 0.003\n' > e2.toml
printf 'scenes = ["a.toml"]\nset = ["gas.nope=1"]\n' > e3.toml
printf 'scenes = ["a.toml"]\ncell = 0.003\nset = ["cell.width=0.004"]\n' > e4.toml
printf 'scenes = ["a.toml", "missing.toml"]\n' > e5.toml
printf 'scenes = ["a.toml"]\nend_time = -1\n' > e6.toml
printf 'scenes = ["a.toml"]\nseeds = [1, 2, 1]\n' > e7.toml
printf 'scenes = ["a.toml"\n' > e8.toml
printf 'scenes = ["a.toml"]\n[figures]\nfit_window = 1\n' > e9.toml
check type 2 "e1.toml:1: key 'cell': wrong type" "$bin" sweep e1.toml --out out_e1
check unknown 2 "e2.toml:2: unknown key 'cels'" "$bin" sweep e2.toml --out out_e2
check set 2 "e3.toml:2: key 'set': --set gas.nope=1: unknown key 'gas.nope'" "$bin" sweep e3.toml --out out_e3
check twice 2 "e4.toml:3: key 'set': 'cell.width' is already set" "$bin" sweep e4.toml --out out_e4
check scene 2 "e5.toml:1: key 'scenes': cannot open the scene file missing.toml" "$bin" sweep e5.toml --out out_e5
check range 2 "e6.toml:2: key 'end_time'" "$bin" sweep e6.toml --out out_e6
check seeds 2 "e7.toml:2: key 'seeds': seed 1 is listed twice" "$bin" sweep e7.toml --out out_e7
check malformed 2 "e8.toml:" "$bin" sweep e8.toml --out out_e8
check figures 2 "e9.toml:3: unknown key 'figures.fit_window'" "$bin" sweep e9.toml --out out_e9
check missing 2 "cannot open the sweep file" "$bin" sweep none.toml --out out_none
ls -d out_* >/dev/null 2>&1 && no "bad sweep files wrote a folder: $(ls -d out_*)" || ok
check dry 0 "b-s1: new" "$bin" sweep s.toml --out sw --dry-run
[[ -e sw ]] && no "--dry-run wrote sw" || ok

# ---- stopped during the second run ----
"$bin" sweep s.toml --out sw --jobs 1 --threads 1 --gnuplot "" > log1 2>&1 &
sweep_pid=$!
# Once b has written its first output, its run loop takes SIGTERM as "checkpoint and stop".
# SIGTERM to the sweep and its run at once, as a kill by name does: the run must get it once
# (the sweep forwards its own only to runs still going 3 s later; a second one would stop the
# run at once, without a checkpoint).
for _ in $(seq 1200); do [[ -s sw/b-s1/metrics.csv ]] && break; sleep 0.05; done
child=$(sed -n 's/.*b-s1: new -> started, pid \([0-9]*\).*/\1/p' log1)
kill -TERM $sweep_pid $child
wait $sweep_pid; rc=$?
[[ $rc -eq 143 ]] && ok || { no "stopped sweep: exit $rc, want 143"; cat log1; }
has stop log1 "a-s1: done in"
has stop log1 "b-s1: stopped after"
[[ -f sw/a-s1/summary.json ]] && ok || no "a-s1 has no summary.json"
[[ ! -f sw/b-s1/summary.json && -f sw/b-s1/checkpoint.bin ]] && ok ||
  no "b-s1 should be stopped with a checkpoint: $(ls sw/b-s1)"
[[ ! -e sw/c-s1 ]] && ok || no "c-s1 was started after the stop"
[[ -n "$child" ]] && ! kill -0 "$child" 2>/dev/null && ok || no "the run process $child outlived the sweep"
a_time=$(mtime sw/a-s1/summary.json); a_frame=$(mtime sw/a-s1/frames/density_00002.png)

# ---- started again: skip a, resume b, run c; figures ----
check again 0 "figures in sw/figures" "$bin" sweep s.toml --out sw --jobs 1 --threads 1 --gnuplot ""
"$bin" sweep s.toml --out sw --dry-run > log2 2>&1
has dry2 log2 "3 finished"
[[ "$(mtime sw/a-s1/summary.json)" == "$a_time" && "$(mtime sw/a-s1/frames/density_00002.png)" == "$a_frame" ]] &&
  ok || no "a-s1 was rewritten"
has resume sw/logs/b-s1.log "resuming sw/b-s1 from t ="
for f in b-s1/summary.json c-s1/summary.json figures/figures.json figures/fig4_tip.csv figures/fig4_tip.gp; do
  [[ -s sw/$f ]] && ok || no "missing sw/$f"
done
# The stopped and resumed run ends in the state of an uninterrupted one.
"$bin" run b.toml "${sets[@]}" --out ref_b --threads 1 > /dev/null 2>&1
[[ "$(hash_of sw/b-s1)" == "$(hash_of ref_b)" && -n "$(hash_of ref_b)" ]] && ok ||
  no "resumed b-s1 hash $(hash_of sw/b-s1) != uninterrupted $(hash_of ref_b)"

# ---- scripts/keep_runs: what a sweep on a new machine starts from ----
# Kept: scene, summary and metrics of each finished run, and the band counts. Copied into an
# empty output folder, the sweep counts them finished; the figures read the same tables.
if [[ -n "$scripts" ]]; then
  check keep 0 "keep_runs: kept 3 (a-s1, b-s1, c-s1)" "$scripts/keep_runs" sw kept
  for f in a-s1/scene.toml b-s1/summary.json c-s1/metrics.csv b-s1/finger_band.json; do
    [[ -s kept/$f ]] && ok || no "keep_runs: no kept/$f"
  done
  [[ ! -e kept/b-s1/checkpoint.bin && ! -e kept/b-s1/frames ]] && ok || no "keep_runs kept a checkpoint or frames"
  check keep_again 0 "3 kept before, the same" "$scripts/keep_runs" sw kept
  # --frames: the montage's frames of the chosen runs, added to runs kept before; a time past
  # a run's end keeps its last frame; a missing frame is named (exit 1), the run kept without.
  check keep_frames 0 "frames at t = 1e-05, 2e-05 s kept for 1 (a-s1)" \
    "$scripts/keep_runs" sw kept --frames 1e-5 2e-5 --frames-of 'a-*'
  [[ "$(ls kept/a-s1/frames | tr '\n' ' ')" == "density_00001.png density_00002.png pressure_00001.png pressure_00002.png " ]] &&
    ok || no "keep_runs --frames kept: $(ls kept/a-s1/frames | tr '\n' ' ')"
  [[ ! -e kept/b-s1/frames ]] && ok || no "keep_runs --frames-of 'a-*' kept frames of b-s1"
  cmp -s kept/a-s1/frames/pressure_00002.png sw/a-s1/frames/pressure_00002.png && ok ||
    no "a kept frame is not the run's"
  check keep_past_end 0 "kept for 1 (c-s1)" "$scripts/keep_runs" sw kept --frames 1 --frames-of 'c-*'
  [[ "$(ls kept/c-s1/frames | tr '\n' ' ')" == "density_00002.png pressure_00002.png " ]] && ok ||
    no "keep_runs --frames past the end kept: $(ls kept/c-s1/frames | tr '\n' ' ')"
  mkdir -p nf && cp -r sw/b-s1 nf/ && rm nf/b-s1/frames/pressure_00003.png
  check keep_no_frame 1 "frames NOT kept (the run itself is): b-s1: no frames/pressure_00003.png (t = 0.003 s)" \
    "$scripts/keep_runs" nf kept_nf --frames 3e-3
  [[ -s kept_nf/b-s1/metrics.csv && ! -e kept_nf/b-s1/frames ]] && ok || no "keep_runs: b-s1 not kept without its frames"
  # The montage from the kept frames is the montage from the whole run, byte for byte (made
  # from inside each folder: the PNG records the run paths it was drawn from).
  mkdir -p mk && cp -r kept/a-s1 mk/
  (cd sw && "$bin" figures a-s1 --montage-times 1e-5,2e-5 --out ../mont_full --gnuplot "") > /dev/null 2>&1
  (cd mk && "$bin" figures a-s1 --montage-times 1e-5,2e-5 --out ../mont_kept --gnuplot "") > /dev/null 2>&1
  for f in fig2_density.png fig3_pressure.png; do
    [[ -s mont_full/$f ]] && cmp -s mont_full/$f mont_kept/$f && ok || no "kept frames give another $f"
  done
  mkdir -p moved && cp -r kept/. moved/
  check moved 0 "3 finished" "$bin" sweep s.toml --out moved --dry-run
  "$bin" figures sw/a-s1 sw/b-s1 sw/c-s1 --out fig_full --gnuplot "" > /dev/null 2>&1
  "$bin" figures moved/a-s1 moved/b-s1 moved/c-s1 --out fig_kept --gnuplot "" > /dev/null 2>&1
  for f in fig4_tip.csv fig5_tip_scaled.csv fig6_k_mean.csv; do
    [[ -s fig_full/$f ]] && cmp -s fig_full/$f fig_kept/$f && ok || no "kept runs give another $f"
  done
  # A run kept before whose table now differs (not the same run): reported, not replaced.
  cp kept/a-s1/metrics.csv a_metrics && echo "1,2,3" >> kept/a-s1/metrics.csv
  check keep_differs 1 "kept before with ANOTHER metrics.csv (not replaced): a-s1" \
    "$scripts/keep_runs" sw kept
  cmp -s <(head -n -1 kept/a-s1/metrics.csv) a_metrics && ok || no "keep_runs replaced a kept run"
fi

# ---- broken runs: no summary.json with a checkpoint (resume), without one (restart) ----
a_hash=$(hash_of sw/a-s1); c_hash=$(hash_of sw/c-s1); b_time=$(mtime sw/b-s1/summary.json)
rm sw/a-s1/summary.json
rm sw/c-s1/summary.json sw/c-s1/checkpoint.bin
"$bin" sweep s.toml --out sw --jobs 2 --threads 2 --no-figures > log3 2>&1; rc=$?
[[ $rc -eq 0 ]] && ok || { no "broken runs: exit $rc"; cat log3; }
has broken log3 "a-s1: unfinished (no summary.json), with a checkpoint: resumed"
has broken log3 "c-s1: unfinished (no summary.json), no checkpoint: restarted"
has broken log3 "b-s1: finished before (summary.json, same scene): skipped"
[[ "$(mtime sw/b-s1/summary.json)" == "$b_time" ]] && ok || no "b-s1 was rewritten"
[[ "$(hash_of sw/a-s1)" == "$a_hash" && "$(hash_of sw/c-s1)" == "$c_hash" ]] && ok ||
  no "redone runs changed their state hash"

# ---- a changed sweep reruns; a stray file stops the deletion; a longer end time extends ----
sed 's/render.movie=false"/render.movie=false", "gas.ramp_time=5e-5"/' s.toml > s2.toml
# A changed sweep file is another scene: refused, naming the key, unless --restart (issue R 2).
check changed 2 "a-s1 holds the run of another scene (gas.ramp_time = 1e-04 there, 5e-05 in this sweep)" \
  "$bin" sweep s2.toml --out sw --dry-run
check changed_restart 0 "a-s1: holds the run of another scene: cleared and run again (--restart)" \
  "$bin" sweep s2.toml --out sw --dry-run --restart
touch sw/a-s1/notes.txt
check stray 2 "holds files a run does not write" "$bin" sweep s2.toml --out sw --dry-run --restart
rm sw/a-s1/notes.txt
printf 'scenes = ["a.toml"]\ncell = 0.003\nend_time = 4e-5\nset = ["render.long_side_px=256", "render.movie=false"]\n' > s3.toml
check extend 0 "a-s1: finished to an earlier end time or under another tip-stall rule: continued" \
  "$bin" sweep s3.toml --out sw --threads 1 --no-figures
"$bin" run a.toml "${sets[@]}" --set run.end_time=4e-5 --out ref_a --threads 1 > /dev/null 2>&1
[[ "$(hash_of sw/a-s1)" == "$(hash_of ref_a)" ]] && ok || no "extended a-s1 differs from a 4e-5 s run"
[[ $(wc -l < sw/a-s1/metrics.csv) -eq $(wc -l < ref_a/metrics.csv) ]] && ok || no "extended a-s1 metrics rows"
# Another run.stop_after_tip_stall (a key a resume may change) continues a finished run from its
# end instead of running it again; a scene.toml this aerofrac cannot read, with a checkpoint
# beside it, is refused unless --restart (it was cleared, the checkpoint with it).
sed 's/set = \["render/set = ["run.stop_after_tip_stall=1", "render/' s3.toml > s6.toml
check stall_changed 0 "a-s1: finished to an earlier end time or under another tip-stall rule" \
  "$bin" sweep s6.toml --out sw --dry-run
cp -r sw/a-s1 sw_newer && printf '[future]\nkey = 1\n' >> sw_newer/scene.toml
mkdir -p swn && mv sw_newer swn/a-s1 && rm swn/a-s1/summary.json
check unknown_scene 2 "a-s1 holds the run of a scene this aerofrac cannot read" \
  "$bin" sweep s3.toml --out swn --dry-run
[[ -f swn/a-s1/checkpoint.bin ]] && ok || no "the checkpoint beside an unreadable scene was removed"

# ---- an unreadable checkpoint: refused without --restart; a user's file is never deleted ----
# (the sweep once started such a run over with remove_all, the user's files in it included)
printf 'scenes = ["a.toml"]\ncell = 0.003\nset = ["render.long_side_px=256", "render.movie=false"]\n' > s5.toml
"$bin" sweep s5.toml --out sw5 --threads 1 --no-figures > /dev/null 2>&1
a5_hash=$(hash_of sw5/a-s1)
rm sw5/a-s1/summary.json
head -c 100 sw5/a-s1/checkpoint.bin > ck5 && cp ck5 sw5/a-s1/checkpoint.bin
echo mine > sw5/a-s1/frames/notes.txt
check unreadable 2 "this checkpoint cannot be read, and the sweep does not overwrite it" \
  "$bin" sweep s5.toml --out sw5 --threads 1 --no-figures
check unreadable_user_file 2 "holds files a run does not write" \
  "$bin" sweep s5.toml --out sw5 --threads 1 --no-figures --restart
[[ -f sw5/a-s1/frames/notes.txt ]] && ok || no "a user's file in frames/ was deleted"
cmp -s ck5 sw5/a-s1/checkpoint.bin && ok || no "the unreadable checkpoint was overwritten"
rm sw5/a-s1/frames/notes.txt
check restart 0 "a-s1: unfinished, its checkpoint cannot be read: restarted (--restart)" \
  "$bin" sweep s5.toml --out sw5 --threads 1 --no-figures --restart
[[ -n "$a5_hash" && "$(hash_of sw5/a-s1)" == "$a5_hash" ]] && ok || no "restarted a-s1 changed its state hash"

# ---- --preset: applied to every run as on `run` (after the scene file, before the sweep's keys) ----
check preset_changed 2 "a-s1 holds the run of another scene (" \
  "$bin" sweep s3.toml --out sw --preset preview --dry-run
check preset_bad 2 "preset" "$bin" sweep s3.toml --out swq --preset fastest
[[ -e swq ]] && no "a bad --preset wrote swq" || ok
"$bin" sweep s3.toml --out swp --preset preview --threads 1 --no-figures > logp 2>&1; rc=$?
[[ $rc -eq 0 ]] && ok || { no "sweep --preset: exit $rc"; cat logp; }
has preset swp/a-s1/scene.toml "steps_per_contact = 10.0"
has preset swp/a-s1/scene.toml 'solver = "implicit"'
"$bin" run a.toml "${sets[@]}" --set run.end_time=4e-5 --preset preview --out ref_p --threads 1 > /dev/null 2>&1
[[ -n "$(hash_of ref_p)" && "$(hash_of swp/a-s1)" == "$(hash_of ref_p)" ]] && ok ||
  no "sweep --preset preview differs from run --preset preview"
[[ "$(hash_of swp/a-s1)" != "$(hash_of sw/a-s1)" ]] && ok || no "--preset preview changed nothing"

# ---- issue R 2: another sweep file whose runs share names deletes nothing of the first's ----
# (two files that differ only in a `set` key: the second once deleted the first's interrupted
# checkpoint, "no usable checkpoint: restarted", and a finished run's results the same way)
printf 'scenes = ["a.toml"]\ncell = 0.003\nend_time = 3e-5\nset = ["render.long_side_px=256", "render.movie=false"]\n' > r1.toml
sed 's/"render.movie=false"/"render.movie=false", "gas.viscosity=2e-2"/' r1.toml > r2.toml
"$bin" sweep r1.toml --out swr --threads 1 --no-figures > /dev/null 2>&1
cp swr/a-s1/checkpoint.bin ckr && cp swr/a-s1/summary.json sumr
check other_sweep 2 "a-s1 holds the run of another scene (gas.viscosity = 0.018 there, 0.02 in this sweep)" \
  "$bin" sweep r2.toml --out swr --threads 1 --no-figures
cmp -s ckr swr/a-s1/checkpoint.bin && cmp -s sumr swr/a-s1/summary.json && ok ||
  no "another sweep file's runs deleted the first's finished results"
rm swr/a-s1/summary.json
check other_sweep_unfinished 2 "a-s1 holds the run of another scene" \
  "$bin" sweep r2.toml --out swr --threads 1 --no-figures
cmp -s ckr swr/a-s1/checkpoint.bin && ok || no "another sweep file's runs deleted the first's checkpoint"
check other_sweep_restart 0 "a-s1: holds the run of another scene: cleared and run again (--restart)" \
  "$bin" sweep r2.toml --out swr --threads 1 --no-figures --restart
has other_sweep_restart swr/a-s1/scene.toml "viscosity = 0.02"

# ---- issue R 13: a sweep of a million runs is refused at once, not planned ----
printf 'scenes = ["a.toml"]\ncell = 0.003\n[grid]\n"gas.viscosity" = [1,2,3,4,5,6,7,8,9,10]\n"gas.p0" = [1e5,2e5,3e5,4e5,5e5,6e5,7e5,8e5,9e5,1e6]\n"gas.injection_pressure" = [1e5,2e5,3e5,4e5,5e5,6e5,7e5,8e5,9e5,1e6]\n"gas.ramp_time" = [0,1,2,3,4,5,6,7,8,9]\n"gas.safety" = [0.1,0.2,0.3,0.4,0.5,0.6,0.7,0.8,0.9,1]\n"grains.density" = [1,2,3,4,5,6,7,8,9,10]\n' > big.toml
check big_grid 2 "the grid's 6 keys make 1000000 points, more than a sweep may have (10000 runs)" \
  timeout 20 "$bin" sweep big.toml --out swbig --dry-run
[[ -e swbig ]] && no "a refused sweep wrote swbig" || ok

echo "$pass passed, $fail failed"
[[ $fail -eq 0 ]]
