# A whole external method in plain Python: keep the best candidate seen, propose noisy copies.
import json, random, sys

best, best_return, step = None, float("-inf"), 0.1
for line in sys.stdin:
    msg = json.loads(line)
    if msg["type"] == "init":
        best, rng = msg["initial"], random.Random(msg["seed"])  # the repeat's seed only
        step = msg["args"].get("step", step)
        reply = {"name": "minimal.py", "trajectories": False}
    elif msg["type"] == "ask":
        batch = [[k + rng.gauss(0, step) for k in best] for _ in range(msg["batch"])]
        reply = {"candidates": batch}
    elif msg["type"] == "tell":
        returns = [e["return"] if e["return"] is not None else float("-inf") for e in msg["episodes"]]
        i = max(range(len(returns)), key=returns.__getitem__)
        if returns[i] > best_return:
            best, best_return = batch[i], returns[i]
        reply = {}
    elif msg["type"] == "incumbent":
        reply = {"params": best}
    else:  # done: the run is over
        break
    print(json.dumps(reply), flush=True)
