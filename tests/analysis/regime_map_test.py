#!/usr/bin/python3
"""scripts/regime_map on synthetic run folders whose answers are known: tips growing at
v = 5 m/s sqrt(P_I / 1e5 Pa) (the paper's law, so the speed exponent is 0.5) with a gap of a
tenth of Y_t (fingers), and one point pushed off the inlet (a gap of 0.6 Y_t). Checks each
run's class at the threshold's two sides, its speed, Mach number, drainage number and arrest
time, the per-point table and the family's exponent, and that a run without the shape columns
is refused by name. Usage: regime_map_test.py SCRIPT"""
import csv
import math
import os
import subprocess
import sys
import tempfile

script = sys.argv[1]
L = 0.04


def make_run(root, name, pi, seed, gap_fraction, viscosity=0.018, shape_columns=True):
    d = os.path.join(root, name)
    os.makedirs(d)
    with open(os.path.join(d, "scene.toml"), "w") as f:
        f.write(f"[cell]\nlength = {L}  # m\n[gas]\ninjection_pressure = {pi}\n"
                f"viscosity = {viscosity}\n[run]\nseed = {seed}\n")
    v = 5.0 * math.sqrt(pi / 1e5)
    with open(os.path.join(d, "metrics.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["t", "tip_y"] + (["gap_depth", "finger_length", "branch_points"]
                                     if shape_columns else []))
        for k in range(41):
            t = 1e-4 * k
            # Linear growth, then arrested at 12 mm.
            y = min(0.012, v * t)
            row = [repr(t), repr(y)]
            if shape_columns:
                row += [repr(gap_fraction * y), repr(4 * y), "3"]
            w.writerow(row)
    return d


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


failures = []


def check(cond, what):
    if not cond:
        failures.append(what)


with tempfile.TemporaryDirectory() as tmp:
    runs = os.path.join(tmp, "runs")
    for pi in (1e5, 2e5, 4e5):
        for seed in (1, 2):
            make_run(runs, f"p{int(pi)}-s{seed}", pi, seed, 0.39)
    make_run(runs, "pushed-s1", 5e4, 1, 0.4, viscosity=0.006)
    still = make_run(runs, "still-s1", 2e4, 1, 0.0)
    # Nothing opens: the tip stays under a grain diameter (140 um).
    with open(os.path.join(still, "metrics.csv"), "w") as f:
        f.write("t,tip_y,gap_depth,finger_length,branch_points\n")
        for k in range(41):
            f.write(f"{1e-4 * k!r},0,0,0,0\n")
    out = os.path.join(tmp, "out")
    r = subprocess.run([script, runs, out, "--gnuplot", ""], capture_output=True, text=True)
    check(r.returncode == 0, f"exit {r.returncode}: {r.stderr}")
    rows = {x["dir"]: x for x in read(os.path.join(out, "regime_runs.csv"))}
    check(len(rows) == 8, f"{len(rows)} runs")
    check(rows["still-s1"]["class"] == "still" and rows["still-s1"]["speed"] == "",
          f"still: {rows['still-s1']}")
    del rows["still-s1"]
    for name, x in rows.items():
        pi = float(x["P_I"])
        check(x["class"] == ("pushed" if name.startswith("pushed") else "fingers"),
              f"{name}: class {x['class']}")
        # Over the linear stretch the slope is exact.
        check(abs(float(x["speed"]) / (5.0 * math.sqrt(pi / 1e5)) - 1) < 1e-5, f"{name}: speed {x['speed']}")
        # c = sqrt(P0 / (phi rho_s rho_m)) with the defaults: 12.81 m/s.
        c = math.sqrt(1e5 / (0.58 * 0.42 * 2500))
        check(abs(float(x["c"]) - c) < 1e-3, f"{name}: c {x['c']}")
        check(abs(float(x["mach"]) - float(x["speed"]) / c) < 1e-5, f"{name}: mach")
        # D0 = kappa0 P0 / (phi mu), kappa0 = a^2 phi^3 / (45 rho_s^2), a = <r^3>/<r^2> = 70.46 um
        # for radii uniform in 70 um +- 10%.
        kappa0 = 70.4651e-6 ** 2 * 0.58 ** 3 / (45 * 0.42 ** 2)
        d0 = kappa0 * 1e5 / (0.58 * float(x["viscosity"]))
        check(abs(float(x["N_D"]) / (d0 / (c * L)) - 1) < 1e-5, f"{name}: N_D {x['N_D']}")
        # The arrest: the first output with Y_t >= 0.9 x 12 mm.
        t_stop = math.ceil(0.9 * 0.012 / (5.0 * math.sqrt(pi / 1e5)) / 1e-4 - 1e-9) * 1e-4
        check(abs(float(x["t_stop"]) - t_stop) < 1e-9, f"{name}: t_stop {x['t_stop']} != {t_stop}")
        check(abs(float(x["branch_density"]) - 3 / (4 * float(x["tip_stop"]))) < 1e-3,
              f"{name}: branch density {x['branch_density']}")
    points = read(os.path.join(out, "regime_points.csv"))
    check(len(points) == 5, f"{len(points)} points")
    check(all(p["seeds"] == ("1" if p["P_I_Pa"] in ("50000", "20000") else "2") for p in points),
          "seeds")
    fam = read(os.path.join(out, "regime_speed.csv"))
    check(len(fam) == 1 and abs(float(fam[0]["speed_exponent"]) - 0.5) < 1e-3
          and fam[0]["runs"] == "6", f"family {fam}")
    # A run from before the shape columns is refused, naming its file.
    old = os.path.join(tmp, "old")
    make_run(old, "a-s1", 1e5, 1, 0.1, shape_columns=False)
    r = subprocess.run([script, old, os.path.join(tmp, "o2"), "--gnuplot", ""],
                       capture_output=True, text=True)
    check(r.returncode == 2 and "a-s1" in r.stderr and "gap_depth" in r.stderr,
          f"old run: exit {r.returncode}, {r.stderr}")

if failures:
    print("FAILED:\n  " + "\n  ".join(failures))
    sys.exit(1)
print("regime_map: all checks passed")
