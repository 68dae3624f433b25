# A typical 64-BM for the benchmarks (BENCHMARKS.md), N = 257: every branch a cam disc on the
# shaft (S1) and a spring-closed follower (S2) carrying a valve (S3);
# the shaft bending under every cam (S4).
#
# The values of examples/models/camshaft16.yaml (a 30 mm steel camshaft at 600 rpm), with the
# motor scaled to the number of branches (inertia 0.05 kg m^2, torque 0.009375 N m, slope 0.625 per
# branch: the 16-BM's motor at n = 16). Phases follow a firing order spread evenly over the
# revolution (branch j at 360 * bitreverse(j - 1) / n degrees).
# The shaft: 32 spans of 0.225 m between pinned bearings, two cams in each span (one for n = 1)
# at a third and two thirds of it, none on a bearing.
# Generated once by a throwaway script; edit by hand or regenerate all of them alike.
de:
  - [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]
  - [0, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]
  - [0, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]
  - [0, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]
params:
  motor: { inertia: 3.2, drive: { linear: { torque: 0.6, speed: 62.832, slope: 40 } } }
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
    33: { cam: { phase_deg: 5.625 } }
    34: { cam: { phase_deg: 185.625 } }
    35: { cam: { phase_deg: 95.625 } }
    36: { cam: { phase_deg: 275.625 } }
    37: { cam: { phase_deg: 50.625 } }
    38: { cam: { phase_deg: 230.625 } }
    39: { cam: { phase_deg: 140.625 } }
    40: { cam: { phase_deg: 320.625 } }
    41: { cam: { phase_deg: 28.125 } }
    42: { cam: { phase_deg: 208.125 } }
    43: { cam: { phase_deg: 118.125 } }
    44: { cam: { phase_deg: 298.125 } }
    45: { cam: { phase_deg: 73.125 } }
    46: { cam: { phase_deg: 253.125 } }
    47: { cam: { phase_deg: 163.125 } }
    48: { cam: { phase_deg: 343.125 } }
    49: { cam: { phase_deg: 16.875 } }
    50: { cam: { phase_deg: 196.875 } }
    51: { cam: { phase_deg: 106.875 } }
    52: { cam: { phase_deg: 286.875 } }
    53: { cam: { phase_deg: 61.875 } }
    54: { cam: { phase_deg: 241.875 } }
    55: { cam: { phase_deg: 151.875 } }
    56: { cam: { phase_deg: 331.875 } }
    57: { cam: { phase_deg: 39.375 } }
    58: { cam: { phase_deg: 219.375 } }
    59: { cam: { phase_deg: 129.375 } }
    60: { cam: { phase_deg: 309.375 } }
    61: { cam: { phase_deg: 84.375 } }
    62: { cam: { phase_deg: 264.375 } }
    63: { cam: { phase_deg: 174.375 } }
    64: { cam: { phase_deg: 354.375 } }
  bending:
    zeta: 0.02
    stations: { at: [0.075, 0.15, 0.3, 0.375, 0.525, 0.6, 0.75, 0.825, 0.975, 1.05, 1.2, 1.275, 1.425, 1.5, 1.65, 1.725, 1.875, 1.95, 2.1, 2.175, 2.325, 2.4, 2.55, 2.625, 2.775, 2.85, 3, 3.075, 3.225, 3.3, 3.45, 3.525, 3.675, 3.75, 3.9, 3.975, 4.125, 4.2, 4.35, 4.425, 4.575, 4.65, 4.8, 4.875, 5.025, 5.1, 5.25, 5.325, 5.475, 5.55, 5.7, 5.775, 5.925, 6, 6.15, 6.225, 6.375, 6.45, 6.6, 6.675, 6.825, 6.9, 7.05, 7.125], mass: 1.1 }
    beam:
      length: 7.2
      EI: 8350.0
      supports: [{ at: 0, kind: pinned }, { at: 0.225, kind: pinned }, { at: 0.45, kind: pinned }, { at: 0.675, kind: pinned }, { at: 0.9, kind: pinned }, { at: 1.125, kind: pinned }, { at: 1.35, kind: pinned }, { at: 1.575, kind: pinned }, { at: 1.8, kind: pinned }, { at: 2.025, kind: pinned }, { at: 2.25, kind: pinned }, { at: 2.475, kind: pinned }, { at: 2.7, kind: pinned }, { at: 2.925, kind: pinned }, { at: 3.15, kind: pinned }, { at: 3.375, kind: pinned }, { at: 3.6, kind: pinned }, { at: 3.825, kind: pinned }, { at: 4.05, kind: pinned }, { at: 4.275, kind: pinned }, { at: 4.5, kind: pinned }, { at: 4.725, kind: pinned }, { at: 4.95, kind: pinned }, { at: 5.175, kind: pinned }, { at: 5.4, kind: pinned }, { at: 5.625, kind: pinned }, { at: 5.85, kind: pinned }, { at: 6.075, kind: pinned }, { at: 6.3, kind: pinned }, { at: 6.525, kind: pinned }, { at: 6.75, kind: pinned }, { at: 6.975, kind: pinned }, { at: 7.2, kind: pinned }]
