# A class-2 structure: two bars share node 2 (the loader's builder joins their ends
# with an implicit pin), node 1 is fixed with some joint friction, and node 3 starts
# with a sideways velocity. Block style throughout, and the mapping form of
# initial_velocities.
format: tsgflow/1
name: spherical double pendulum

nodes:
  - [0, 0, 0]
  - [1, 0, 0]
  - [2, 0, 0]

bars:
  - nodes: [1, 2]
    mass: 1.0
    diameter: 0.02
  - nodes: [2, 3]
    mass: 0.5
    diameter: 0.02

constraints:
  - fix: 1
    friction: 0.01     # N*m*s, against the fixed point

gravity: [0, 0, -9.81]

initial_velocities:
  - node: 3
    velocity: [0, 0.5, 0]

simulation:
  t_end: 2
  output_dt: 0.005
  method: bdf
  solver: lu
  rtol: 1.0e-9
  atol: 1.0e-11
