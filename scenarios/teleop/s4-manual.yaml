# yaml-language-server: $schema=../../dyad.schema.json
# expect: outcome=violated stylus-within-limit=violated
# why: S4's manual condition sorts all four cubes, but lowering the last one the kinematic gripper presses it into the tray: for a tick F_eff is 45 kN and 0.0002·F_eff commands 9.1 N, above the Touch X's 7.9 N (the device saturates it).
scenario: s4-manual
description: "S4 manual condition: four cubes into two trays, the stylus renders contact forces only"
include: [_s4-scene.yaml]
seed: 1
