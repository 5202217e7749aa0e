#!/usr/bin/env python3
"""scripts/finger_metrics on synthetic run folders whose answers are known: straight fingers
from the inlet, 4 of them at 100 kPa and 8 at 200 kPa, two seeds each, reaching past the fixed
band (3 to 8 mm) from the second output on, and metrics.csv rows with a known fall of <k>.
Checks the fixed-band count, the falls, the seed spread and the verdict; and that an unfinished
run is left out and named. Usage: finger_metrics_test.py SCRIPT"""
import csv
import json
import os
import struct
import subprocess
import sys
import tempfile

script = sys.argv[1]
NX, NY, DX = 64, 40, 5e-4  # 3.2 cm x 2 cm
RHO0 = 0.42
COLS = ["t", "step", "tip_y", "k_mean", "k_peak", "finger_count", "finger_width", "wall_s"]


def npy(path, rows):
    header = "{'descr': '<f8', 'fortran_order': False, 'shape': (%d, %d), }" % (NY, NX)
    header += " " * (117 - len(header)) + "\n"
    with open(path, "wb") as f:
        f.write(b"\x93NUMPY\x01\x00" + struct.pack("<H", len(header)) + header.encode())
        f.write(struct.pack(f"<{NX * NY}d", *[v for r in rows for v in r]))


def make_run(root, name, pi, seed, fingers, k_fall, finished=True):
    d = os.path.join(root, name)
    os.makedirs(os.path.join(d, "fields"))
    open(os.path.join(d, "scene.toml"), "w").write(
        f"[grains]\nrho_s0 = {RHO0}  # note\n[gas]\ninjection_pressure = {pi}  # Pa\n"
        f"[run]\nseed = {seed}\n")
    with open(os.path.join(d, "metrics.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(COLS)
        for k, t in enumerate((0.0, 1e-3, 2e-3, 3e-3)):
            k_mean = 0.0 if k == 0 else 2000.0 * (1.0 - k_fall * (k - 1) / 2)
            w.writerow([t, 100 * k, 0.01 * k, k_mean, 0.9 * k_mean, fingers if k else 0,
                        1e-3 if k else 0, 1.0 * k])
            # Fingers (rho_s = 0) two cells wide, evenly spaced, as deep as 10 mm from output 1.
            depth = 0 if k == 0 else 20
            rows = [[0.0 if (j < depth and i % (NX // fingers) < 2) else 0.6 for i in range(NX)]
                    for j in range(NY)]
            npy(os.path.join(d, "fields", f"solid_fraction_{k:05d}.npy"), rows)
            json.dump({"t": t, "spacing": [DX, DX], "shape": [NY, NX]},
                      open(os.path.join(d, "fields", f"fields_{k:05d}.json"), "w"))
    if finished:
        open(os.path.join(d, "summary.json"), "w").write("{}")


with tempfile.TemporaryDirectory() as tmp:
    runs, out = os.path.join(tmp, "runs"), os.path.join(tmp, "out")
    # <k> falls by 10% per ms at 100 kPa and 30% at 200 kPa: faster at the higher pressure.
    for seed in (1, 2):
        make_run(runs, f"PI100kPa-s{seed}", 100000.0, seed, 4, 0.2)
        make_run(runs, f"PI200kPa-s{seed}", 200000.0, seed, 8, 0.6)
    make_run(runs, "PI300kPa-s1", 300000.0, 1, 5, 0.0, finished=False)
    r = subprocess.run([script, runs, out, "--gnuplot", ""], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "left out (not finished): PI300kPa-s1" in r.stdout, r.stdout
    rows = list(csv.DictReader(open(os.path.join(out, "finger_metrics.csv"))))
    by = {(float(x["injection_pressure_pa"]), float(x["t_s"])): x for x in rows}
    assert len(rows) == 8, len(rows)  # 2 pressures x 4 outputs
    assert by[(1e5, 0.002)]["band_count_mean"] == "4", by[(1e5, 0.002)]
    assert by[(2e5, 0.003)]["band_count_mean"] == "8", by[(2e5, 0.003)]
    assert by[(2e5, 0.003)]["band_count_std"] == "0"
    assert by[(1e5, 0.0)]["band_count_mean"] == "nan"  # no finger reaches the band yet
    falls = {(float(x["injection_pressure_pa"]), x["metric"]): x
             for x in csv.DictReader(open(os.path.join(out, "finger_falls.csv")))}
    assert abs(float(falls[(1e5, "k_mean")]["ratio_t1_over_t0"]) - 0.8) < 1e-6
    assert abs(float(falls[(2e5, "k_mean")]["ratio_t1_over_t0"]) - 0.4) < 1e-6
    v = json.load(open(os.path.join(out, "finger_metrics.json")))
    assert v["metrics"]["k_mean"]["falls_faster_at_higher_pressure"] is True, v
    assert v["metrics"]["band_count"]["falls_faster_at_higher_pressure"] is False  # no fall
    assert abs(v["metrics"]["k_mean"]["d_ratio_d_log_pressure"] + 0.4 / 0.693147) < 1e-5
    assert v["seeds_per_pressure"] == {"100000": 2, "200000": 2}, v
    assert os.path.exists(os.path.join(out, "finger_metrics.gp"))

# Rows denser than the fields (run.metrics_interval): a field belongs to the row of its time, not
# to the row of its number; rows without a field have no band count. Then the same runs as
# scripts/keep_runs keeps them (finger_band.json in place of fields/) give the same table.
keep = os.path.join(os.path.dirname(os.path.abspath(script)), "keep_runs")
with tempfile.TemporaryDirectory() as tmp:
    runs, out = os.path.join(tmp, "runs"), os.path.join(tmp, "out")
    for seed in (1, 2):
        make_run(runs, f"PI100kPa-s{seed}", 100000.0, seed, 4, 0.2)
        d = os.path.join(runs, f"PI100kPa-s{seed}")
        rows = list(csv.reader(open(os.path.join(d, "metrics.csv"))))
        dense = [rows[0]]
        for r0, r1 in zip(rows[1:], rows[2:]):  # a row halfway between each pair of outputs
            dense += [r0, [str((float(a) + float(b)) / 2) for a, b in zip(r0, r1)]]
        dense.append(rows[-1])
        csv.writer(open(os.path.join(d, "metrics.csv"), "w", newline="")).writerows(dense)
    r = subprocess.run([script, runs, out, "--gnuplot", ""], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    table = list(csv.DictReader(open(os.path.join(out, "finger_metrics.csv"))))
    by = {float(x["t_s"]): x["band_count_mean"] for x in table}
    assert len(table) == 7, len(table)
    assert by[0.002] == "4" and by[0.003] == "4", by  # the fields of 2 and 3 ms, not of rows 2, 3
    assert by[0.0005] == "nan" and by[0.0025] == "nan", by  # no field at these rows
    # The plot's data: the band's block holds the field times alone, so its line joins them (a
    # NaN row between two outputs would break it into dots); blocks go metric by metric.
    blocks = open(os.path.join(out, "finger_metrics.dat")).read().split("\n\n\n")
    band = [l.split() for l in blocks[2].splitlines() if l and not l.startswith("#")]
    assert [float(t) for t, _, _ in band] == [1.0, 2.0, 3.0], band  # ms; none reached it at 0
    assert all(m == "4" for _, m, _ in band), band
    # --replot draws the same plot data from the table alone (the runs may be gone). (The run
    # itself draws through the same path, so this checks the option's wiring and its outputs.)
    out3 = os.path.join(tmp, "out3")
    r = subprocess.run([script, "--replot", os.path.join(out, "finger_metrics.csv"), out3,
                        "--gnuplot", ""], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    for name in ("finger_metrics.dat", "finger_metrics.gp"):
        assert open(os.path.join(out3, name)).read() == open(os.path.join(out, name)).read(), name
    assert not os.path.exists(os.path.join(out3, "finger_metrics.csv"))
    kept = os.path.join(tmp, "kept")
    r = subprocess.run([sys.executable, keep, runs, kept], capture_output=True, text=True)
    assert r.returncode == 0 and "kept 2 (PI100kPa-s1, PI100kPa-s2)" in r.stdout, r
    assert not os.path.exists(os.path.join(kept, "PI100kPa-s1", "fields"))
    out2 = os.path.join(tmp, "out2")
    r = subprocess.run([script, kept, out2, "--gnuplot", ""], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert open(os.path.join(out2, "finger_metrics.csv")).read() == \
        open(os.path.join(out, "finger_metrics.csv")).read()
    # Kept for another band: no counts, said so, rather than counts of the wrong rows.
    r = subprocess.run([script, kept, out2, "--gnuplot", "", "--band", "0.001", "0.002"],
                       capture_output=True, text=True)
    assert r.returncode == 0 and "kept for the band [0.003, 0.008]" in r.stdout, r
    assert all(x["band_count_mean"] == "nan"
               for x in csv.DictReader(open(os.path.join(out2, "finger_metrics.csv"))))
    # ... and its plot block is the one-line placeholder: an empty block would not count as a
    # gnuplot index, and every later metric would be drawn from the block after its own.
    blocks = open(os.path.join(out2, "finger_metrics.dat")).read().split("\n\n\n")
    assert len(blocks) == 6 + 1, len(blocks)  # six metrics x one pressure, and the file's end
    assert blocks[2].strip().splitlines()[-1] == "nan nan nan", blocks[2]
    assert blocks[3].strip().splitlines()[-1] != "nan nan nan", blocks[3]
print("finger_metrics_test: ok")
