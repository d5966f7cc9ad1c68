#!/usr/bin/env python3
"""The console examples of README.md and docs/*.md are tests (in the manner of trycmd/cram).

Every fenced block whose info string is `console` is a sequence of `$ COMMAND` lines, each
followed by the output the document shows. Each block runs in a fresh scratch folder (with the
repository's presets/, scripts/, examples/ and tests/golden/, and `pgbench` on PATH as the binary under
test), each command under bash with NO_COLOR=1 and no terminal; its output is its stdout, then
its stderr, and `$?` is the previous command's exit status. The output must equal the document's after masking what changes from run to run: log timestamps
[HH:MM:SS], durations in seconds ("0.3 s"), rates ("1.2e+08 [simulated] per second") and mktemp folders
(/tmp/tmp.XXXXXXXXXX). A line `...` in the document stands for any number of lines.

Directives, as HTML comments on the lines just before a block:
  <!-- docs-test: setup SHELL -->   run SHELL in the scratch folder first (repeatable)
  <!-- docs-test: skip REASON -->   do not run the block (say why)

usage: scripts/check-docs.py PGBENCH [--update]
  exit 0: every example holds; 1: some differ (a diff is printed); --update rewrites the
  documents' outputs with what pgbench prints now (lines `...` are kept out of the rewrite:
  the block is then shown in full).
"""
import glob
import os
import re
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MASKS = [
    (re.compile(r"\[\d\d:\d\d:\d\d\]"), "[HH:MM:SS]"),
    (re.compile(r"\b\d+(\.\d+)? s\b"), "N s"),
    (re.compile(r"[0-9.]+(e[+-]\d+)? (simulated )?per second"), "N per second"),
    (re.compile(r"/tmp/tmp\.[A-Za-z0-9]+"), "/tmp/tmp.XXXXXXXXXX"),  # mktemp -d
]


def mask(line):
    for rx, rep in MASKS:
        line = rx.sub(rep, line)
    return line.rstrip()


def matches(expected, actual):
    """expected lines (with '...' wildcards) against actual lines, both masked"""
    if not expected:
        return not actual
    if expected[0] == "...":
        return any(matches(expected[1:], actual[i:]) for i in range(len(actual) + 1))
    return bool(actual) and expected[0] == actual[0] and matches(expected[1:], actual[1:])


def blocks(text):
    """(start line, end line, directives, [(command, [expected lines])]) of each console block"""
    lines = text.split("\n")
    out = []
    i = 0
    while i < len(lines):
        if lines[i].strip() == "```console":
            directives = []
            k = i - 1
            while k >= 0 and lines[k].startswith("<!-- docs-test:"):
                directives.insert(0, lines[k][len("<!-- docs-test:"):].rstrip().removesuffix("-->").strip())
                k -= 1
            j = i + 1
            cmds = []
            while j < len(lines) and lines[j].strip() != "```":
                if lines[j].startswith("$ "):
                    cmds.append((lines[j][2:], []))
                elif cmds:
                    cmds[-1][1].append(lines[j])
                j += 1
            out.append((i, j, directives, cmds))
            i = j
        i += 1
    return out


def scratch(exe):
    d = tempfile.mkdtemp(prefix="pgbench-docs-")
    for sub in ("presets", "scripts", "examples", os.path.join("tests", "golden")):
        shutil.copytree(os.path.join(ROOT, sub), os.path.join(d, sub))
    os.makedirs(os.path.join(d, "bin"))
    os.makedirs(os.path.join(d, "build", "ci"))
    for link in (os.path.join(d, "bin", "pgbench"), os.path.join(d, "build", "ci", "pgbench")):
        os.symlink(exe, link)
    return d


def run(cmd, cwd, last_status):
    """the command's stdout lines, then its stderr lines (a fixed order: with a pipe, the two
    streams interleave differently from run to run), and its exit status; `$?` in the command is
    the previous command's status, as in one shell session"""
    env = dict(os.environ, NO_COLOR="1", PATH=os.path.join(cwd, "bin") + os.pathsep + os.environ["PATH"])
    env.pop("PGBENCH_WRAPPER", None)
    script = f"(exit {last_status}); {cmd}"
    p = subprocess.run(["bash", "-c", script], cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       text=True, timeout=600)
    lines = []
    for text in (p.stdout, p.stderr):
        text = text[:-1] if text.endswith("\n") else text
        if text:
            lines += text.split("\n")
    return lines, p.returncode


def main():
    if len(sys.argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    exe = os.path.abspath(sys.argv[1])
    update = "--update" in sys.argv[2:]
    docs = [os.path.join(ROOT, "README.md")] + sorted(glob.glob(os.path.join(ROOT, "docs", "*.md")))
    failures = checked = skipped = 0
    for path in docs:
        text = open(path, encoding="utf-8").read()
        lines = text.split("\n")
        rewritten = False
        # from the last block up, so that a rewrite keeps the earlier blocks' line numbers
        for start, end, directives, cmds in reversed(blocks(text)):
            rel = os.path.relpath(path, ROOT)
            if any(d.startswith("skip") for d in directives):
                skipped += 1
                continue
            d = scratch(exe)
            try:
                for directive in directives:
                    if directive.startswith("setup "):
                        subprocess.run(["bash", "-c", directive[len("setup "):]], cwd=d, check=True,
                                       env=dict(os.environ, PATH=os.path.join(d, "bin") + os.pathsep + os.environ["PATH"]))
                new_body = []
                status = 0
                for cmd, expected in cmds:
                    actual, status = run(cmd, d, status)
                    checked += 1
                    new_body += ["$ " + cmd] + actual
                    if not matches([mask(x) for x in expected], [mask(x) for x in actual]):
                        failures += 1
                        print(f"{rel}:{start + 1}: $ {cmd}\n  the document shows:")
                        for x in expected:
                            print("    " + x)
                        print("  pgbench prints:")
                        for x in actual:
                            print("    " + x)
                if update:
                    lines[start + 1:end] = new_body
                    rewritten = True
            finally:
                shutil.rmtree(d, ignore_errors=True)
        if update and rewritten:
            open(path, "w", encoding="utf-8").write("\n".join(lines))
    verdict = "updated" if update else ("FAILED" if failures else "ok")
    print(f"check-docs: {checked} commands in console blocks, {failures} differing, {skipped} blocks skipped: {verdict}")
    return 1 if failures and not update else 0


if __name__ == "__main__":
    sys.exit(main())
