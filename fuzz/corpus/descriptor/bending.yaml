de: [[1, 1], [0, 1], [0, 0], [0, 1]]
params:
  motor: { inertia: 0.5, drive: { constant: 10 } }
  branch:
    shaft: { inertia: 2.0e-3, stiffness: 5.0e4 }
    cam: { profile: [{ rise: { law: poly345, angle_deg: 180, lift: 0.01 } }, { return: { law: cycloidal, angle_deg: 180 } }] }
    main: { mass: 0.3, stiffness: 5.0e6, seat: { stiffness: 1e7 } }
    contact: { unilateral: { lash: 1e-4 } }
  bending:
    stations: { at: [0.5], mass: 1.0 }
    beam: { length: 1, EI: 8350, supports: [{ at: 0, kind: pinned }, { at: 1, kind: clamped }] }
