de: [[1, 1, 1], [0, 1, 1], [0, 0, 0]]
params:
  motor: { inertia: 0.5, drive: { linear: { torque: 2, speed: 62.8, slope: 5 } } }
  branch:
    shaft: { inertia: 2.0e-3, stiffness: 5.0e4, b: 3 }
    cam: { fourier: { a0: 0.005, a: [0.005], b: [0.001] } }
    main: { mass: 0.3, stiffness: 5.0e6, closing: { stiffness: 2.0e4, force: 300 } }
  branches:
    2: { cam: { table: [0, 0.01, 0.005], phase_deg: 90 } }
