# A valve train that jumps and bounces (docs/model.md, "Contact"). One cam drives a tappet
# (y1.1, 60 g) across a unilateral contact with 0.15 mm lash; the tappet pushes the valve
# (y1.2, 80 g: valve, retainer and a third of the spring) through a stiff link, the valve spring
# (50 N/mm, 300 N preload) closes it, and it rests on a seat at lift 0. On the base circle the
# preload rests on the seat and the lash is open. The lobe lifts 9 mm: a 0.2 mm opening ramp
# takes up the lash gently and lifts the valve off its seat, cycloidal flanks rise and return
# 8.8 mm over 50° each (nose at 80°), and a closing ramp sets the valve down again.
#
# - 2000 rpm: the follower keeps its cam over the whole lobe. The one separation a revolution
#   is the lash opening at 140.6°, once the valve has seated (it lands once, at 0.12 m/s); the
#   lash closes again at 19° of the next revolution, the one impact.
# - 2700 rpm (the drive's nominal speed): the cam decelerates the valve more than its spring
#   can, and the follower lifts off at 62°, near the nose, flies, and lands on the return flank
#   at 81° at about 4 m/s; it jumps twice more, the valve hits its seat before the closing
#   ramp and bounces on it: 4 landings a revolution.
# The follower first leaves the lobe at about 2400 rpm.
#
#   cargo run -p nbm-cli -- simulate examples/models/valve_bounce.yaml --rpm 2700 --steady \
#       --plot --out out/valve_bounce
de:
  - [1, 1]
  - [0, 2]
  - [0, 0]
params:
  motor: { inertia: 0.2, drive: { linear: { torque: 0.0, speed: 282.74, slope: 20.0 } } }
  branch:
    shaft: { inertia: 5.0e-4, stiffness: 2.0e4, zeta: 0.02 }
    cam:
      profile:
        - { rise: { law: poly345, angle_deg: 30, lift: 0.0002 } }      # opening ramp
        - { rise: { law: cycloidal, angle_deg: 50, lift: 0.0088 } }
        - { rise: { law: cycloidal, angle_deg: 50, lift: -0.0088 } }   # down to the ramp
        - { return: { law: poly345, angle_deg: 30 } }                  # closing ramp
        - { dwell: { angle_deg: 200 } }                                # base circle
    contact: { unilateral: { lash: 1.5e-4 } }
    main:
      - { mass: 0.06, stiffness: 5.0e7, zeta: 0.15 }                   # tappet; cam contact
      - { mass: 0.08, stiffness: 2.0e7, zeta: 0.1,                     # valve; tappet to valve
          closing: { stiffness: 5.0e4, zeta: 0.02, force: 300.0 },
          seat: { stiffness: 1.0e8, zeta: 0.3, position: 0.0 } }
