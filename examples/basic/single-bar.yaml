# The smallest model: one free bar dropped from about 1 m onto the default ground, in
# vacuum. Every key not written takes its default (docs/model-format.md).
format: tsgflow/1
nodes:
  - [0, 0, 1]
  - [0.5, 0, 1.2]
bars:
  - {nodes: [1, 2], mass: 1, diameter: 0.02}
gravity: [0, 0, -9.81]
ground: {}
