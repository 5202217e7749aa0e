#!/usr/bin/env python3
"""A run that talks (issue Q 5), driven on a pseudo-terminal as a user's shell runs it.

On a terminal, `aerofrac run` draws its progress line on stderr and prints a thermo row per
output on stdout (output, t, step, Y_t, p_max, KE, grain-steps/s, ETA, under a column header),
the progress line cleared before each row; RUN/log.txt holds the same header and rows for every
run, terminal or not, and a resume appends to it. --progress=line leaves the rows out of the
console, --quiet prints nothing on stdout, and log.txt is written all the same.

Usage: console_test.py AEROFRAC   (the standard library only: pty, os, re)
"""
import os, pty, re, shutil, sys, tempfile

aerofrac = os.path.realpath(sys.argv[1])
tiny = ["--set", "cell.width=0.003", "--set", "cell.length=0.003", "--set", "render.enabled=false",
        "--set", "run.output_interval=1e-4", "--threads", "1"]
fails = 0


def no(msg):
    global fails
    fails += 1
    print("FAIL", msg)


def on_pty(args):
    """Runs aerofrac ARGS with stdout and stderr on one pseudo-terminal; (exit code, output)."""
    pid, fd = pty.fork()
    if pid == 0:
        os.execv(aerofrac, ["aerofrac"] + args)
    out = b""
    while True:
        try:
            chunk = os.read(fd, 65536)
        except OSError:  # the child closed the terminal
            break
        if not chunk:
            break
        out += chunk
    _, status = os.waitpid(pid, 0)
    return os.waitstatus_to_exitcode(status), out.decode("utf-8", "replace")


ROW = re.compile(r"^ *(\d+) +([0-9.e+-]+) +(\d+) +([0-9.e+-]+) +([0-9.e+-]+) +([0-9.e+-]+) +(\S+) +(\S+)$")


def rows(text):
    return [l for l in text.replace("\r\n", "\n").split("\n") if ROW.match(l.split("\r")[-1].replace("\x1b[K", ""))]


tmp = tempfile.mkdtemp()
try:
    run = os.path.join(tmp, "run")
    code, out = on_pty(["run"] + tiny + ["--set", "run.end_time=3e-3", "--out", run])
    if code != 0:
        no(f"run on a terminal: exit {code}: {out[-2000:]}")
    if "\r  t = " not in out:
        no("no progress line on the terminal")
    if "output         t (s)      step     Y_t (m)   p_max (Pa)     KE (J) grain-steps/s  ETA (s)" not in out:
        no("no thermo header on the terminal")
    shown = [ROW.match(r.split("\r")[-1].replace("\x1b[K", "")).group(1) for r in rows(out)]
    if shown != [str(k) for k in range(31)]:
        no(f"the terminal shows output rows {shown}, want 0..30")
    log = open(os.path.join(run, "log.txt")).read()
    logged = [ROW.match(r).group(1) for r in rows(log)]
    if logged != shown:
        no(f"log.txt holds rows {logged}, the terminal {shown}")
    if "\r" in log or "\x1b" in log:
        no("log.txt holds terminal control characters")
    # The row's t and step are the metrics table's (one source for the numbers).
    metrics = open(os.path.join(run, "metrics.csv")).read().split("\n")[1:]
    m = ROW.match(rows(log)[-1])
    t_row, step_row = float(m.group(2)), int(m.group(3))
    last = metrics[-2].split(",")
    if abs(float(last[0]) - t_row) > 1e-6 * t_row or int(last[1]) != step_row:
        no(f"the last row (t {t_row}, step {step_row}) is not the metrics table's {last[:2]}")
    # A resume appends its rows to the same log.
    code, out2 = on_pty(["run", "--resume", run, "--set", "run.end_time=4e-3"])
    log2 = open(os.path.join(run, "log.txt")).read()
    if code != 0 or not log2.startswith(log) or "resuming" not in log2[len(log):]:
        no(f"a resume did not append to log.txt (exit {code})")
    if [ROW.match(r).group(1) for r in rows(log2[len(log):])] != [str(k) for k in range(31, 41)]:
        no("the resume's rows in log.txt are not outputs 31..40")
    # --progress=line: the progress line and no rows on the terminal; --quiet: nothing on stdout.
    code, out = on_pty(["run"] + tiny + ["--set", "run.end_time=3e-4", "--progress=line",
                                         "--out", os.path.join(tmp, "line")])
    if code != 0 or rows(out) or "\r  t = " not in out and "steps to t" not in out:
        no(f"--progress=line: exit {code}, rows shown: {rows(out)[:3]}")
    code, out = on_pty(["run"] + tiny + ["--set", "run.end_time=3e-4", "--quiet",
                                         "--out", os.path.join(tmp, "quiet")])
    if code != 0 or out.strip():
        no(f"--quiet printed: {out[:500]!r} (exit {code})")
    if len(rows(open(os.path.join(tmp, "quiet", "log.txt")).read())) != 4:
        no("--quiet: log.txt does not hold the 4 output rows")
finally:
    shutil.rmtree(tmp)
print(f"console: {fails} failed")
sys.exit(1 if fails else 0)
