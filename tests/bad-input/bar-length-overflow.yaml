# a bar between two finite nodes so far apart that its length overflows (fuzz finding B2)
format: tsgflow/1
nodes:
  - [-1.5e308, 0, 0]
  - [0, 1.5e308, 0]
  - [0, 0, 0]
  - [1.0e300, 0, 0]
bars:
  - {nodes: [1, 2], mass: 1, diameter: 0.01}
  - {nodes: [3, 4], mass: 1, diameter: 0.01}
strings:
  - {nodes: [1, 3], stiffness: 100}
  - {nodes: [1, 4], stiffness: 100, damping: 0.1}
