# 3-bar prism at 150 deg, free, under gravity: no static equilibrium (tests/statics)
format: tsgflow/1
name: "prism150_falling"
nodes:
  - [0.25, 0.0, 0]
  - [-0.12499999999999994, 0.21650635094610968, 0]
  - [-0.1250000000000001, -0.2165063509461096, 0]
  - [-0.21650635094610968, 0.12499999999999999, 0.5]
  - [-4.592425496802574e-17, -0.25, 0.5]
  - [0.21650635094610976, 0.12499999999999982, 0.5]
bars:
  - {nodes: [1, 4], mass: 0.5, diameter: 0.04}
  - {nodes: [2, 5], mass: 0.5, diameter: 0.04}
  - {nodes: [3, 6], mass: 0.5, diameter: 0.04}
strings:
  - {nodes: [1, 2], stiffness: 2000, damping: 0.1, force_density: 8.660254037844387}
  - {nodes: [2, 3], stiffness: 2000, damping: 0.1, force_density: 8.660254037844387}
  - {nodes: [3, 1], stiffness: 2000, damping: 0.1, force_density: 8.660254037844387}
  - {nodes: [4, 5], stiffness: 2000, damping: 0.1, force_density: 8.660254037844387}
  - {nodes: [5, 6], stiffness: 2000, damping: 0.1, force_density: 8.660254037844387}
  - {nodes: [6, 4], stiffness: 2000, damping: 0.1, force_density: 8.660254037844387}
  - {nodes: [1, 6], stiffness: 2000, damping: 0.1, force_density: 15.0}
  - {nodes: [2, 4], stiffness: 2000, damping: 0.1, force_density: 15.0}
  - {nodes: [3, 5], stiffness: 2000, damping: 0.1, force_density: 15.0}
gravity: [0, 0, -9.81]
