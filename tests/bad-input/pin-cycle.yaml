# three coincident bar ends pinned in a cycle: the third pin is redundant
format: tsgflow/1
nodes:
  - [0, 0, 0]
  - [1, 0, 0]
  - [1, 0, 0]
  - [1, 1, 0]
  - [1, 0, 0]
  - [2, 0, 1]
bars:
  - {nodes: [1, 2], mass: 1, diameter: 0.01}
  - {nodes: [3, 4], mass: 1, diameter: 0.01}
  - {nodes: [5, 6], mass: 1, diameter: 0.01}
constraints:
  - {pin: [2, 3]}
  - {pin: [3, 5]}
  - {pin: [5, 2]}
