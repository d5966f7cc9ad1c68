#!/usr/bin/env python3
"""Sets every experiment of a sweep file to its method's pick from `pgbench tune`'s picks.json.

    python3 scripts/apply-picks.py TUNE_DIR/picks.json SWEEP.json

An experiment named after a tuned method, or after it with "-noisy" (the noisy task), gets each
tuned key at the pick's value and the keys tied to it at their factor times that value; every
other setting of the sweep file stays. The file is rewritten only when it changes. The report's
tuning section then says "reported at the pick" (it checks every tuned key against the picks).
"""
import json
import sys


def number(v, integer):
    return int(v) if integer else float("%.12g" % v)


def main():
    picks_path, sweep_path = sys.argv[1:3]
    picks = json.load(open(picks_path))
    # version 2 had "format": "pgbench-tune/2"; version 3 the envelope, kind "tune-picks"
    if picks.get("format") != "pgbench-tune/2" and picks.get("kind") != "tune-picks":
        sys.exit(f"apply-picks: {picks_path} is not a picks file of pgbench tune")
    by_name = {m["name"]: m for m in picks["methods"]}
    text = open(sweep_path).read()
    sweep = json.loads(text)
    applied = set()
    for e in sweep["experiments"]:
        name = e["name"][:-len("-noisy")] if e["name"].endswith("-noisy") else e["name"]
        m = by_name.get(name)
        if m is None:
            continue
        s = e.setdefault("set", {})
        for k, v in zip(m["keys"], m["pick"]["values"]):
            s[k["key"]] = number(v, k["integer"])
            for tied, factor in k.get("tied", {}).items():
                s[tied] = number(factor * v, False)
        applied.add(name)
    missing = sorted(set(by_name) - applied)
    if missing:
        print(f"apply-picks: {sweep_path} has no experiment of {', '.join(missing)}", file=sys.stderr)
    out = json.dumps(sweep, indent=2, ensure_ascii=False) + "\n"
    if out != text:
        open(sweep_path, "w").write(out)
        print(f"apply-picks: {sweep_path}: {len(applied)} methods set to their picks", file=sys.stderr)


if __name__ == "__main__":
    main()
