# A typical 32-BM for the benchmarks (BENCHMARKS.md), N = 97: every branch a cam disc on the
# shaft (S1) and a spring-closed follower (S2) carrying a valve (S3);
# no shaft bending (no S4).
#
# The values of examples/models/camshaft16.yaml (a 30 mm steel camshaft at 600 rpm), with the
# motor scaled to the number of branches (inertia 0.05 kg m^2, torque 0.009375 N m, slope 0.625 per
# branch: the 16-BM's motor at n = 16). Phases follow a firing order spread evenly over the
# revolution (branch j at 360 * bitreverse(j - 1) / n degrees).
# Generated once by a throwaway script; edit by hand or regenerate all of them alike.
de:
  - [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]
  - [0, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]
  - [0, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]
params:
  motor: { inertia: 1.6, drive: { linear: { torque: 0.3, speed: 62.832, slope: 20 } } }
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
    1: { cam: { phase_deg: 0 } }
    2: { cam: { phase_deg: 180 } }
    3: { cam: { phase_deg: 90 } }
    4: { cam: { phase_deg: 270 } }
    5: { cam: { phase_deg: 45 } }
    6: { cam: { phase_deg: 225 } }
    7: { cam: { phase_deg: 135 } }
    8: { cam: { phase_deg: 315 } }
    9: { cam: { phase_deg: 22.5 } }
    10: { cam: { phase_deg: 202.5 } }
    11: { cam: { phase_deg: 112.5 } }
    12: { cam: { phase_deg: 292.5 } }
    13: { cam: { phase_deg: 67.5 } }
    14: { cam: { phase_deg: 247.5 } }
    15: { cam: { phase_deg: 157.5 } }
    16: { cam: { phase_deg: 337.5 } }
    17: { cam: { phase_deg: 11.25 } }
    18: { cam: { phase_deg: 191.25 } }
    19: { cam: { phase_deg: 101.25 } }
    20: { cam: { phase_deg: 281.25 } }
    21: { cam: { phase_deg: 56.25 } }
    22: { cam: { phase_deg: 236.25 } }
    23: { cam: { phase_deg: 146.25 } }
    24: { cam: { phase_deg: 326.25 } }
    25: { cam: { phase_deg: 33.75 } }
    26: { cam: { phase_deg: 213.75 } }
    27: { cam: { phase_deg: 123.75 } }
    28: { cam: { phase_deg: 303.75 } }
    29: { cam: { phase_deg: 78.75 } }
    30: { cam: { phase_deg: 258.75 } }
    31: { cam: { phase_deg: 168.75 } }
    32: { cam: { phase_deg: 348.75 } }
