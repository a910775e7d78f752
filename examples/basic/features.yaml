# Not a physical study: one model that uses every key of the format, to show the syntax
# and to keep the loader honest (tests/io/test_load.c loads it and its JSON twin).
format: tsgflow/1
name: every key
description: |
  Three bars; bar 1 and bar 2 meet at a pin between nodes 2 and 3 (coincident), node 1
  is fixed, node 5 may only move along z. Sheared current, buoyancy, soft ground.

nodes:
  - [0, 0, 0]          # 1
  - [1, 0, 0]          # 2
  - [1, 0, 0]          # 3, at node 2: pinned to it below
  - [1, 1, 0]          # 4
  - [0, 1, 0.5]        # 5
  - [0.5, 0.5, 1]      # 6

bars:
  - {nodes: [1, 2], mass: 1, diameter: 0.02}
  - {nodes: [3, 4], mass: 1, diameter: 0.02}
  - {nodes: [5, 6], mass: 0.8, diameter: 0.03}

strings:
  - {nodes: [1, 4], stiffness: 300, rest_length: 1.2}
  - {nodes: [2, 5], stiffness: 300, damping: 0.5, prestrain: 0.01, strain_limit: 0.5}
  - {nodes: [4, 6], stiffness: 500, force_density: 10}
  - {nodes: [1, 6], stiffness: 100}                       # prestrain 0: l0 = initial length

constraints:
  - {fix: 1}
  - {pin: [2, 3], friction: 0.001}
  - {fix: 5, axes: [x, y], at: [0, 1, 0.5], friction: 0.1}

loads:
  - {node: 6, force: [0, 0, -1]}

initial_velocities:    # one per node; bar 3 turns about node 5 without stretching
  - [0, 0, 0]
  - [0, 0, 0]
  - [0, 0, 0]
  - [0, 0, 0]
  - [0, 0, 0]
  - [0.1, 0.1, 0]

gravity: [0, 0, -9.81]

ground: {height: -1, stiffness: 5000, damping: 5, clamp: false}

fluid:
  density: 1025
  viscosity: 1.07e-3
  velocity: [0.5, 0, 0]
  coefficients: {tangential: 1, pressure: 1.1, added_mass: 1, coupling: 2}
  buoyancy: true
  flow: shear
  shear: {z0: -1, height: 2}

simulation:
  t_end: 1
  output_dt: 0.02
  method: verner65
  rtol: 1.0e-7
  atol: 1.0e-9
  solver: sparse
  project: true
  max_steps: 1000000
  min_step: 1.0e-12
  max_drift: 1.0e-4
