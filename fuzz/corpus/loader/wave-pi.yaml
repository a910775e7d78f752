format: tsgflow/1
nodes: [[0, 0, 0], [1, 0, 0], [1, 0, 0], [1, 1, 0.5]]
bars:
  - {nodes: [1, 2], mass: 1, diameter: 0.02}
  - {nodes: [3, 4], mass: 2, diameter: 0.03}
strings: [{nodes: [1, 4], stiffness: 300, damping: 0.5, rest_length: 1.2, strain_limit: 0.5}]
constraints: [{fix: 1}, {pin: [2, 3], friction: 0.01}]
loads: [{node: 4, force: [0, 0, -1]}]
initial_velocities: [{node: 4, velocity: [0.1, 0, 0]}]
ground: {height: -1, stiffness: 5000, damping: 5, clamp: false}
fluid:
  density: 1025
  velocity: [0.3, 0, 0]
  flow: wave
  wave: {height: 0.2, period: 2, surface: 1}
  buoyancy: true
  coefficients: {tangential: 1, pressure: 1.2, added_mass: 1, coupling: 2}
simulation: {t_end: 0.5, output_dt: 0.1, method: fehlberg78, solver: pi, project: true, rtol: 1e-6, atol: 1e-8, max_steps: 1000, min_step: 1e-12, max_drift: 1e-4}
