de:
  - [1, 1]
  - [0, 1]
  - [0, 0]
params:
  bending:
    zeta: 0.02
    stations: { at: [0.5], mass: 1.0 }
    flexibility: [[1.0e-6]]
