format: tsgflow/1
nodes: [[0, 0, 0], [0, 0, -1]]
bars: [{nodes: [1, 2], mass: 1, diameter: 0.02}]
constraints: [{fix: 1}]
gravity: [0, 0, -9.81]
