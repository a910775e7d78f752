"""The paper's Example 2: the prism drifting in a 3 m/s current (examples/paper/
ex2_water_3ms.yaml), its mean position over time plotted with matplotlib.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/ex2_drift.py [OUT.png]
"""
import os
import sys

import tsgflow

HERE = os.path.dirname(os.path.abspath(__file__))
model = tsgflow.load(os.path.join(HERE, "..", "paper", "ex2_water_3ms.yaml"))
r = tsgflow.simulate(model, t_end=2.0, output_dt=0.01)
mean = r.positions.mean(axis=1)  # (T, 3): mean of all nodes
print("t = %.2f s: mean position %s m, %d steps" % (r.time[-1], mean[-1], r.summary["steps"]))
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib is not installed (Debian: python3-matplotlib): no figure drawn")
    sys.exit(0)
fig, ax = plt.subplots()
for k, name in enumerate("xyz"):
    ax.plot(r.time, mean[:, k], label="mean " + name)
ax.set_xlabel("t (s)")
ax.set_ylabel("position (m)")
ax.legend()
out = sys.argv[1] if len(sys.argv) > 1 else "ex2_drift.png"
fig.savefig(out, dpi=120)
print("wrote", out)
