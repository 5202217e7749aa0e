#!/usr/bin/python3
"""scripts/convergence_study's numerics on series with known answers: the observed order and
the extrapolated value of Y(h) = Y* + C h^p through three meshes, no order where the changes do
not shrink or change sign, and the tip speed of a straight Y_t(t) after a slow start.

Usage: convergence_study_test.py SCRIPT (exit 0 when every check holds)."""
import importlib.machinery
import importlib.util
import sys

loader = importlib.machinery.SourceFileLoader("convergence_study", sys.argv[1])
spec = importlib.util.spec_from_loader("convergence_study", loader)
cs = importlib.util.module_from_spec(spec)
loader.exec_module(cs)
fails = []


def check(cond, what):
    if not cond:
        fails.append(what)


def levels(hs, ys):
    return [{"dx_m": h, "y": (y, 0.0)} for h, y in zip(hs, ys)]


W = 4.2e-4
hs = [W / 2, W / 3, W / 4]
for p_true in (1.0, 1.4, 2.0):
    o = cs.observed_order(levels(hs, [5.0 + 2e3 * h ** p_true for h in hs]), "y")
    check(o["order"] is not None and abs(o["order"] - p_true) < 1e-6,
          f"order {p_true}: got {o['order']}")
    check(o["extrapolated"] is not None and abs(o["extrapolated"] - 5.0) < 1e-6,
          f"order {p_true}: extrapolated {o['extrapolated']}")
# Changes that grow as the mesh is refined (no asymptotic range), or change sign: no order.
check(cs.observed_order(levels(hs, [6.44, 6.28, 6.09]), "y")["order"] is None, "growing changes")
check(cs.observed_order(levels(hs, [6.44, 6.28, 6.35]), "y")["order"] is None, "sign change")
# The tip speed: Y_t = 3 m/s (t - 1e-4) after a start at rest; the outputs below a fifth of the
# final Y_t (the start) are left out, so the slope is exactly 3.
t = [k * 1e-4 for k in range(16)]
y = [max(0.0, 3.0 * (x - 1e-4)) for x in t]
check(abs(cs.tip_speed(t, y) - 3.0) < 1e-9, f"tip speed {cs.tip_speed(t, y)}")
# A window: Y_t grows at 3 m/s to 1 ms and stops (the arrest); over [2e-4, 1e-3] the slope is 3,
# over the whole run less.
t = [k * 1e-4 for k in range(21)]
y = [3.0 * (min(x, 1e-3) - 1e-4) if x > 1e-4 else 0.0 for x in t]
check(abs(cs.tip_speed(t, y, (2e-4, 1e-3)) - 3.0) < 1e-9, f"windowed {cs.tip_speed(t, y, (2e-4, 1e-3))}")
check(cs.tip_speed(t, y) < 2.5, f"whole run {cs.tip_speed(t, y)}")
if fails:
    print("FAIL: " + "; ".join(fails))
    sys.exit(1)
print("convergence_study: order, extrapolation and tip speed as expected")
