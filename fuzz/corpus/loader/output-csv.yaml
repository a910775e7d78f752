format: tsgflow/1
name: 'a pinned pair with every quantity in CSV and the ParaView series'
nodes: [[0, 0, 0], [0, 0, 1], [1, 0, 0], [1, 0, 1]]
bars:
  - {nodes: [1, 2], mass: 1, diameter: 0.02}
  - {nodes: [3, 4], mass: 1, diameter: 0.02}
strings:
  - {nodes: [2, 4], stiffness: 100, force_density: 1}
  - {nodes: [1, 3], stiffness: 100, prestrain: 0.01}
constraints: [{fix: 1}, {fix: 3, axes: [z]}]
gravity: [0, 0, -9.81]
fluid: {velocity: [0.2, 0, 0]}
simulation: {t_end: 0.001, output_dt: 0.0003}
output:
  format: csv
  quantities: [positions, velocities, tensions, bar_forces, constraint_forces, fluid_forces, energy, contacts]
  nodes: [2, 4]
  strings: [1]
  bars: [2]
  vtk: true
