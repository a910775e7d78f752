# the top level is a list, not a mapping
- format: tsgflow/1
- nodes: []
