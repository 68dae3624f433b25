# One follower on a cam turned by a heavy motor, on a soft, lightly damped unilateral contact
# (c₁ = 1e6 N/m, ζ = 0.01) under a weak closing spring (60 N preload): what it does after an
# impact lasts for a revolution. Below about 820 rpm it keeps its cam. Above, it leaves the cam
# in the rise and lands again once a revolution, the motion still repeating every revolution
# (850 rpm in tests/contact.rs: one separation); from about 880 rpm it bounces (three landings
# a revolution at 880 rpm; from 890 to 900 rpm the motion takes more than 400 revolutions to
# settle, if it does), and past about 1000 rpm its motion no longer repeats. Its
# bifurcation diagram is in README.md; tests/contact.rs checks its Floquet multipliers through
# the switches against finite differences.
de:
  - [1, 0]
  - [0, 1]
  - [0, 0]
params:
  motor: { inertia: 50.0, drive: { linear: { torque: 0.0, speed: 104.72, slope: 1000.0 } } }
  branch:
    cam:
      profile:
        - { rise: { law: cycloidal, angle_deg: 90, lift: 0.01 } }
        - { dwell: { angle_deg: 90 } }
        - { return: { law: cycloidal, angle_deg: 90 } }
        - { dwell: { angle_deg: 90 } }
    main: { mass: 0.3, stiffness: 1.0e6, zeta: 0.01, closing: { stiffness: 1.0e3, force: 60.0 } }
    contact: unilateral
