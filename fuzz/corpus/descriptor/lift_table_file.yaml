de: [[1, 1, 1], [0, 1, 1], [0, 0, 0]]
params:
  motor: { inertia: 0.5, drive: { constant: 1.0 } }
  branch:
    shaft: { inertia: 2.0e-3, stiffness: 5.0e4, zeta: 0.02 }
    cam: { table: { file: lift.csv, angle: rad, lift: mm, smoothing: { knots: 24 } } }
    main: { mass: 0.3, stiffness: 5.0e6 }
  branches:
    2: { cam: { table: { file: other.txt }, phase_deg: 90 } }
