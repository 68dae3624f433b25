# One branch whose follower is held by a weak closing spring (60 N preload): at 1000 rpm it
# leaves the cam in the second half of the rise, where the cam decelerates it more than the
# spring can hold, and lands again on the way back. A stiff, well-damped contact and a heavy
# motor keep the motion close to quasi-static, so the separation angle has a closed form
# (tests/simulate.rs).
de:
  - [1, 1]
  - [0, 1]
  - [0, 0]
params:
  motor: { inertia: 50.0, drive: { linear: { torque: 0.0, speed: 104.72, slope: 1000.0 } } }
  branch:
    shaft: { inertia: 1.0e-3, stiffness: 1.0e7, zeta: 0.1 }
    cam:
      profile:
        - { rise: { law: cycloidal, angle_deg: 90, lift: 0.01 } }
        - { dwell: { angle_deg: 90 } }
        - { return: { law: cycloidal, angle_deg: 90 } }
        - { dwell: { angle_deg: 90 } }
    main: { mass: 0.3, stiffness: 1.0e8, zeta: 0.7, closing: { stiffness: 1.0e3, zeta: 0.0, force: 60.0 } }
