# an integration method that does not exist
format: tsgflow/1
nodes:
  - [0, 0, 0]
  - [1, 0, 0]
  - [0, 1, 0]
  - [1, 1, 0.5]
bars:
  - {nodes: [1, 2], mass: 1, diameter: 0.01}
  - {nodes: [3, 4], mass: 1, diameter: 0.01}
strings:
  - {nodes: [1, 3], stiffness: 100}
  - {nodes: [2, 4], stiffness: 100, damping: 0.1}
simulation:
  method: ode45
