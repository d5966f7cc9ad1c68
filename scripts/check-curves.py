#!/usr/bin/env python3
"""Checks that a sweep folder's curves.csv.gz holds exactly the test costs of its result files,
read with nothing but Python's standard library: gzip, csv and float(), the parser that
pandas.read_csv(..., float_precision="round_trip") uses too. Exit 0 when every row matches one
test point of a result file and every test point has its row; 1 with the first differences.
    scripts/check-curves.py DIR [DIR ...]
"""
import csv
import gzip
import json
import math
import os
import sys


def cost_of(value):
    """A result file's cost: a number, or null / "nan" / "inf" for a non-finite one."""
    return float("nan") if value is None else float(value)


def same(a, b):
    return a == b or (math.isnan(a) and math.isnan(b))


def check(folder):
    with open(os.path.join(folder, "index.json")) as f:
        index = json.load(f)
    want = {}
    for e in index["experiments"]:
        with open(os.path.join(folder, e["file"])) as f:
            result = json.load(f)
        for run in result["runs"]:
            for episode, cost in zip(run["curve"]["episode"], run["curve"]["cost"]):
                want[(e["name"], run["repeat"], episode)] = (cost_of(cost), run["seed"], run["status"])
    problems, rows = [], 0
    with gzip.open(os.path.join(folder, "curves.csv.gz"), "rt", newline="") as f:
        for row in csv.DictReader(f):
            rows += 1
            key = (row["experiment"], int(row["repeat"]), int(row["episode"]))
            if key not in want:
                problems.append(f"row {rows}: {key} is no test point of a result file (or a second row of one)")
                continue
            cost, seed, status = want.pop(key)
            if not same(float(row["cost"]), cost):
                problems.append(f"row {rows}: {key}: cost {row['cost']}, the result file has {cost!r}")
            if int(row["seed"]) != seed:
                problems.append(f"row {rows}: {key}: seed {row['seed']}, the result file has {seed}")
            if row["status"] != ("diverged" if status == "diverged" else "ok"):
                problems.append(f"row {rows}: {key}: status {row['status']}, the result file has {status}")
    problems += [f"no row for {key}" for key in list(want)[:10]]
    if problems:
        print(f"check-curves: {folder}: {len(problems)} differences:", *problems[:10], sep="\n  ", file=sys.stderr)
        return False
    print(f"check-curves: {folder}: the {rows} rows of curves.csv.gz are the result files' test costs")
    return True


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    sys.exit(0 if all([check(d) for d in sys.argv[1:]]) else 1)
