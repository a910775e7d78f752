# 3-bar prism, twist 130 deg (tests/statics), strings at the 150-deg self-stress
format: tsgflow/1
name: "prism130"
nodes:
  - [0.25, 0.0, 0]
  - [-0.12499999999999994, 0.21650635094610968, 0]
  - [-0.1250000000000001, -0.2165063509461096, 0]
  - [-0.16069690242163484, 0.1915111107797445, 0.5]
  - [-0.08550503583141714, -0.2349231551964771, 0.5]
  - [0.24620193825305203, 0.04341204441673248, 0.5]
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
