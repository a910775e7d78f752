"""A sweep over the current speed in Python: the drift of the prism after 1 s in
currents of 0 to 3 m/s (the same study as `tsgflow sweep`, docs/sweeps.md).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/current_sweep.py
"""
import os

import tsgflow

HERE = os.path.dirname(os.path.abspath(__file__))
base = os.path.join(HERE, "..", "paper", "ex2_water_still.yaml")
print("speed_m_s  mean_x_m  steps")
for u in (0.0, 0.5, 1.0, 2.0, 3.0):
    m = tsgflow.load(base, overrides=["fluid.velocity=[%r, 0, 0]" % u])
    r = tsgflow.simulate(m, t_end=1.0, output_dt=0.1)
    print("%9.2f  %8.4f  %5d" % (u, r.positions[-1, :, 0].mean(), r.summary["steps"]))
