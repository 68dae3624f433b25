# The paper's study case: a 16-branch camshaft (16-BM), every branch typical: a cam disc on the
# shaft (S1), a spring-closed follower (S2) carrying a valve (S3), and the shaft bending under the
# cam (S4). N = 65.
#
# Values are those of a 30 mm steel camshaft, 1.8 m long, on nine plain bearings (two cams between
# neighbouring bearings), driven at 600 rpm by a motor with a linear torque characteristic:
#   shaft segment 0.1 m:  k = GJ/l = 80e9 * 7.95e-8 / 0.1 = 6.4e4 N m/rad
#   bending:              EI = 210e9 * 3.98e-8 = 8350 N m^2
#   follower 0.35 kg on a 4e6 N/m contact, closing spring 2.5e4 N/m preloaded to 280 N;
#   valve 0.12 kg on an 8e6 N/m stem; cam lift 10 mm over 80 degrees, cycloidal;
#   motor: M = 0.15 + 10 (62.832 - speed) N m, its nominal torque the mean load of the dampers at
#   600 rpm, so that the steady speed is the nominal one (600.0 rpm).
# Branch phases follow a firing order spread evenly over the revolution.
de:
  - [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]
  - [0, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]
  - [0, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]
  - [0, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]
params:
  motor: { inertia: 0.8, drive: { linear: { torque: 0.15, speed: 62.832, slope: 10.0 } } }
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
    3: { cam: { phase_deg: 90.0 } }
    4: { cam: { phase_deg: 270.0 } }
    5: { cam: { phase_deg: 45.0 } }
    6: { cam: { phase_deg: 225.0 } }
    7: { cam: { phase_deg: 135.0 } }
    8: { cam: { phase_deg: 315.0 } }
    9: { cam: { phase_deg: 22.5 } }
    10: { cam: { phase_deg: 202.5 } }
    11: { cam: { phase_deg: 112.5 } }
    12: { cam: { phase_deg: 292.5 } }
    13: { cam: { phase_deg: 67.5 } }
    14: { cam: { phase_deg: 247.5 } }
    15: { cam: { phase_deg: 157.5 } }
    16: { cam: { phase_deg: 337.5 } }
  bending:
    zeta: 0.02
    stations: { at: [0.075, 0.15, 0.3, 0.375, 0.525, 0.6, 0.75, 0.825, 0.975, 1.05, 1.2, 1.275, 1.425, 1.5, 1.65, 1.725], mass: 1.1 }
    beam:
      length: 1.8
      EI: 8350.0
      supports: [{ at: 0.0, kind: pinned }, { at: 0.225, kind: pinned }, { at: 0.45, kind: pinned }, { at: 0.675, kind: pinned }, { at: 0.9, kind: pinned }, { at: 1.125, kind: pinned }, { at: 1.35, kind: pinned }, { at: 1.575, kind: pinned }, { at: 1.8, kind: pinned }]
