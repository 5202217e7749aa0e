#!/usr/bin/env python3
"""The documentation's shell commands, run: README.md and docs/guide/*.md cannot drift from aerofrac.

Every fenced code block (``` , ```sh, ```bash, ```console, ```shell) of README.md and
docs/guide/*.md (not keys.md: generated from the binary and checked by cli.KeysDocMatchesBinary)
is read for the lines that invoke aerofrac (`build/release/src/app/aerofrac ...` as the docs write
it, or a bare `aerofrac ...`) or one of the project's `scripts/...`. Each such command runs as
written, in a scratch folder per document (so that `figures runs/x` finds the `runs/x` an earlier
block made), with tiny overrides appended so that it takes seconds: a 3 mm cell of coarse grains
at the cheapest time step, small frames and one thread. The simulated times the docs give are
kept, so that montage times, resumes and figure windows mean what the docs say. A command that
cannot run here is skipped by the short list SKIPPED below, each with its reason, all printed.

A command must exit 0, or with the status its own trailing comment gives (`# exits 2`). Exit 1
if any failed, naming the file, the line, the command and the end of what it printed.

Usage: doc_commands_test.py AEROFRAC REPO_ROOT   (/usr/bin/python3, the standard library only)
"""
import json
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib

# How the docs call the binary; the scratch folder puts the binary at the first path and on PATH.
DOC_BINARY = "build/release/src/app/aerofrac"
AEROFRAC_NAMES = (DOC_BINARY, "aerofrac")

# What a scene is shrunk to. Grains twice the default diameter in a 3 mm cell are 92 grains on a
# 4 x 4 gas grid, and 5 steps per contact is the least the key allows: 3 ms of simulated time
# then takes well under a second, so the docs' own end times can stay.
TINY_CELL = 0.003
TINY_SCENE = {
    "cell.width": TINY_CELL,
    "cell.length": TINY_CELL,
    "grains.diameter": 2.8e-4,
    "grains.steps_per_contact": 5,
    "render.long_side_px": 256,
}
CELL_KEYS = {"cell.width", "cell.length"}

# The tradeoff ladder is 19 settings a seed: two seeds (the least for its bias columns) of a short
# window without frames keep it to seconds.
TRADEOFF_SHRINK = {"--size": str(TINY_CELL), "--end-time": "2e-4", "--seeds": "2"}
BENCH_SHRINK = {
    "grains": {"--grains": "1000", "--steps": "20"},
    "gas": {"--cells": "16", "--repeats": "1"},
    "coupled": {"--steps": "5"},
}

# A shrunk command takes seconds; one that hangs, or escaped the shrinking, fails instead of
# holding up CI.
COMMAND_TIMEOUT_S = 60

# Commands the test does not run, matched against one command (one part of an `&&` chain).
SKIPPED = [
    (r"scripts/install-deps\b", "installs Debian packages: needs root or sudo and the network"),
    (r"cmake\b", "builds the project: the test is handed the built binary, and a build takes minutes"),
    (r"ctest\b", "runs the whole test suite, this test among them"),
    (r"snakemake\b.*--profile workflow/profiles/slurm", "submits to a Slurm cluster"),
    (r"snakemake\b", "Snakemake, not aerofrac: the workflow has its own test, workflow.snakemake_local_and_slurm"),
    (r"build/release/bench/micro/aerofrac_micro\b",
     "the Google Benchmark binary of the full build, not the aerofrac under test"),
]
SKIPPED_PROGRAMS = {"cmake", "ctest", "snakemake"}

SHELL_LANGUAGES = {"", "sh", "bash", "console", "shell"}
FENCE = re.compile(r"^\s*(`{3,}|~{3,})\s*([\w+-]*)")
EXPECTED_STATUS = re.compile(r"\bexits? (?:with )?(?:status |code )?(\d+)\b")
STDERR_TAIL_LINES = 15


class ShrinkError(Exception):
    pass


class DocSyntaxError(Exception):
    """Shell syntax in a documented command that the test cannot run as written."""


def shell_blocks(path):
    """The fenced shell blocks of a Markdown file: [(line number, line)] each, continuations joined."""
    blocks, block, fence = [], None, None
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            line = line.rstrip("\n")
            opening = FENCE.match(line)
            if fence is None:
                if opening:
                    fence = opening.group(1)
                    block = [] if opening.group(2).lower() in SHELL_LANGUAGES else None
                continue
            if line.strip().startswith(fence[0] * len(fence)) and not line.strip().strip(fence[0]):
                if block is not None:
                    blocks.append(block)
                fence, block = None, None
                continue
            if block is None:
                continue
            if block and block[-1][1].endswith("\\"):
                block[-1] = (block[-1][0], block[-1][1][:-1] + " " + line.strip())
            else:
                block.append((number, line))
    return blocks


def split_line(line):
    """A command line as (words of each `&&` part, its trailing comment); None if not a command."""
    text = line.strip()
    if text.startswith("$ "):
        text = text[2:]
    comment = ""
    found = re.search(r"(^|\s)#(.*)$", text)
    if found:
        comment, text = found.group(2).strip(), text[: found.start()]
    if not text.split() or not is_ours(text.split()[0]):
        return None
    lexer = shlex.shlex(text, posix=True, punctuation_chars=True)
    lexer.whitespace_split = True
    try:
        words = list(lexer)
    except ValueError as error:
        raise DocSyntaxError(f"cannot be split into words: {error}")
    parts, part = [], []
    for word in words:
        if word == "&&":
            parts.append(part)
            part = []
        elif word and all(c in lexer.punctuation_chars for c in word):
            # Run without a shell, a pipe or a redirection would reach aerofrac as an argument.
            raise DocSyntaxError(f"uses '{word}', which the test does not run; extend split_line")
        else:
            part.append(word)
    parts.append(part)
    return parts, comment


def is_ours(program):
    """Whether a block's line is a command the test has a rule for (other lines are file listings,
    LAMMPS input and the like)."""
    return (program in AEROFRAC_NAMES or program.startswith("scripts/") or program.startswith("build/")
            or program in SKIPPED_PROGRAMS)


def skip_reason(words):
    text = shlex.join(words)
    for pattern, reason in SKIPPED:
        if re.match(pattern, text):
            return reason
    return None


def with_flag(words, flag, value):
    """WORDS with FLAG's value replaced (aerofrac refuses a flag given twice), or FLAG appended."""
    words = list(words)
    for i, word in enumerate(words):
        if word == flag and i + 1 < len(words):
            words[i + 1] = value
            return words
        if word.startswith(flag + "="):
            words[i] = f"{flag}={value}"
            return words
    return words + [flag, value]


def scene_sets(keys):
    words = []
    for key in keys:
        words += ["--set", f"{key}={TINY_SCENE[key]}"]
    return words


def flat_keys(table, prefix=""):
    for key, value in table.items():
        if isinstance(value, dict):
            yield from flat_keys(value, f"{prefix}{key}.")
        else:
            yield prefix + key


def toml_value(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, list):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    raise ShrinkError(f"a sweep file value the test cannot write back: {value!r}")


def toml_key(key):
    return key if re.fullmatch(r"[A-Za-z0-9_-]+", key) else json.dumps(key)


def is_table_array(value):
    return isinstance(value, list) and value and all(isinstance(v, dict) for v in value)


def toml_text(table, path=()):
    """TABLE as TOML: sweep files hold only scalars, arrays, tables and arrays of tables."""
    lines = [f"{toml_key(k)} = {toml_value(v)}" for k, v in table.items()
             if not isinstance(v, dict) and not is_table_array(v)]
    for key, value in table.items():
        name = ".".join(toml_key(k) for k in path + (key,))
        if isinstance(value, dict):
            lines += ["", f"[{name}]"] + toml_text(value, path + (key,))
        elif is_table_array(value):
            for item in value:
                lines += ["", f"[[{name}]]"] + toml_text(item, path + (key,))
    return lines


def shrink_sweep_file(path):
    """Rewrites the scratch copy of a sweep file to tiny runs. `aerofrac sweep` has no --set, and a
    sweep file may set each key in one place only, so the cell and the tiny keys replace the
    file's own rather than being added beside them."""
    with open(path, "rb") as f:
        sweep = tomllib.load(f)
    varied = set(flat_keys(sweep.get("grid", {})))
    for point in sweep.get("points", []):
        varied |= set(flat_keys(point))
    clash = varied & set(TINY_SCENE)
    if clash:
        raise ShrinkError(f"{path} varies {', '.join(sorted(clash))} over its runs: the test cannot "
                          "shrink it to one tiny cell; teach shrink_sweep_file how")
    for key in ("cell", "width", "length"):
        sweep.pop(key, None)
    own_sets = [s for s in sweep.get("set", []) if s.split("=", 1)[0].strip() not in TINY_SCENE]
    sweep["cell"] = TINY_CELL
    sweep["set"] = own_sets + [f"{k}={v}" for k, v in TINY_SCENE.items() if k not in CELL_KEYS]
    text = "\n".join(toml_text(sweep)) + "\n"
    if tomllib.loads(text) != sweep:
        raise ShrinkError(f"{path}: the shrunk sweep file does not read back as written")
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)


class Scratch:
    """One document's working folder: what its commands read of the checkout, and the binary where
    the docs call it."""

    def __init__(self, repo, aerofrac):
        self.root = tempfile.mkdtemp(prefix="af-docs-")
        for folder in ("configs", "scripts"):
            shutil.copytree(os.path.join(repo, folder), os.path.join(self.root, folder), symlinks=True)
        bin_dir = os.path.join(self.root, os.path.dirname(DOC_BINARY))
        os.makedirs(bin_dir)
        os.symlink(aerofrac, os.path.join(self.root, DOC_BINARY))
        self.env = dict(os.environ, PATH=bin_dir + os.pathsep + os.environ.get("PATH", ""))
        # One core for everything the commands start (figures, exports, OpenMP defaults), as the
        # CI machine shares its two with other tests; and no shader cache written into $HOME.
        self.env["OMP_NUM_THREADS"] = "1"
        self.env.setdefault("MESA_SHADER_CACHE_DISABLE", "true")
        self.shrunk_sweeps = set()

    def shrunk(self, words):
        """The aerofrac command WORDS made tiny, as it will run."""
        if len(words) < 2:
            return words
        command = words[1]
        if command == "run":
            if "--resume" in words:  # a resume may change only run.end_time and the checkpoint keys
                return with_flag(words, "--threads", "1")
            return with_flag(words, "--threads", "1") + scene_sets(TINY_SCENE)
        if command == "sweep":
            sweep_files = [w for w in words[2:] if w.endswith(".toml")]
            for sweep_file in sweep_files[:1]:
                path = os.path.join(self.root, sweep_file)
                if path not in self.shrunk_sweeps and os.path.isfile(path):
                    shrink_sweep_file(path)
                    self.shrunk_sweeps.add(path)
            return with_flag(with_flag(words, "--jobs", "1"), "--threads", "1")
        if command == "tradeoff":
            if "--replot" in words:  # runs nothing
                return words
            for flag, value in TRADEOFF_SHRINK.items():
                words = with_flag(words, flag, value)
            return with_flag(words, "--threads", "1") + ["--set", "render.enabled=false"]
        if command == "bench" and len(words) > 2 and words[2] in BENCH_SHRINK:
            for flag, value in BENCH_SHRINK[words[2]].items():
                words = with_flag(words, flag, value)
            words = with_flag(words, "--threads", "1")
            if words[2] == "coupled":
                words += scene_sets(TINY_SCENE)
            return words
        return words

    def run(self, words):
        """(exit status, stdout, stderr, seconds) of WORDS in this folder."""
        start = time.monotonic()
        try:
            done = subprocess.run(words, cwd=self.root, env=self.env, stdin=subprocess.DEVNULL,
                                  capture_output=True, text=True, errors="replace",
                                  timeout=COMMAND_TIMEOUT_S)
            return done.returncode, done.stdout, done.stderr, time.monotonic() - start
        except subprocess.TimeoutExpired as expired:
            out = expired.stdout or b""
            err = expired.stderr or b""
            if isinstance(out, bytes):
                out, err = out.decode(errors="replace"), err.decode(errors="replace")
            return None, out, err + f"\n(killed after {COMMAND_TIMEOUT_S} s)", time.monotonic() - start
        except OSError as error:
            return None, "", str(error), time.monotonic() - start


def tail(text, lines=STDERR_TAIL_LINES):
    return "\n".join(text.rstrip().splitlines()[-lines:])


def documents(repo):
    guide = os.path.join(repo, "docs", "guide")
    pages = sorted(p for p in os.listdir(guide) if p.endswith(".md") and p != "keys.md")
    return [os.path.join(repo, "README.md")] + [os.path.join(guide, p) for p in pages]


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__.strip().splitlines()[-1])
    aerofrac, repo = os.path.realpath(sys.argv[1]), os.path.realpath(sys.argv[2])
    if not os.access(aerofrac, os.X_OK):
        sys.exit(f"doc_commands_test: not an executable: {aerofrac}")
    ran, skipped, failed, kept = 0, [], [], []
    start = time.monotonic()
    for document in documents(repo):
        name = os.path.relpath(document, repo)
        scratch = None
        document_failed = False
        for block in shell_blocks(document):
            for number, line in block:
                try:
                    command = split_line(line)
                except DocSyntaxError as error:
                    failed.append((f"{name}:{number}", line.strip(), str(error)))
                    print(f"FAIL {name}:{number}: {line.strip()}: {error}", flush=True)
                    continue
                if command is None:
                    continue
                parts, comment = command
                expected = EXPECTED_STATUS.search(comment)
                expected_status = int(expected.group(1)) if expected else 0
                for words in parts:
                    where = f"{name}:{number}"
                    doc_text = shlex.join(words)
                    reason = skip_reason(words)
                    if reason:
                        skipped.append((where, doc_text, reason))
                        print(f"SKIP {where}: {doc_text}\n       ({reason})", flush=True)
                        continue
                    if not (words[0] in AEROFRAC_NAMES or words[0].startswith("scripts/")):
                        failed.append((where, doc_text, "the test has no rule for this program: run "
                                       "it (extend the test) or add it to SKIPPED with a reason"))
                        print(f"FAIL {where}: {doc_text}: no rule", flush=True)
                        continue
                    scratch = scratch or Scratch(repo, aerofrac)
                    try:
                        run_words = scratch.shrunk(words)
                    except ShrinkError as error:
                        failed.append((where, doc_text, str(error)))
                        print(f"FAIL {where}: {doc_text}: {error}", flush=True)
                        document_failed = True
                        continue
                    status, out, err, seconds = scratch.run(run_words)
                    ran += 1
                    shown = shlex.join(run_words)
                    if status == expected_status:
                        print(f"ok   {where} ({seconds:.1f} s): {shown}", flush=True)
                        continue
                    document_failed = True
                    said = tail(err) or tail(out)
                    failed.append((where, doc_text, f"ran as: {shown}\nexit {status}, expected "
                                   f"{expected_status}; the end of its output:\n{said}"))
                    print(f"FAIL {where} ({seconds:.1f} s, exit {status}): {shown}", flush=True)
        if scratch:
            if document_failed:
                kept.append(scratch.root)
            else:
                shutil.rmtree(scratch.root, ignore_errors=True)
    if ran == 0:
        failed.append(("(all)", "", "no documented command found: has the docs' way of calling "
                       f"aerofrac changed from {DOC_BINARY}?"))

    print(f"\nran {ran}, skipped {len(skipped)}, failed {len(failed)} "
          f"in {time.monotonic() - start:.0f} s")
    if skipped:
        print("skipped:")
        for where, text, reason in skipped:
            print(f"  {where}: {text}\n      {reason}")
    if failed:
        print("failed:")
        for where, text, why in failed:
            print(f"  {where}: {text}")
            print("    " + why.replace("\n", "\n    "))
        for folder in kept:
            print(f"(the scratch folder is kept: {folder})")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
