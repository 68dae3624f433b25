# Quick start, step 2: the follower carries a valve on an elastic stem (an additional mass, S3).
# N = 4: phi0, phi1, y1, z1.
de:
  - [1, 1]
  - [0, 1]
  - [0, 1]    # S3: one additional mass, hanging on the follower
params:
  motor:
    inertia: 0.05
    drive: { linear: { torque: 0.5, speed: 62.832, slope: 5.0 } }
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
    # b instead of zeta: a damping coefficient in N s/m, as measured on a rig
    additional: { mass: 0.08, stiffness: 3.0e7, b: 40.0 }
