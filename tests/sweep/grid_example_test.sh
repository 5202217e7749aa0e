#!/usr/bin/env bash
# The two-key grid of configs/sweeps/grid-example.toml end to end (2 viscosities x 2 pressures x
# 2 seeds in a 3 mm cell): 8 run folders named after their values, sweep.csv with one row per
# run and a column per varied key (each row's values those of its folder's scene), and figures
# with one curve per grid point, its two seeds averaged (figures.json's groups, fig4's CSV).
# Usage: grid_example_test.sh AEROFRAC SOURCE_DIR
set -u
bin=$(realpath "$1")
example=$(realpath "$2/configs/sweeps/grid-example.toml")
py=/usr/bin/python3; [[ -x $py ]] || py=python3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
"$bin" sweep "$example" --out grid --threads 1 --gnuplot "" > sweep.log 2>&1 ||
  { echo "FAIL sweep: $(tail -5 sweep.log)"; exit 1; }
"$bin" sweep "$example" --out grid --summary > summary.log 2>&1 ||
  { echo "FAIL --summary: $(cat summary.log)"; exit 1; }
"$bin" sweep "$example" --out grid --plan > plan.json 2> plan.log || { echo "FAIL --plan"; exit 1; }
exec "$py" - << 'PY'
import csv, json, os, sys
bad = []
rows = list(csv.DictReader(open("grid/sweep.csv")))
want = {(mu, p) for mu in ("0.018", "0.036") for p in ("100000", "200000")}
if len(rows) != 8: bad.append(f"sweep.csv: {len(rows)} rows, want 8")
for r in rows:
    name = f"injection_pressure={r['gas.injection_pressure']},viscosity={r['gas.viscosity']}-s{r['seed']}"
    if r["run"] != name: bad.append(f"sweep.csv: run {r['run']}, its columns say {name}")
    scene = open(os.path.join("grid", r["run"], "scene.toml")).read()
    if f"viscosity = {r['gas.viscosity']}" not in scene: bad.append(f"{r['run']}: scene.toml viscosity")
    if not r["state_hash"] or r["stop_reason"] != "end_time" or not r["final_tip_y_m"]:
        bad.append(f"sweep.csv: {r['run']} without hash, stop or Y_t: {r}")
if {(r["gas.viscosity"], r["gas.injection_pressure"]) for r in rows} != want or \
   sorted(r["seed"] for r in rows) != ["1"] * 4 + ["2"] * 4:
    bad.append("sweep.csv: not the 4 points x 2 seeds")
groups = json.load(open("grid/figures/figures.json"))["groups"]
got = {(g["point"].get("gas.viscosity"), "%d" % g["injection_pressure_Pa"]) for g in groups}
if len(groups) != 4 or got != want: bad.append(f"figures.json: groups {got}, want {want}")
if any(g["seeds"] != [1, 2] for g in groups): bad.append("figures.json: a point without both seeds")
curves = {l.split(",")[0] for l in open("grid/figures/fig4_tip.csv").read().splitlines()[1:]}
if curves != {"0", "1", "2", "3"}: bad.append(f"fig4_tip.csv: curves {sorted(curves)}, want 4")
plan = json.load(open("plan.json"))["runs"]
if plan[0]["point"] != {"gas.injection_pressure": "100000", "gas.viscosity": "0.018"} or plan[0]["scene_file"] is not None:
    bad.append(f"--plan: first run {plan[0]}")
for b in bad: print("FAIL", b)
if not bad: print("grid example: 8 runs, sweep.csv by key, 4 curves of 2 seeds")
sys.exit(1 if bad else 0)
PY
