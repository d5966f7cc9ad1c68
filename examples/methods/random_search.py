"""ARS V1 (Mania, Guy & Recht 2018, Algorithm 2, V1) as an external method for pgbench.

Each update draws N = batch/2 directions delta ~ N(0, I) and runs M + nu delta and M - nu delta;
then M += alpha / (N sigma_R) * sum_k (r+_k - r-_k) delta_k, sigma_R the standard deviation of
the 2N returns. args: nu (0.03), alpha (0.02), common_random_numbers (false: both episodes of a
direction share start and plant noise when true). Random numbers come only from the repeat's seed.
"""
import sys

try:
    import numpy as np
except ImportError:
    sys.exit(f"random_search.py needs numpy, which {sys.executable} lacks: install python3-numpy (Debian) "
             "and run it with /usr/bin/python3, or use a python3 that has numpy")
from pgbench_client import run


class RandomSearch:
    def __init__(self, init):
        args = init["args"]
        self.nu = float(args.get("nu", 0.03))
        self.alpha = float(args.get("alpha", 0.02))
        self.crn = bool(args.get("common_random_numbers", False))
        self.m = np.array(init["initial"], dtype=float)
        self.rng = np.random.default_rng(init["seed"])
        self.deltas = None

    def init(self, msg):
        if msg["budget"]["batch"] % 2:
            sys.exit("random_search.py runs directions in pairs: protocol.episodes_per_update must be even")
        return {"name": "random_search.py", "version": "1", "trajectories": False}

    def ask(self, msg):
        self.deltas = self.rng.standard_normal((msg["batch"] // 2, self.m.size))
        out = []
        for k, d in enumerate(self.deltas):
            slots = (k, k) if self.crn else (2 * k, 2 * k + 1)
            out.append({"params": self.m + self.nu * d, "slot": slots[0]})
            out.append({"params": self.m - self.nu * d, "slot": slots[1]})
        return out

    def tell(self, msg):
        r = np.array([e["return"] for e in msg["episodes"]], dtype=float)
        r_plus, r_minus = r[0::2], r[1::2]
        sigma_r = r.std()
        if sigma_r > 0:
            self.m += self.alpha / (len(self.deltas) * sigma_r) * (r_plus - r_minus) @ self.deltas

    def incumbent(self, msg):
        return self.m


if __name__ == "__main__":
    run(RandomSearch)
