de:
  - [1, 1]
  - [0, 1]
  - [0, 0]
params:
  branch:
    cam:
      profile:
        - { rise: { law: sinusoidal, angle_deg: 180, lift: 0.01 } }
        - { return: { law: cycloidal, angle_deg: 180 } }
