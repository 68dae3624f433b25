# Quick start, step 1: a motor, one cam disc on the shaft and a spring-closed follower. N = 3:
# phi0 (the motor), phi1 (the cam disc), y1 (the follower's deviation from the cam's lift).
de:
  - [1, 1]    # S1: the motor (column 0, always 1) and one shaft station in branch 1
  - [0, 1]    # S2: one main mass, the follower; a branch with one has a cam
  - [0, 0]    # S3: no additional mass yet
params:       # SI units throughout: kg, m, N, s, rad; a key ending in _deg takes degrees
  motor:
    inertia: 0.05
    # A linear torque characteristic, M = torque + slope (speed - phi0_dot). Its speed is in
    # rad/s (62.832 rad/s = 600 rpm); a command run at --rpm R moves it to R.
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
      stiffness: 1.0e7        # the cam contact, N/m
      zeta: 0.05              # damping as a ratio: b = 2 zeta sqrt(m c)
      closing: { stiffness: 2.0e4, zeta: 0.02, force: 200.0 }   # the valve spring, preload in N
