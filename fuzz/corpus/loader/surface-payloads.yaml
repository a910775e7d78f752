format: tsgflow/1
nodes: [[0, 0, -0.8], [0, 0, 1.2], [1, 0, -0.5], [1, 0, 0.6], [0.5, 0, -1.5]]
bars: [{nodes: [1, 2], mass: 5, diameter: 0.1}, {nodes: [3, 4], mass: 3, diameter: 0.08}]
strings:
  - {nodes: [1, 5], stiffness: 500, rest_length: 0.5, diameter: 0.01}
  - {nodes: [3, 5], stiffness: 500, rest_length: 0.9}
  - {nodes: [2, 4], stiffness: 800, rest_length: 1}
masses: [{node: 2, mass: 1}, {node: 5, mass: 2, diameter: 0.2}]
constraints: [{fix: 3, axes: [x, y]}]
gravity: [0, 0, -9.81]
ground: {height: -3, friction: 0.4}
fluid: {surface: 0, flow: wave, wave: {height: 0.4, period: 3}, strip: true,
        added_mass_model: kirchhoff}
simulation: {t_end: 0.5, solver: lu}
