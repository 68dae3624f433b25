# Two broken rules, each reported at its own line and column.
de:
  - [1, 1, 1]
  - [0, 1, 0]
  - [0, 0, 2]
  - [0, 2, 0]
