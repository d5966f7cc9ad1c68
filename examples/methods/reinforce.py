"""The paper's likelihood-ratio gradient from trajectories, as an external method for pgbench.

Each update runs batch episodes of the Gaussian policy u = K x + sigma eps (pgbench draws eps),
and estimates the gradient as the paper's 'vanilla' policy gradient (Riedmiller, Peters &
Schaal 2007, Section II-B): g_h = < sum_t (sum_{k<=t} d/dK_h log pi(u_k|x_k)) (r_t - b_h^t) >,
with the time-dependent optimal baseline b_h^t = <(sum_{k<=t} d_h)^2 r_t> / <(sum_{k<=t} d_h)^2>;
then K += lr g. args: sigma (1.0), lr (0.02).
"""
import sys

try:
    import numpy as np
except ImportError:
    sys.exit(f"reinforce.py needs numpy, which {sys.executable} lacks: install python3-numpy (Debian) "
             "and run it with /usr/bin/python3, or use a python3 that has numpy")
from pgbench_client import run


class Reinforce:
    def __init__(self, init):
        self.sigma = float(init["args"].get("sigma", 1.0))
        self.lr = float(init["args"].get("lr", 0.02))
        self.n = init["policy"]["state_dim"]
        self.k = np.array(init["initial"], dtype=float).reshape(init["policy"]["action_dim"], self.n)

    def init(self, msg):
        return {"name": "reinforce.py", "version": "1", "trajectories": True}

    def ask(self, msg):
        return [{"params": self.k.ravel(), "sigma": self.sigma}] * msg["batch"]

    def tell(self, msg):
        steps = max(e["length"] for e in msg["episodes"])
        # per episode and step: the cumulated score sum_{k<=t} d log pi / dK, and the reward r_t
        scores = np.zeros((len(msg["episodes"]), steps, self.k.size))
        rewards = np.zeros((len(msg["episodes"]), steps))
        for i, e in enumerate(msg["episodes"]):
            x = np.array(e["states"][:-1])
            eps = np.array(e["noise"])  # u_t - K x_t
            d = (eps[:, :, None] * x[:, None, :]).reshape(len(x), -1) / self.sigma**2
            scores[i, :len(x)] = np.cumsum(d, axis=0)
            rewards[i, :len(x)] = e["rewards"]
        sq = scores**2
        den = sq.mean(axis=0)
        base = np.divide((sq * rewards[:, :, None]).mean(axis=0), den, out=np.zeros_like(den), where=den > 0)
        g = (scores * (rewards[:, :, None] - base[None])).sum(axis=1).mean(axis=0)
        self.k += self.lr * g.reshape(self.k.shape)

    def incumbent(self, msg):
        return self.k.ravel()


if __name__ == "__main__":
    run(Reinforce)
