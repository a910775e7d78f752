"""A prism swimming with a gait written in Python: the three vertical strings are
shortened in turn (a travelling wave), the controller runs inside the integration.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/prism_gait.py
"""
import math
import os

import tsgflow

HERE = os.path.dirname(os.path.abspath(__file__))
m = tsgflow.load(os.path.join(HERE, "..", "basic", "prism.yaml"))
m.set("constraints", [])  # free it: no fixed nodes
l0 = m.rest_lengths
f, depth = 1.0, 0.004  # Hz; at most 0.8 % shorter, so the strings stay taut


def gait(t, positions, velocities):
    r = l0.copy()
    for i in range(3):  # strings 7, 8, 9: phase-shifted by a third of a period
        phase = 2.0 * math.pi * (f * t - i / 3.0)
        r[6 + i] = l0[6 + i] * (1.0 - depth * (1.0 - math.cos(phase)))
    return r


r = tsgflow.simulate(m, t_end=3.0, output_dt=0.05, controller=gait)
free = tsgflow.simulate(m, t_end=3.0, output_dt=0.05)
moved = r.positions[-1].mean(axis=0) - r.positions[0].mean(axis=0)
print("with the gait: mean displacement %s m after %g s" % (moved, r.time[-1]))
print("without: %s m" % (free.positions[-1].mean(axis=0) - free.positions[0].mean(axis=0)))
