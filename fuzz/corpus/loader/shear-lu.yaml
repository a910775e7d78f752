format: tsgflow/1
name: 'shear'
description: >
  two bars in a sheared current
nodes:
  - [0, 0, 0]
  - [0, 0, 1]
  - [1, 0, 0]
  - [1, 0, 1]
bars:
  - {nodes: [1, 2], mass: 1, diameter: 0.02}
  - {nodes: [3, 4], mass: 1, diameter: 0.02}
strings:
  - {nodes: [1, 3], stiffness: 100, force_density: 1}
  - {nodes: [2, 4], stiffness: 100, prestrain: 0.01}
constraints:
  - {fix: 1, at: [0, 0, 0]}
  - {fix: 3, axes: [z]}
fluid: {velocity: [0.5, 0, 0], flow: shear, shear: {z0: 0, height: 1}}
simulation: {method: verner65, solver: lu}
