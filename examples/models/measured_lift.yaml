# One branch whose cam law is measured: examples/models/measured_lift.csv holds its lift read
# every 2° in millimetres, a little noisy. A least-squares periodic quintic spline on 24 knots
# (one every 15°) smooths it into a law with continuous Π‴ (docs/model.md, "Position
# functions"); without `smoothing` the law would pass through every reading, noise and all.
de:
  - [1, 1]
  - [0, 1]
  - [0, 0]
params:
  motor: { inertia: 5.0, drive: { linear: { torque: 0.0, speed: 62.832, slope: 100.0 } } }
  branch:
    shaft: { inertia: 1.0e-3, stiffness: 1.0e5, zeta: 0.05 }
    cam:
      table: { file: measured_lift.csv, angle: deg, lift: mm, smoothing: { knots: 24 } }
    main: { mass: 0.3, stiffness: 1.0e7, zeta: 0.1,
            closing: { stiffness: 2.0e4, zeta: 0.02, force: 300.0 } }
