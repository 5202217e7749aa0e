#!/usr/bin/python3
"""scripts/merge_metrics on small tables: the missing columns come from the rerun and read nan
after its last row, the kept rows keep their own text (t with 9 digits), and a rerun that is not
the same run (one value differs) is refused with the file and line, leaving the kept table as it
was. Usage: merge_metrics_test.py SCRIPT"""
import os
import subprocess
import sys
import tempfile

script = sys.argv[1]
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)


def write(d, text):
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "metrics.csv"), "w") as f:
        f.write(text)


KEPT = ("t,step,tip_y,rebuilds,wall_s\n"
        "0,0,0,1,0.5\n"
        "9.99701073e-05,1830,0.0003,41,2.0\n"
        "0.000200034883,3660,0.0007,80,4.0\n")
RERUN = ("t,step,tip_y,gap_depth,branch_points,rebuilds,wall_s\n"
         "0,0,0,0,0,1,0.7\n"
         "9.997010726679677e-05,1830,0.0003,0.0001,2,41,2.5\n")

with tempfile.TemporaryDirectory() as tmp:
    kept, rerun = os.path.join(tmp, "kept"), os.path.join(tmp, "rerun")
    write(kept, KEPT)
    write(rerun, RERUN)
    r = subprocess.run([script, kept, rerun], capture_output=True, text=True)
    check(r.returncode == 0, f"exit {r.returncode}: {r.stderr}")
    got = open(os.path.join(kept, "metrics.csv")).read()
    want = ("t,step,tip_y,gap_depth,branch_points,rebuilds,wall_s\n"
            "0,0,0,0,0,1,0.5\n"
            "9.99701073e-05,1830,0.0003,0.0001,2,41,2.0\n"
            "0.000200034883,3660,0.0007,nan,nan,80,4.0\n")
    check(got == want, f"merged table:\n{got}")
    # Run again: nothing to add, nothing changed.
    r = subprocess.run([script, kept, rerun], capture_output=True, text=True)
    check(r.returncode == 0 and open(os.path.join(kept, "metrics.csv")).read() == want,
          "a second merge changed the table")
    # Another run (its tip differs on row 3): refused, the kept table untouched.
    other = os.path.join(tmp, "other")
    write(other, RERUN.replace(",0.0003,0.0001", ",0.00031,0.0001"))
    write(kept, KEPT)
    r = subprocess.run([script, kept, other], capture_output=True, text=True)
    check(r.returncode == 1 and "metrics.csv:3: tip_y" in r.stderr, f"other run: {r.stderr}")
    check(open(os.path.join(kept, "metrics.csv")).read() == KEPT, "a refused merge wrote")

if failures:
    print("FAILED:\n  " + "\n  ".join(failures))
    sys.exit(1)
print("merge_metrics: all checks passed")
