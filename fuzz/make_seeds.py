#!/usr/bin/env python3
"""Write the builder seed corpus, fuzz/corpus/builder/ (programs for fuzz_builder.c).

Each op is one byte (value % 16 selects it, see LLVMFuzzerTestOneInput), then its
arguments; a double argument byte < 0x80 picks a value from rd_double()'s table
(0: 0.0, 2: 1.0, 3: -1.0, 4: 0.5, 21: NaN, 23: Inf, 25: 1000, 27: -9.81, ...); a node
byte b gives node number b % (nodes + 3) - 1.
"""
import os

NODE, BAR, STRING, CONS, LOAD, VEL, GRAV, GROUND, FLUID, OPTS, FIN, QUERY, PRISM, SIM, SAVE = (
    0, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15)
ADV, QRY, SETSTATE, CKPT, BADCKPT, INTR, STATS = range(7)

def node_ref(n, count):  # byte that selects 1-based node n when `count` nodes exist
    return n + 1

seeds = {
    # a pendulum: fixed node 1, gravity, fluid on, advanced and checkpointed
    "pendulum": [NODE, 0, 0, 0, NODE, 4, 0, 3, BAR, node_ref(1, 2), node_ref(2, 2), 0, 0,
                 CONS, 0, node_ref(1, 2), 0, 0, GRAV, 0, 0, 27, FLUID, 1, 0, FIN,
                 SIM, 0, 4, ADV, 128, QRY, CKPT, ADV, 255],
    # the prism with its base fixed, in water with a current, BDF and the sparse solver
    "prism-water": [PRISM, 2, 3, FLUID, 0x11, 0, 7, 0, 0, FIN, QUERY,
                    SIM, 1, 0x24, 3, 3, 5, ADV, 200, SETSTATE, 1, 3, 4, STATS, INTR, SAVE, 1],
    # class-k: two bars share node 2 (implicit pin), a pin, loads, an initial velocity
    "class-k": [NODE, 0, 0, 0, NODE, 2, 0, 0, NODE, 2, 2, 0, NODE, 2, 0, 0, NODE, 2, 2, 2,
                BAR, node_ref(1, 4), node_ref(2, 4), 0, 0, BAR, node_ref(2, 4), node_ref(3, 4), 0, 0,
                BAR, node_ref(4, 5), node_ref(5, 5), 0, 0,
                CONS, 1, node_ref(2, 4), node_ref(4, 4), 8, 7, CONS, 0, node_ref(1, 4), 0, 0,
                LOAD, node_ref(3, 4), 0, 3, 0, VEL, node_ref(3, 4), 0, 0, 7,
                STRING, node_ref(1, 4), node_ref(3, 4), 1, 25, FIN, SIM, 0, 2, ADV, 255, QRY],
    # a ground landing: gravity, soft ground below, no constraints (closed form)
    "ground": [NODE, 0, 0, 4, NODE, 2, 0, 2, BAR, 2, 3, 0, 0, GRAV, 0, 0, 27,
               GROUND, 0x0D, 3, 29, FIN,
               SIM, 0, 2, ADV, 255, STATS],
    # invalid items: NaN coordinate, a bar to a missing node, finalise fails, then more
    "invalid": [NODE, 21, 0, 0, NODE, 23, 0, 0, BAR, 0, 9, 1, 24, FIN, NODE, 2, 2, 2,
                STRING, 1, 1, 0x1F, 3, 22, 0xFB, 21, 21, FIN, SAVE, 0, QUERY],
    # regressions of fuzz findings (docs/reliability.md): B1, tsg_model_get_nodes() on a
    # model without nodes (memcpy from NULL)
    "regress-b1-get-nodes-empty": [QUERY],
    # S3, rest lengths read uninitialised: a controller installed, then accelerations
    # queried before it ever ran (seen by FUZZ_VALGRIND=1 fuzz/run.sh)
    "regress-s3-controller-uninit": [PRISM, 2, 3, FIN, SIM, 0, 1, 8, 0x00, 2, QRY],
}
# S1, max_steps does not bound tsg_sim_advance(): BDF after a state change ran for
# minutes
# B2/S4, a bar of infinite length between finite nodes (-DBL_MAX, 0, -1) and the origin:
# finalised, simulated "ok" to a non-finite state whose checkpoint does not restore
raw = {"regress-s1-max-steps": "2d00a80b0c0e0164030101065d0800000000000000c8000f",
       "regress-b2-infinite-bar": "003000030202030c0000",
       # B3, a string of stiffness 1e-300 and force density -DBL_MAX: rest length +Inf
       "regress-b3-infinite-rest-length": "2d0d3af3fa0d0d0d0d301b6c",
       # B4, a fluid with an infinite shear height: finalised, saved, refused by the loader
       "regress-b4-shear-height-inf": "0d0203092b0a00005b535bff09"}

out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus", "builder")
os.makedirs(out, exist_ok=True)
for name, ops in seeds.items():
    with open(os.path.join(out, name), "wb") as f:
        f.write(bytes(ops))
for name, hexbytes in raw.items():
    with open(os.path.join(out, name), "wb") as f:
        f.write(bytes.fromhex(hexbytes))
