# Ex. 3 landing from 1 m, no fluid
format: tsgflow/1
name: "ex3_landing_vacuum"
# 6 nodes, 3 bars, 9 strings
nodes:
  - [0.25, 0, 1]
  - [-0.12499999999999994, 0.21650635094610968, 1]
  - [-0.1250000000000001, -0.2165063509461096, 1]
  - [-0.21650635094610968, 0.12499999999999999, 1.5]
  - [0, -0.25, 1.5]
  - [0.21650635094610976, 0.12499999999999982, 1.5]
bars:
  - {nodes: [1, 4], mass: 0.5, diameter: 0.04}
  - {nodes: [2, 5], mass: 0.5, diameter: 0.04}
  - {nodes: [3, 6], mass: 0.5, diameter: 0.04}
strings:
  - {nodes: [1, 2], stiffness: 2000, damping: 0.1, force_density: 8.660254037844386}
  - {nodes: [2, 3], stiffness: 2000, damping: 0.1, force_density: 8.660254037844386}
  - {nodes: [3, 1], stiffness: 2000, damping: 0.1, force_density: 8.660254037844386}
  - {nodes: [4, 5], stiffness: 2000, damping: 0.1, force_density: 8.660254037844386}
  - {nodes: [5, 6], stiffness: 2000, damping: 0.1, force_density: 8.660254037844386}
  - {nodes: [6, 4], stiffness: 2000, damping: 0.1, force_density: 8.660254037844386}
  - {nodes: [1, 6], stiffness: 2000, damping: 0.1, force_density: 15}
  - {nodes: [2, 4], stiffness: 2000, damping: 0.1, force_density: 15}
  - {nodes: [3, 5], stiffness: 2000, damping: 0.1, force_density: 15}
gravity: [0, 0, -9.81]
ground: {height: 0, stiffness: 3000, damping: 3, clamp: true}
simulation: {t_end: 5, output_dt: 0.01, method: dp45, rtol: 1.0e-08, atol: 1.0e-10}
