de:
  - [1, 1]
  - [0, 1]
  - [0, 0]
params:
  motor: { inertia: 0.5, drive: { constant: 10.0 } }
  branch:
    main: { mass: heavy, stiffness: 5.0e6 }
