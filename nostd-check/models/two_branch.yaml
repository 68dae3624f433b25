# Two branches of the 16-BM (examples/models/camshaft16.yaml) on their own: a cam disc on the
# shaft, a spring-closed follower carrying a valve, and the shaft bending between two bearings,
# the cams half a revolution apart. N = 9: small enough to step on any stack.
de:
  - [1, 1, 1]
  - [0, 1, 1]
  - [0, 1, 1]
  - [0, 1, 1]
params:
  motor: { inertia: 0.1, drive: { linear: { torque: 6.0, speed: 62.832, slope: 1.25 } } }
  branch:
    shaft: { inertia: 1.8e-3, stiffness: 6.0e4, zeta: 0.02 }
    cam:
      profile:
        - { rise: { law: cycloidal, angle_deg: 80, lift: 0.010 } }
        - { dwell: { angle_deg: 40 } }
        - { return: { law: cycloidal, angle_deg: 80 } }
        - { dwell: { angle_deg: 160 } }
    main: { mass: 0.35, stiffness: 4.0e6, zeta: 0.05, closing: { stiffness: 2.5e4, zeta: 0.02, force: 280.0 } }
    additional: { mass: 0.12, stiffness: 8.0e6, zeta: 0.03 }
  branches:
    1: { cam: { phase_deg: 0.0 } }
    2: { cam: { phase_deg: 180.0 } }
  bending:
    zeta: 0.02
    stations: { at: [0.075, 0.15], mass: 1.1 }
    beam:
      length: 0.225
      EI: 8350.0
      supports: [{ at: 0.0, kind: pinned }, { at: 0.225, kind: pinned }]
