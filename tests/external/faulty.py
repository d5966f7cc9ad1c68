"""A client of pgbench's external-method protocol that misbehaves on purpose, for the fault tests
(tests/test_external.cpp). Repeat 0 always behaves: it proposes the initial gains, unchanged.
The repeat given by --repeat (default 1) breaks the protocol at its first ask, in one of the
ways named by MODE; modes 'flood' and 'slow' are faults that must still work.

  garbage  a line that is not JSON          half     half a line, then exit
  nan      NaN in a candidate's gains       dim      one gain too few
  missing  a reply without 'candidates'     exit     exit with status 3
  kill     kill -9 itself                   hang     never answer (a grandchild sleeps too)
  ack      a reply to tell that is not {}   linger   no exit after done
  flood    4 MiB on stderr, then answer     slow     answer each request after 0.3 s
  ok       behave
"""
import json
import os
import subprocess
import sys
import time

mode = os.environ.get("FAULTY_MODE") or sys.argv[1]  # the environment overrides (resume tests)
bad_repeat = int(sys.argv[3]) if len(sys.argv) > 3 and sys.argv[2] == "--repeat" else 1
marker = os.environ.get("PGBENCH_TEST_MARKER", "pgbench-faulty-grandchild")
out = sys.stdout
gains = None
bad = False


def reply(obj):
    out.write(json.dumps(obj) + "\n")
    out.flush()


for line in sys.stdin:
    msg = json.loads(line)
    if msg["type"] == "init":
        gains = msg["initial"]
        bad = msg["repeat"] == bad_repeat and mode != "ok"
        if bad and mode == "hang":  # a grandchild in the same process group, to be killed too
            subprocess.Popen(["sh", "-c", "sleep 1000; echo " + marker])
        reply({"name": "faulty.py", "trajectories": False})
        continue
    if bad and mode == "slow":
        time.sleep(0.3)
    if msg["type"] == "ask":
        candidates = [gains] * msg["batch"]
        if bad:
            if mode == "garbage":
                out.write("hello, pgbench\n")
                out.flush()
                continue
            if mode == "half":
                out.write('{"candidates": [[1, 2')
                out.flush()
                sys.exit(0)
            if mode == "nan":
                out.write(json.dumps({"candidates": [[float("nan")] * len(gains)] * msg["batch"]}) + "\n")
                out.flush()
                continue
            if mode == "dim":
                candidates = [gains[:-1]] * msg["batch"]
            if mode == "missing":
                reply({"proposals": candidates})
                continue
            if mode == "exit":
                sys.exit(3)
            if mode == "kill":
                os.kill(os.getpid(), 9)
            if mode == "hang":
                time.sleep(1000)
            if mode == "flood":
                for _ in range(4096):
                    sys.stderr.write("x" * 1023 + "\n")
                sys.stderr.flush()
        reply({"candidates": candidates})
    elif msg["type"] == "tell":
        reply({"ok": True} if bad and mode == "ack" else {})
    elif msg["type"] == "incumbent":
        reply({"params": gains})
    elif msg["type"] == "done":
        if bad and mode == "linger":
            time.sleep(1000)
        sys.exit(0)
