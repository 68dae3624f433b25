# Two branches with every unilateral element (docs/model.md, "Contact"). Branch 1 is a valve
# train: a follower on a unilateral contact with 0.1 mm lash drives a valve (the second main
# mass, carrying its stem as an additional mass) that sits on a seat at lift 0. On the base
# circle the valve rests on its seat and the contact is open by the lash; the lobe closes the
# contact and lifts the valve off its seat. Branch 2 keeps the bilateral contact and seats its
# single main mass 10 µm below the base circle. The shaft bends under both cams. N = 9: phi0,
# phi1, phi2, y1.1, y1.2, y2, z1, w1, w2. Generated and interpreted models are compared on it
# (tests/contact.rs).
de:
  - [1, 1, 1]
  - [0, 2, 1]
  - [0, 1, 0]
  - [0, 1, 1]
params:
  motor: { inertia: 0.05, drive: { linear: { torque: 2.0, speed: 104.72, slope: 5.0 } } }
  branch:
    shaft: { inertia: 1.0e-3, stiffness: 3.0e4, zeta: 0.02 }
    cam:
      profile:
        - { rise: { law: poly345, angle_deg: 100, lift: 0.008 } }
        - { dwell: { angle_deg: 20 } }
        - { return: { law: poly345, angle_deg: 100 } }
        - { dwell: { angle_deg: 140 } }
  branches:
    1:
      contact: { unilateral: { lash: 1.0e-4 } }
      main:
        - { mass: 0.1, stiffness: 2.0e7, zeta: 0.05, closing: { stiffness: 1.0e3, force: 10.0 } }
        - { mass: 0.05, stiffness: 5.0e7, zeta: 0.03,
            closing: { stiffness: 2.0e4, zeta: 0.02, force: 250.0 },
            seat: { stiffness: 1.0e8, zeta: 0.1, position: 0.0 } }
      additional: { mass: 0.02, stiffness: 3.0e7, b: 20.0 }
    2:
      cam: { phase_deg: 180 }
      main: { mass: 0.2, stiffness: 1.0e7, zeta: 0.05,
              closing: { stiffness: 1.5e4, zeta: 0.02, force: 150.0 },
              seat: { stiffness: 5.0e7, b: 500.0, position: -1.0e-5 } }
  bending:
    zeta: 0.02
    stations: { at: [0.3, 0.9], mass: 1.0 }
    beam:
      length: 1.2
      EI: 8350.0
      supports: [{ at: 0.0, kind: pinned }, { at: 0.6, kind: pinned }, { at: 1.2, kind: pinned }]
