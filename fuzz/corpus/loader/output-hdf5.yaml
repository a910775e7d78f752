format: tsgflow/1
name: 'a bar landing with friction, HDF5 output'
nodes: [[0, 0, 0.001], [0, 0.6, 0.001]]
bars: [{nodes: [1, 2], mass: 1, diameter: 0.02}]
initial_velocities: [{node: 1, velocity: [1, 0, -1]}, {node: 2, velocity: [1, 0, -1]}]
gravity: [0, 0, -9.81]
ground: {height: 0, friction: 0.4, slip_velocity: 0.001}
simulation: {t_end: 0.002, output_dt: 0.0005, method: bdf}
output: {format: hdf5, quantities: [positions, tensions, energy, contacts], vtk: false}
