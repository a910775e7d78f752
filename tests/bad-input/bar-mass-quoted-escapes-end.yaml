# a single-quoted string with many escaped quotes, not ending in one, where a number is
# expected (fuzz finding L1/L2: libfyaml 0.7.12 leaks and drops the last character)
format: tsgflow/1
nodes:
  - [0, 0, 0]
  - [1, 0, 0]
  - [0, 1, 0]
  - [1, 1, 0.5]
bars:
  - nodes: [1, 2]
    mass: 'heavy''''''''''''''''''''''''x'
    diameter: 0.01
  - {nodes: [3, 4], mass: 1, diameter: 0.01}
strings:
  - {nodes: [1, 3], stiffness: 100}
  - {nodes: [2, 4], stiffness: 100, damping: 0.1}
