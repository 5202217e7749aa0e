#!/usr/bin/python3
"""scripts/seed_study on run folders with known answers: eight seeds at two pressures on each
path, the fast path's metrics those of the reference plus noise far below the seed spread (every
metric passes, exit 0); the same with the finger width shifted by two seed spreads (that metric
alone fails, exit 3); a group with one path only (left out; no group at all: exit 2); an
unfinished run (named, left out); the speed exponent of v ~ P_I^a from each seed's pair; the
--power table against the normal theory.

Usage: seed_study_test.py SCRIPT (exit 0 when every check holds)."""
import csv
import json
import math
import os
import random
import subprocess
import sys
import tempfile

script = sys.argv[1]
fails = []


def check(cond, what):
    if not cond:
        fails.append(what)


def write_run(folder, path, seed, pi, speed, width, finished=True, numerics_key=True):
    os.makedirs(folder)
    numerics = f'[numerics]\npath = "{path}"\n' if numerics_key else ""
    with open(os.path.join(folder, "scene.toml"), "w") as f:
        f.write(f"[cell]\nwidth = 0.02\nlength = 0.02\n[gas]\ninjection_pressure = {pi}\n"
                f"{numerics}[run]\nseed = {seed}\n")
    with open(os.path.join(folder, "metrics.csv"), "w") as f:
        f.write("t,step,tip_y,k_mean,finger_count,finger_width,wall_s\n")
        for k in range(21):
            # Rows on whole steps of the run's own dt: a little off the output times.
            t = k * 1e-4 * (1 + 2e-5 * (seed % 3 - 1))
            tip = max(0.0, speed * (t - 2e-4))
            # The last row's pattern differs from the one before: a study that took the row
            # before the common time for a run ending a little after it would see it.
            last = k == 20
            f.write(f"{t},{k},{tip},{3000 + seed + (500 if last else 0)},{10 + seed % 3},"
                    f"{width if last else 2 * width},0\n")
    if finished:
        with open(os.path.join(folder, "summary.json"), "w") as f:
            json.dump({"steps": 20}, f)


def make(root, shift_width=0.0, paths=("reference", "fast")):
    rng = random.Random(5)
    for pi in (1e5, 3e5):
        for seed in range(1, 9):
            # The seed's own packing sets its speed and width; the fast path moves them by far
            # less than the spread between seeds, as a change of summation order should.
            speed = 2.0 * (pi / 1e5) ** 0.4 * (1 + 0.1 * rng.uniform(-1, 1))
            width = 1e-3 * (1 + 0.1 * rng.uniform(-1, 1))
            for path in paths:
                eps = 1 + (1e-4 * rng.uniform(-1, 1) if path == "fast" else 0.0)
                w = width * eps + (shift_width if path == "fast" else 0.0)
                write_run(os.path.join(root, f"p{pi:g}-{path}-s{seed}"), path, seed, pi,
                          speed * eps, w, numerics_key=not (path == "reference" and seed == 1))


def study(runs, out):
    return subprocess.run([script, out, runs], capture_output=True, text=True)


def rows(out):
    with open(os.path.join(out, "seed_study.csv"), newline="") as f:
        return list(csv.DictReader(f))


with tempfile.TemporaryDirectory() as tmp:
    same = os.path.join(tmp, "same")
    make(same)
    write_run(os.path.join(same, "unfinished"), "fast", 9, 1e5, 1.0, 1e-3, finished=False)
    r = study(same, os.path.join(tmp, "out-same"))
    check(r.returncode == 0, f"equal paths: exit {r.returncode}: {r.stdout} {r.stderr}")
    check("unfinished: not finished, left out" in r.stderr, f"unfinished run: {r.stderr}")
    got = rows(os.path.join(tmp, "out-same"))
    metrics = {x["metric"] for x in got}
    check(len(got) == 2 * 8 + 1, f"rows: {len(got)}")
    check({"finger width (m)", "tip speed (m/s)", "<k> (1/m)", "Y_t at 0.5 T (m)",
           "speed exponent a (v ~ P_I^a)"} <= metrics, f"metrics: {metrics}")
    check(all(x["passes"] == "True" for x in got), "equal paths: a metric fails")
    check(all(x["n_ref"] == "8" and x["n_fast"] == "8" for x in got), "8 seeds a side")
    expo = [x for x in got if x["metric"].startswith("speed exponent")][0]
    check(abs(float(expo["mean_ref"]) - 0.4) < 0.1, f"speed exponent {expo['mean_ref']}")
    speed = [x for x in got if x["metric"] == "tip speed (m/s)" and float(x["pi_pa"]) == 1e5][0]
    check(abs(float(speed["mean_ref"]) - 2.0) < 0.2, f"tip speed {speed['mean_ref']}")
    k = [x for x in got if x["metric"] == "<k> (1/m)" and float(x["pi_pa"]) == 1e5][0]
    check(abs(float(k["mean_ref"]) - 3504.5) < 1e-6, f"<k> of the last rows: {k['mean_ref']}")
    with open(os.path.join(tmp, "out-same", "seed_study.md")) as f:
        check("Verdict: every metric passes." in f.read(), "verdict line")

    shifted = os.path.join(tmp, "shifted")
    make(shifted, shift_width=2e-4)  # two seed spreads (the widths' sd is about 6e-5)
    r = study(shifted, os.path.join(tmp, "out-shifted"))
    check(r.returncode == 3, f"shifted width: exit {r.returncode}")
    bad = {x["metric"] for x in rows(os.path.join(tmp, "out-shifted")) if x["passes"] != "True"}
    check(bad == {"finger width (m)"}, f"shifted width: failing {bad}")
    width = [x for x in rows(os.path.join(tmp, "out-shifted"))
             if x["metric"] == "finger width (m)"][0]
    check(float(width["p"]) < 0.05 and float(width["diff_over_sd"]) > 1.0 / 3.0,
          f"shifted width: p {width['p']}, diff/sd {width['diff_over_sd']}")
    check(math.isclose(float(width["diff"]), 2e-4, rel_tol=1e-2), f"diff {width['diff']}")
    # Each seed's fast run is its reference run shifted: the paired test sees it far more surely.
    check(float(width["paired_p"]) < 1e-6 < float(width["p"]), f"paired p {width['paired_p']}")

    # The control: the reference's seeds 1-4 against 5-8 (the fast runs left out).
    r = subprocess.run([script, "--control", "4", os.path.join(tmp, "out-control"), same],
                       capture_output=True, text=True)
    check(r.returncode in (0, 3), f"control: exit {r.returncode}: {r.stderr}")
    got = rows(os.path.join(tmp, "out-control"))
    check(all(x["n_ref"] == "4" and x["n_fast"] == "4" for x in got), "control: 4 seeds a side")
    check(all(math.isnan(float(x["paired_p"])) for x in got), "control: no seed is paired")
    with open(os.path.join(tmp, "out-control", "seed_study.md")) as f:
        check("| seeds <= 4 | seeds > 4 |" in f.read(), "control: the sides' labels")

    one = os.path.join(tmp, "one")
    make(one, paths=("reference",))
    r = study(one, os.path.join(tmp, "out-one"))
    check(r.returncode == 2 and "no group holds runs of both paths" in r.stderr,
          f"one path: exit {r.returncode}: {r.stderr}")
    r = study(os.path.join(tmp, "nowhere"), os.path.join(tmp, "out-nowhere"))
    check(r.returncode == 2 and "no such folder" in r.stderr, f"no folder: {r.stderr}")

# --power: the criterion's pass rate on two ensembles of the same physics, against the normal
# theory: |diff| < sd / 3 alone holds with probability 2 Phi(sqrt(n / 18)) - 1 (0.495 at eight
# seeds), Welch's test at 0.05 caps a metric at 0.95, so 17 tests together pass at most 0.95^17
# = 0.42 at any n, unless the test is at 0.05 / 17.
r = subprocess.run([script, "--power"], capture_output=True, text=True)
check(r.returncode == 0, f"--power: exit {r.returncode}: {r.stderr}")
table = {int(c[0]): [float(v) for v in c[1:]] for c in
         ([x.strip() for x in line.strip("|").split("|")] for line in r.stdout.splitlines()[2:])}
check(sorted(table) == [8, 16, 32, 70, 150, 300], f"--power: rows {sorted(table)}")
if sorted(table) == [8, 16, 32, 70, 150, 300]:
    check(0.42 < table[8][0] < 0.52, f"--power: one metric at 8 seeds {table[8][0]}")
    check(0.93 < table[300][0] < 0.97, f"--power: one metric at 300 seeds {table[300][0]}")
    check(table[300][1] < 0.5 and table[300][2] > 0.9,
          f"--power: all 17 at 300 seeds {table[300][1]}, corrected {table[300][2]}")
    check(math.isclose(table[8][3], 2.80 * math.sqrt(2 / 8), abs_tol=0.01),
          f"--power: the detectable difference at 8 seeds {table[8][3]}")
r = subprocess.run([script, "--power", "many"], capture_output=True, text=True)
check(r.returncode == 2 and "usage" in r.stderr, f"--power many: {r.returncode} {r.stderr}")

for f in fails:
    print("FAIL:", f)
sys.exit(1 if fails else 0)
