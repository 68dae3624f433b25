# Quick start, step 4: the shaft also bends under each cam (S4, a fourth DE row). The shaft is a
# beam on three pinned bearings; nbm computes its influence coefficients from EI and the
# supports. N = 10: phi0, phi1, phi2, y1, y2.1, y2.2, z1, z2, w1, w2.
de:
  - [1, 1, 1]
  - [0, 1, 2]
  - [0, 1, 1]
  - [0, 1, 1]    # S4: a bending station under each cam (only where a branch has a main mass)
mve:
  - [0, 0, 0]
  - [0, 0, 0]
  - [0, 0, 1]
  - [0, 0, 0]
params:
  motor:
    inertia: 0.05
    drive: { linear: { torque: 1.0, speed: 62.832, slope: 5.0 } }
  branch:
    shaft: { inertia: 1.0e-3, stiffness: 3.0e4, zeta: 0.02 }
    cam:
      profile:
        - { rise: { law: cycloidal, angle_deg: 90, lift: 0.008 } }
        - { dwell: { angle_deg: 30 } }
        - { return: { law: cycloidal, angle_deg: 90 } }
        - { dwell: { angle_deg: 150 } }
    main:
      mass: 0.25
      stiffness: 1.0e7
      zeta: 0.05
      closing: { stiffness: 2.0e4, zeta: 0.02, force: 200.0 }
    additional: { mass: 0.08, stiffness: 3.0e7, b: 40.0 }
  branches:
    2:
      cam: { phase_deg: 180 }
      main:
        - { mass: 0.15, stiffness: 1.0e7, zeta: 0.05 }
        - { mass: 0.30, stiffness: 2.0e7, zeta: 0.05,
            closing: { stiffness: 2.5e4, zeta: 0.02, force: 250.0 } }
  bending:
    zeta: 0.02                                   # modal damping ratio of the bending modes
    stations: { at: [0.15, 0.45], mass: 0.9 }    # where each cam sits along the shaft (m), its mass
    beam:
      length: 0.6
      EI: 8350.0                                 # N m^2: a 30 mm steel shaft
      supports: [{ at: 0.0, kind: pinned }, { at: 0.3, kind: pinned }, { at: 0.6, kind: clamped }]
