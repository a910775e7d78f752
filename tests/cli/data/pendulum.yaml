format: tsgflow/1
name: pendulum
# A 1 m bar of 1 kg hinged at node 1, released 0.1 rad from the vertical.
nodes: [[0, 0, 0], [0.0998334166, 0, -0.9950041653]]
bars: [{nodes: [1, 2], mass: 1.0, diameter: 0.02}]
constraints: [{fix: 1}]
gravity: [0, 0, -9.81]
simulation: {t_end: 2, output_dt: 0.05, rtol: 1e-9, atol: 1e-11}
