# no bars key
format: tsgflow/1
nodes:
  - [0, 0, 0]
  - [1, 0, 0]
  - [0, 1, 0]
  - [1, 1, 0.5]
strings:
  - {nodes: [1, 3], stiffness: 100}
  - {nodes: [2, 4], stiffness: 100, damping: 0.1}
