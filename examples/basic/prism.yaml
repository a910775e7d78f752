# The 3-bar tensegrity prism of the paper's Example 1 (MODEL.md section 5): bottom and top
# triangles on circles of radius 0.25 m, height 0.5 m, twist 150 degrees (bar length
# 0.6952 m). Nodes 1-3 (bottom) are fixed; all nine strings start at the force density
# 5*sqrt(3) N/m; the structure sits in still water.
format: tsgflow/1
name: "3-bar prism, Example 1 (water)"
description: >
  Chen, Chen, Majji and Skelton, "Tensegrity system dynamics in fluids", Example 1:
  nodes 1-3 fixed, gamma = 5*sqrt(3) N/m in all strings, no gravity.

nodes:                                        # m
  - [0.25, 0, 0]                              # 1: bottom, 0 degrees
  - [-0.125, 0.21650635094610965, 0]          # 2: bottom, 120 degrees
  - [-0.125, -0.21650635094610965, 0]         # 3: bottom, 240 degrees
  - [-0.21650635094610965, 0.125, 0.5]        # 4: top, 150 degrees
  - [0, -0.25, 0.5]                           # 5: top, 270 degrees
  - [0.21650635094610965, 0.125, 0.5]         # 6: top, 30 degrees

bars:                                         # bottom i to top i
  - {nodes: [1, 4], mass: 0.5, diameter: 0.04}
  - {nodes: [2, 5], mass: 0.5, diameter: 0.04}
  - {nodes: [3, 6], mass: 0.5, diameter: 0.04}

strings:                                      # l0 = l (1 - force_density / stiffness)
  # bottom triangle
  - {nodes: [1, 2], stiffness: 2000, damping: 0.1, force_density: 8.660254037844386}
  - {nodes: [2, 3], stiffness: 2000, damping: 0.1, force_density: 8.660254037844386}
  - {nodes: [3, 1], stiffness: 2000, damping: 0.1, force_density: 8.660254037844386}
  # top triangle
  - {nodes: [4, 5], stiffness: 2000, damping: 0.1, force_density: 8.660254037844386}
  - {nodes: [5, 6], stiffness: 2000, damping: 0.1, force_density: 8.660254037844386}
  - {nodes: [6, 4], stiffness: 2000, damping: 0.1, force_density: 8.660254037844386}
  # verticals: each bottom node to the top node 30 degrees away
  - {nodes: [1, 6], stiffness: 2000, damping: 0.1, force_density: 8.660254037844386}
  - {nodes: [2, 4], stiffness: 2000, damping: 0.1, force_density: 8.660254037844386}
  - {nodes: [3, 5], stiffness: 2000, damping: 0.1, force_density: 8.660254037844386}

constraints:
  - {fix: 1}
  - {fix: 2}
  - {fix: 3}

fluid:
  density: 1000        # kg/m^3
  viscosity: 1.0e-3    # Pa*s
  velocity: [0, 0, 0]  # m/s

simulation:
  t_end: 5
  output_dt: 0.01
  method: dp45
