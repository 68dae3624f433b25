# Quick start, step 3: a second branch, whose follower (y2.1) drives a rocker (y2.2); its valve
# hangs on the follower, not on the rocker, which MVE says. N = 8: phi0, phi1, phi2, y1, y2.1,
# y2.2, z1, z2.
de:
  - [1, 1, 1]
  - [0, 1, 2]    # branch 2 has two main masses in a chain
  - [0, 1, 1]
mve:             # same shape as DE; row S3 names the main mass (from 1) a valve hangs on
  - [0, 0, 0]
  - [0, 0, 0]
  - [0, 0, 1]    # branch 2's valve on its first main mass (0 would mean the last)
params:
  motor:
    inertia: 0.05
    drive: { linear: { torque: 1.0, speed: 62.832, slope: 5.0 } }
  branch:        # defaults for every branch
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
  branches:      # overrides, merged key by key over the defaults
    2:
      cam: { phase_deg: 180 }
      main:      # one entry per main mass; the closing spring sits on the rocker alone
        - { mass: 0.15, stiffness: 1.0e7, zeta: 0.05 }
        - { mass: 0.30, stiffness: 2.0e7, zeta: 0.05,
            closing: { stiffness: 2.5e4, zeta: 0.02, force: 250.0 } }
