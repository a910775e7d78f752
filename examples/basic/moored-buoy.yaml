format: tsgflow/1
name: moored buoy
description: |
  A buoy of 20 kg and 0.5 m (a particle with a sphere: masses) moored by a cable of
  9.9 m to an anchor bar lying on the seabed 10 m down (both of its ends fixed), in a
  free surface with a 1 m, 6 s wave. The buoy floats at the draft where its immersed
  cap displaces 20 kg, and the cable's drag and the wave move it about.
nodes:
  - [0, 0, -10]       # 1: anchor (bar end)
  - [1, 0, -10]       # 2: anchor (bar end)
  - [0, 0, -0.6]      # 3: the buoy
bars:
  - {nodes: [1, 2], mass: 50, diameter: 0.2}
strings:
  - {nodes: [1, 3], stiffness: 5000, damping: 20, rest_length: 9.9, diameter: 0.02}
masses:
  - {node: 3, mass: 20, diameter: 0.5}
constraints:
  - {fix: 1}
  - {fix: 2}
gravity: [0, 0, -9.81]
fluid:
  density: 1025
  surface: 0
  flow: wave
  wave: {height: 1, period: 6}
simulation: {t_end: 30, output_dt: 0.05}
