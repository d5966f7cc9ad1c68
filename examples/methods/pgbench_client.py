"""The framing of pgbench's external-method protocol (docs/external-methods.md), optional.

A method is a class with four methods; run(Method) answers pgbench's requests with them:

    init(msg)       -> {"name": ..., "trajectories": bool} (msg: the init request)
    ask(msg)        -> a list of msg["batch"] candidates: gain lists or arrays, or
                       {"params": gains, "sigma": s, "slot": k} dicts
    tell(msg)       -> None (msg["episodes"]: each episode's return, length, failed, ...)
    incumbent(msg)  -> the gains pgbench should test now

print() inside a method goes to stderr (pgbench's log), never into the protocol.
"""
import json
import sys

PROTOCOL = 1


def _plain(x):
    return x.tolist() if hasattr(x, "tolist") else x  # numpy arrays and scalars


def _reply(out, obj, flush=True):
    out.write(json.dumps(obj, default=_plain, allow_nan=False) + "\n")
    if flush:  # pgbench sends the next request without waiting for tell's reply: it may wait
        out.flush()


def run(method_class):
    out, sys.stdout = sys.stdout, sys.stderr
    method = None
    for line in sys.stdin:
        msg = json.loads(line)
        kind = msg["type"]
        if kind == "init":
            if msg["protocol"] != PROTOCOL:
                sys.exit(f"pgbench_client: protocol {msg['protocol']}, this helper speaks {PROTOCOL}")
            method = method_class(msg)
            _reply(out, method.init(msg))
        elif kind == "ask":
            candidates = [_plain(c) for c in method.ask(msg)]
            _reply(out, {"candidates": candidates})
        elif kind == "tell":
            method.tell(msg)
            _reply(out, {}, flush=False)
        elif kind == "incumbent":
            _reply(out, {"params": _plain(method.incumbent(msg))})
        elif kind == "done":
            return
        else:
            sys.exit(f"pgbench_client: unknown request {kind!r}")
