# an empty list of bars
format: tsgflow/1
nodes:
  - [0, 0, 0]
  - [1, 0, 0]
  - [0, 1, 0]
  - [1, 1, 0.5]
bars: []
