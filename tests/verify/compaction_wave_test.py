#!/usr/bin/env python3
"""verify.CompactionWaveSpeed: the front ahead of the fingers is a compaction wave at the
undrained sound speed of grains plus trapped gas, c = sqrt(P0 / (phi rho_s rho_m)), phi = 1 - rho_s,
not gas diffusion (docs/model.md, section 8, derives both and lists these measurements).

Runs configs/verify/compaction_wave.toml (3 mm x 4 cm, fields every 50 us, seed 1) at three
(P0, rho_m) pairs, c = 12.81, 6.41 and 25.63 m/s, once more at half the injection pressure, and
once with the grains frozen (the gas diffusing alone); then, in every dumped pressure field:
- the row means of P - P0 along y (row 0 at the inlet);
- the leading edge: the largest y where that exceeds 1% of P_I, linear between rows;
- the wave's amplitude A: the largest row mean within B = 6 mm behind the leading edge (the
  front is 3.0-4.9 mm wide from 10% to 90% of A);
- the foot: the linearised equations spread a front as a diffusion of D0 / 2, so the level
  f A lies erfcinv(2 f) sqrt(2 D0 t) ahead of the point that moves at c (docs/model.md). Its
  growth adds 3-8% to the leading edge's speed here; the edge less the foot is what moves at c.
Speeds are least-squares lines through the outputs whose leading edge lies between 0.3 L and
L - 6 mm: the band B is off the fingers and the front clear of the outlet.

The checks and their tolerances. The runs are deterministic (the same bits at any thread
count), so the tolerances are set from the scatter over packings: seeds 1-4 of every case,
20 runs (docs/model.md, section 8, lists them). They are not fitted to make anything pass.
1. v / c within TOL_C = 5% at each pair. Measured 1.006-1.013 (baseline), 1.014-1.032
   (rho_m x 4), 1.003-1.017 (P0 x 4), 0.995-1.002 (P_I / 2); the seed standard deviation is
   0.8% at most (rho_m x 4), so 5% is the largest deviation plus more than 2 of those. The raw
   leading edge (1.041-1.099 c) is printed beside it.
2. v scales as the formula says: v(rho_m x 4) / v(baseline) within TOL_RATIO = 4% of 1/2 and
   v(P0 x 4) / v(baseline) within 4% of 2. Measured 0.504-0.511 and 1.994-2.021 (largest
   deviation 2.2%, standard deviation 0.7%). A diffusing front would go with D0 = kappa P0 /
   (phi mu) and not see rho_m at all.
3. Not diffusion, four ways. (a) The leading edge's speed does not depend on P_I: at 1e5 Pa
   it is within TOL_PI = 3% of the 2e5 Pa speed (measured 0.4-0.8% faster), where Eq. 1's
   diffusivity kappa P / (phi mu) rises with the pressure. (b) The front moves at a constant
   speed: its speeds over the window's first and second halves agree within TOL_HALVES = 5%
   (measured within 2.0%), where a front at sqrt(D t) would slow by 19-23% between them.
   (c) At the window's end the leading edge is more than 10 sqrt(D0 t) from the inlet
   (measured 12.8-19.4). (d) With the grains frozen, the gas's own leading edge (the same 1% of
   P_I) grows as sqrt(t): y(2 ms) / y(1 ms) within TOL_SQRT_T = 5% of sqrt(2) (measured within
   1.2%: 4.56-4.67 mm at 1 ms, 6.52-6.56 mm at 2 ms), and at 2 ms the wave's leading edge is
   at least 3 times as far (measured 4.3 times: 28.1-28.3 mm).
4. Undrained: behind the front each grain keeps its gas, phi P / rho_s = phi0 P0 / rho_s0. The
   compaction rho_s - rho_s0 predicted from the measured P that way matches the measured one
   within TOL_UNDRAINED = 5% over the window's second half (measured 0.978-0.997 of it; drained
   gas would raise P with no compaction).

Usage: compaction_wave_test.py AEROFRAC SOURCE_DIR [--keep DIR [--reuse]] [--seed N]
(--keep: write the runs there and keep them; --reuse: measure the runs already there, run only
the missing; --seed: another packing, for the scatter.) 30-36 s on one core.
"""
import argparse
import ast
import json
import math
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import time
import tomllib

B = 6e-3  # m, the band behind the leading edge where the amplitude is read
EDGE_FRACTION = 0.01  # of P_I: the leading edge
OUTLET_MARGIN = 6e-3  # m
INLET_FRACTION = 0.3  # of L: the window starts when the leading edge is past 0.3 L
TOL_C = 0.05
TOL_RATIO = 0.04
TOL_PI = 0.03
TOL_HALVES = 0.05
MIN_DIFFUSION_LENGTHS = 10.0
TOL_UNDRAINED = 0.05

# name, --set overrides, end time (s): long enough for the leading edge to reach L - 6 mm.
CASES = [
    ("baseline", [], 2.2e-3),
    ("density_x4", ["grains.density=10000"], 3.4e-3),
    ("p0_x4", ["gas.p0=4e5"], 1.25e-3),
    ("half_PI", ["gas.injection_pressure=1e5"], 2.2e-3),
]
# The control: the same scene with the grains frozen, so that the gas only diffuses in.
FROZEN = ("frozen", ["grains.mode=frozen"], 2.0e-3)
TOL_SQRT_T = 0.05
MIN_WAVE_OVER_DIFFUSION = 3.0


def load_npy(path):
    """A float64, C-order, 2-D .npy as a list of rows (plain Python: no NumPy needed)."""
    with open(path, "rb") as f:
        b = f.read()
    if b[:6] != b"\x93NUMPY":
        raise ValueError(f"{path}: not a .npy file")
    if b[6] == 1:
        hlen, off = struct.unpack_from("<H", b, 8)[0], 10
    else:
        hlen, off = struct.unpack_from("<I", b, 8)[0], 12
    h = ast.literal_eval(b[off:off + hlen].decode("latin1"))
    if h["descr"] != "<f8" or h["fortran_order"] or len(h["shape"]) != 2:
        raise ValueError(f"{path}: expected float64 C-order (ny, nx), got {h}")
    ny, nx = h["shape"]
    v = struct.unpack_from(f"<{ny * nx}d", b, off + hlen)
    return [v[j * nx:(j + 1) * nx] for j in range(ny)]


def row_means(path):
    return [sum(r) / len(r) for r in load_npy(path)]


def crossing(values, level, dy):
    """The largest y where values (rows at y = (j + 1/2) dy) exceed level, linear between rows."""
    for j in range(len(values) - 1, -1, -1):
        if values[j] > level:
            if j == len(values) - 1:
                return (j + 0.5) * dy
            return (j + 0.5 + (values[j] - level) / (values[j] - values[j + 1])) * dy
    return 0.0


def line_fit(ts, ys):
    """Least squares y = a + v t: v, its standard error, the largest residual."""
    n = len(ts)
    mt, my = sum(ts) / n, sum(ys) / n
    sxx = sum((t - mt) ** 2 for t in ts)
    v = sum((t - mt) * (y - my) for t, y in zip(ts, ys)) / sxx
    res = [y - my - v * (t - mt) for t, y in zip(ts, ys)]
    se = math.sqrt(sum(r * r for r in res) / (n - 2) / sxx) if n > 2 else float("inf")
    return v, se, max(abs(r) for r in res)


def predictions(scene):
    """c, D0 and the model's numbers from a resolved scene.toml."""
    g, gas = scene["grains"], scene["gas"]
    rho_s, rho_m, p0 = g["rho_s0"], g["density"], gas["p0"]
    phi = 1.0 - rho_s
    c = math.sqrt(p0 / (phi * rho_s * rho_m))
    # Carman-Kozeny with a = <r^3>/<r^2> over diameters uniform in d (1 +- polydispersity).
    r1 = 0.5 * g["diameter"] * (1 - g["polydispersity"])
    r2 = 0.5 * g["diameter"] * (1 + g["polydispersity"])
    a = 0.75 * (r2 ** 4 - r1 ** 4) / (r2 ** 3 - r1 ** 3)
    kappa = a * a * phi ** 3 / (45 * rho_s * rho_s)
    d0 = kappa * p0 / (phi * gas["viscosity"])
    return dict(c=c, d0=d0, p0=p0, p_i=gas["injection_pressure"], rho_s=rho_s,
                length=scene["cell"]["length"])


def erfcinv(y):
    """x with erfc(x) = y, 0 < y < 2 (bisection: erfc falls monotonically)."""
    lo, hi = -6.0, 6.0
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        if math.erfc(mid) > y:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def measure(run):
    """Per output in the window: t, the leading edge, the amplitude A, the foot's lead, the
    half-amplitude point and the undrained comparison; then the fitted speeds."""
    with open(os.path.join(run, "scene.toml"), "rb") as f:
        m = predictions(tomllib.load(f))
    fields = os.path.join(run, "fields")
    frames = []
    k = 0
    while os.path.exists(os.path.join(fields, f"fields_{k:05d}.json")):
        with open(os.path.join(fields, f"fields_{k:05d}.json")) as f:
            meta = json.load(f)
        p = row_means(os.path.join(fields, meta["files"][0]))
        rs = row_means(os.path.join(fields, meta["files"][1]))
        frames.append((meta["t"], meta["spacing"][1], p, rs))
        k += 1
    if len(frames) < 5:
        raise RuntimeError(f"{run}: only {len(frames)} field outputs")
    rs0 = frames[0][3]
    level = EDGE_FRACTION * m["p_i"]
    rows = []
    for t, dy, p, rs in frames:
        q = [x - m["p0"] for x in p]
        lead = crossing(q, level, dy)
        if not (INLET_FRACTION * m["length"] <= lead <= m["length"] - OUTLET_MARGIN):
            continue
        amp = max(q[j] for j in range(len(q)) if lead - B <= (j + 0.5) * dy <= lead)
        # The foot: level / A of the way up an erfc front of variance D0 t lies
        # erfcinv(2 level / A) sqrt(2 D0 t) ahead of the point that moves at c.
        foot = erfcinv(2 * level / amp) * math.sqrt(2 * m["d0"] * t)
        half = crossing(q, 0.5 * amp, dy)
        # Undrained: phi P / rho_s = phi0 P0 / rho_s0 row by row, over the band from B behind
        # the half-amplitude point to 2 mm behind it (the front itself is left out).
        pred = meas = 0.0
        for j in range(len(q)):
            if half - B <= (j + 0.5) * dy <= half - 2e-3:
                r0 = rs0[j]
                pred += 1.0 / (1.0 + (1.0 - r0) / r0 * m["p0"] / p[j]) - r0
                meas += rs[j] - r0
        rows.append(dict(t=t, lead=lead, amp=amp, foot=foot, pred=pred, meas=meas))
    if len(rows) < 8:
        raise RuntimeError(f"{run}: only {len(rows)} outputs with the front inside the window")
    ts = [r["t"] for r in rows]
    ys = [r["lead"] - r["foot"] for r in rows]
    v, se, maxres = line_fit(ts, ys)
    v_lead, se_lead, _ = line_fit(ts, [r["lead"] for r in rows])
    h = len(rows) // 2
    v1 = line_fit(ts[:h + 1], ys[:h + 1])[0]
    v2 = line_fit(ts[h:], ys[h:])[0]
    late = rows[h:]
    last = rows[-1]
    return dict(m, v=v, se=se, maxres=maxres, v_lead=v_lead, se_lead=se_lead, v1=v1, v2=v2,
                amp=sum(r["amp"] for r in rows) / len(rows),
                foot_end=last["foot"],
                undrained=sum(r["meas"] for r in late) / sum(r["pred"] for r in late),
                n=len(rows), t0=ts[0], t1=ts[-1], lead_end=last["lead"],
                diffusion_lengths=last["lead"] / math.sqrt(m["d0"] * last["t"]))


def leading_edge_at(run, t_want):
    """The leading edge (1% of P_I) at the output nearest t_want: (t, y)."""
    with open(os.path.join(run, "scene.toml"), "rb") as f:
        m = predictions(tomllib.load(f))
    fields = os.path.join(run, "fields")
    best = None
    k = 0
    while os.path.exists(os.path.join(fields, f"fields_{k:05d}.json")):
        with open(os.path.join(fields, f"fields_{k:05d}.json")) as f:
            meta = json.load(f)
        if best is None or abs(meta["t"] - t_want) < abs(best[0]["t"] - t_want):
            best = (meta, k)
        k += 1
    meta = best[0]
    q = [x - m["p0"] for x in row_means(os.path.join(fields, meta["files"][0]))]
    return meta["t"], crossing(q, EDGE_FRACTION * m["p_i"], meta["spacing"][1])


def run_case(binary, scene, out, name, sets, end, seed):
    args = [binary, "run", scene, "--out", os.path.join(out, name), "--threads", "1",
            "--set", f"run.end_time={end}", "--set", f"run.seed={seed}"]
    for s in sets:
        args += ["--set", s]
    env = dict(os.environ, OMP_NUM_THREADS="1")
    t = time.monotonic()
    r = subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    if r.returncode != 0:
        print(r.stdout[-3000:])
        raise RuntimeError(f"{name}: aerofrac run exited {r.returncode}")
    return time.monotonic() - t


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("aerofrac")
    ap.add_argument("source_dir")
    ap.add_argument("--keep", help="write the runs into this folder and keep them")
    ap.add_argument("--reuse", action="store_true",
                    help="with --keep: measure the runs already there, run only the missing")
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    scene = os.path.join(a.source_dir, "configs", "verify", "compaction_wave.toml")
    out = a.keep or tempfile.mkdtemp(prefix="compaction_wave_")
    os.makedirs(out, exist_ok=True)
    res = {}
    try:
        for name, sets, end in CASES:
            run = os.path.join(out, name)
            wall = 0.0
            if not (a.reuse and os.path.exists(os.path.join(run, "summary.json"))):
                wall = run_case(a.aerofrac, scene, out, name, sets, end, a.seed)
            res[name] = measure(run)
            res[name]["wall"] = wall
        name, sets, end = FROZEN
        run = os.path.join(out, name)
        frozen_wall = 0.0
        if not (a.reuse and os.path.exists(os.path.join(run, "summary.json"))):
            frozen_wall = run_case(a.aerofrac, scene, out, name, sets, end, a.seed)
        frozen = [leading_edge_at(run, t) for t in (1e-3, 2e-3)]
        wave = [leading_edge_at(os.path.join(out, "baseline"), t) for t in (1e-3, 2e-3)]
    finally:
        if not a.keep:
            shutil.rmtree(out, ignore_errors=True)

    failures = []

    def check(ok, what):
        print(("ok   " if ok else "FAIL ") + what)
        if not ok:
            failures.append(what)

    for name, r in res.items():
        print(f"{name}: P0 {r['p0']:.0f} Pa, P_I {r['p_i']:.0f} Pa, c = {r['c']:.2f} m/s; "
              f"leading edge {r['v_lead']:.2f} m/s (v/c {r['v_lead'] / r['c']:.3f}); less its "
              f"foot {r['v']:.2f} +- {r['se']:.2f} m/s (v/c {r['v'] / r['c']:.3f}, halves "
              f"{r['v1']:.2f} and {r['v2']:.2f}, largest residual {r['maxres'] * 1e3:.2f} mm; "
              f"{r['n']} outputs {r['t0'] * 1e3:.2f}-{r['t1'] * 1e3:.2f} ms); A {r['amp']:.0f} Pa "
              f"= {r['amp'] / r['p0']:.3f} P0; compaction / undrained {r['undrained']:.3f}; D0 "
              f"{r['d0']:.3g} m^2/s, at the end the leading edge {r['lead_end'] * 100:.2f} cm = "
              f"{r['diffusion_lengths']:.1f} sqrt(D0 t), its foot {r['foot_end'] * 1e3:.2f} mm; "
              f"run {r['wall']:.1f} s")
    for name in ("baseline", "density_x4", "p0_x4"):
        r = res[name]
        q = r["v"] / r["c"]
        check(abs(q - 1) <= TOL_C, f"{name}: v = {r['v']:.2f} m/s against c = {r['c']:.2f} m/s, "
              f"v / c = {q:.3f} (within {TOL_C:.0%})")
    base = res["baseline"]
    for name, want in (("density_x4", 0.5), ("p0_x4", 2.0)):
        q = res[name]["v"] / base["v"]
        check(abs(q / want - 1) <= TOL_RATIO,
              f"v({name}) / v(baseline) = {q:.3f} (within {TOL_RATIO:.0%} of {want})")
    q = res["half_PI"]["v_lead"] / base["v_lead"]
    check(abs(q - 1) <= TOL_PI, f"leading edge v(P_I = 1e5 Pa) / v(P_I = 2e5 Pa) = {q:.3f} "
          f"(within {TOL_PI:.0%} of 1)")
    for name, r in res.items():
        q = r["v2"] / r["v1"]
        check(abs(q - 1) <= TOL_HALVES, f"{name}: constant speed, second half / first half = "
              f"{q:.3f} (within {TOL_HALVES:.0%})")
        check(r["diffusion_lengths"] >= MIN_DIFFUSION_LENGTHS,
              f"{name}: leading edge {r['diffusion_lengths']:.1f} sqrt(D0 t) from the inlet "
              f"(at least {MIN_DIFFUSION_LENGTHS:.0f})")
        check(abs(r["undrained"] - 1) <= TOL_UNDRAINED,
              f"{name}: compaction / undrained prediction = {r['undrained']:.3f} "
              f"(within {TOL_UNDRAINED:.0%})")
    (t1, y1), (t2, y2) = frozen
    print(f"frozen grains (the gas diffusing alone): leading edge {y1 * 1e3:.2f} mm at "
          f"{t1 * 1e3:.2f} ms, {y2 * 1e3:.2f} mm at {t2 * 1e3:.2f} ms; moving grains "
          f"{wave[0][1] * 1e3:.2f} and {wave[1][1] * 1e3:.2f} mm; run {frozen_wall:.1f} s")
    q = y2 / y1 / math.sqrt(t2 / t1)
    check(abs(q - 1) <= TOL_SQRT_T, f"frozen grains: the gas's edge grows as sqrt(t), "
          f"(y(2 ms) / y(1 ms)) / sqrt(2) = {q:.3f} (within {TOL_SQRT_T:.0%})")
    q = wave[1][1] / y2
    check(q >= MIN_WAVE_OVER_DIFFUSION, f"at 2 ms the wave's leading edge is {q:.1f} times the "
          f"diffusing gas's (at least {MIN_WAVE_OVER_DIFFUSION:.0f})")
    total = sum(r["wall"] for r in res.values()) + frozen_wall
    print(f"{len(res) + 1} runs in {total:.1f} s")
    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
