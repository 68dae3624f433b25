# A typical 4-BM for the benchmarks (BENCHMARKS.md), N = 17: every branch a cam disc on the
# shaft (S1) and a spring-closed follower (S2) carrying a valve (S3);
# the shaft bending under every cam (S4).
#
# The values of examples/models/camshaft16.yaml (a 30 mm steel camshaft at 600 rpm), with the
# motor scaled to the number of branches (inertia 0.05 kg m^2, torque 0.009375 N m, slope 0.625 per
# branch: the 16-BM's motor at n = 16). Phases follow a firing order spread evenly over the
# revolution (branch j at 360 * bitreverse(j - 1) / n degrees).
# The shaft: 2 spans of 0.225 m between pinned bearings, two cams in each span (one for n = 1)
# at a third and two thirds of it, none on a bearing.
# Generated once by a throwaway script; edit by hand or regenerate all of them alike.
de:
  - [1, 1, 1, 1, 1]
  - [0, 1, 1, 1, 1]
  - [0, 1, 1, 1, 1]
  - [0, 1, 1, 1, 1]
params:
  motor: { inertia: 0.2, drive: { linear: { torque: 0.0375, speed: 62.832, slope: 2.5 } } }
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
  bending:
    zeta: 0.02
    stations: { at: [0.075, 0.15, 0.3, 0.375], mass: 1.1 }
    beam:
      length: 0.45
      EI: 8350.0
      supports: [{ at: 0, kind: pinned }, { at: 0.225, kind: pinned }, { at: 0.45, kind: pinned }]
