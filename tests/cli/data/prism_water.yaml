# Ex. 1 free oscillation in still water
format: tsgflow/1
name: "ex1_free_water"
# 6 nodes, 3 bars, 9 strings
nodes:
  - [0.25, 0, 0]
  - [-0.12499999999999994, 0.21650635094610968, 0]
  - [-0.1250000000000001, -0.2165063509461096, 0]
  - [-0.21650635094610968, 0.12499999999999999, 0.5]
  - [0, -0.25, 0.5]
  - [0.21650635094610976, 0.12499999999999982, 0.5]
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
  - {nodes: [1, 6], stiffness: 2000, damping: 0.1, force_density: 8.660254037844386}
  - {nodes: [2, 4], stiffness: 2000, damping: 0.1, force_density: 8.660254037844386}
  - {nodes: [3, 5], stiffness: 2000, damping: 0.1, force_density: 8.660254037844386}
constraints:
  - {fix: 1}
  - {fix: 2}
  - {fix: 3}
gravity: [0, 0, 0]
fluid: {density: 1000, viscosity: 0.001, velocity: [0, 0, 0], coefficients: {tangential: 1, pressure: 1, added_mass: 1, coupling: 2}, buoyancy: false}
simulation: {t_end: 5, output_dt: 0.01, method: dp45, rtol: 1.0e-08, atol: 1.0e-10}
