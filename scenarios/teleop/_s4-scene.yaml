# S4's sorting scene, shared by the teleoperation scenarios (a fragment: `_*.yaml` files
# are included, never run on their own).
#
# S4 (§IV) sorts four objects close together into two trays with a Panda teleoperated from
# a Touch X; its layout is not given in numbers, so Dyad fixes one [DECISION]: four 4 cm
# cubes in a row 10 cm apart, 55 cm in front of the arm's base, a 15 x 15 cm tray 30 cm to
# each side, the stylus's centre mapped 25 cm above the table at scale 5 (the Touch X's
# 12 x 16 x 12 cm workspace covers 60 x 80 x 60 cm of the scene). Colours alternate, so
# every reach for the next object passes its neighbours.
duration: 60 s
rate: 1 kHz
teleop:
  robot: panda
  base: [0, 0, 0]
  device: touch-x
  mapping: { scale: 5, offset: [0.5 m, 0, 0.25 m] }
  table: { at: [0.5 m, 0, 0], length: 1.2 m, width: 1.2 m }
  objects:
    - { name: red_1, colour: red, at: [0.55 m, -0.15 m, 0.02 m] }
    - { name: yellow_1, colour: yellow, at: [0.55 m, -0.05 m, 0.02 m] }
    - { name: red_2, colour: red, at: [0.55 m, 0.05 m, 0.02 m] }
    - { name: yellow_2, colour: yellow, at: [0.55 m, 0.15 m, 0.02 m] }
  trays:
    - { name: red_tray, colour: red, at: [0.45 m, -0.3 m, 0.01 m], size: [0.15 m, 0.15 m, 0.04 m] }
    - { name: yellow_tray, colour: yellow, at: [0.45 m, 0.3 m, 0.01 m], size: [0.15 m, 0.15 m, 0.04 m] }
  guidance: { mode: manual }
properties:
  - { name: stylus-within-limit, formula: "always norm(device.command) <= 7.9 N" }
  - { name: arm-clear-of-table, formula: "always remote.table_clearance > 0 m" }
  - { name: nothing-dropped, formula: "always remote.dropped < 0.5" }
  - { name: guidance-lets-go, formula: "always (guidance.against -> eventually[0 s, 301 ms] not guidance.against)" }
  - { name: all-sorted, formula: "eventually remote.sorted > 3.5" }
