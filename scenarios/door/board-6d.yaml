# yaml-language-server: $schema=../../dyad.schema.json
# expect: outcome=holds
# why: measured: the 6-D plan rolls the board past 37 deg before the doorway and levels it after; clearance stays > 0 and the goal is reached.
#
# S0 §V's 6-D proof of concept: a 1 m x 0.5 m board carried through a door narrower than
# the board in a 10 m x 10 m room. S0's lab and door are only in its figures, so Dyad fixes
# one [DECISION]: a partition at x = 5 m with a standard 0.8 m door (2 m high); the board
# is carried with its 1 m side across the way (human in front, robot behind, each at the
# middle of a 1 m edge), so level it cannot pass: it fits only rolled by at least
# acos(0.8 / 1) = 36.9 deg about the way. The robot plans the board's whole pose
# (`space: pose`: x, y, z, roll, pitch, yaw, rotations weighted by the board's radius) over
# the room at S0 Table II's alpha = Pc = 0.985; balls under 4 cm are not kept (`min_radius`,
# docs/algorithms.md §1.1 step 4), which is what makes the 6-D cover of a walled room finish in
# seconds rather than hours. The simulated partner walks straight for the goal and does not
# tilt the board: the tilt is the plan's. The Cartesian robot stands in for S0's mobile
# platform (a 6 m workspace); no gravity, as the admittance carries the board's weight.
scenario: door-board-6d
description: "S0 §V: a 6-D SNG plan tilts a board through a narrow door"
duration: 40 s
rate: 1 kHz
seed: 7
environment:
  gravity: [0, 0, 0]
  obstacles:
    - { name: wall-south, box: [10.2 m, 0.1 m, 2.5 m], at: [5 m, -0.05 m, 1.25 m] }
    - { name: wall-north, box: [10.2 m, 0.1 m, 2.5 m], at: [5 m, 10.05 m, 1.25 m] }
    - { name: wall-west, box: [0.1 m, 10 m, 2.5 m], at: [-0.05 m, 5 m, 1.25 m] }
    - { name: wall-east, box: [0.1 m, 10 m, 2.5 m], at: [10.05 m, 5 m, 1.25 m] }
    - { name: partition-south, box: [0.15 m, 4.6 m, 2.5 m], at: [5 m, 2.3 m, 1.25 m] }
    - { name: partition-north, box: [0.15 m, 4.6 m, 2.5 m], at: [5 m, 7.7 m, 1.25 m] }
    - { name: lintel, box: [0.15 m, 0.8 m, 0.5 m], at: [5 m, 5 m, 2.25 m] }
  targets:
    G: [7 m, 5 m, 1 m]
object: { box: [0.5 m, 1 m, 0.02 m], mass: 1 kg, at: [3 m, 5 m, 1 m] }
partners:
  human:
    model: intent-driven
    grasp: [0.25 m, 0, 0]
    stiffness: uniform(150 N/m, 250 N/m)
    reaction_delay: uniform(100 ms, 250 ms)
    speed: uniform(0.2 m/s, 0.3 m/s)
    intent:
      - { at: 0 s, goal: G }
  robot:
    model: cartesian
    grasp: [-0.25 m, 0, 0]
    base: [5 m, 5 m, 0]
    limits: { workspace: 6 m }
    controller:
      kind: sng
      goal: G
      space: pose
      alpha: 0.985
      confidence: 0.985
      min_radius: 4 cm
      speed: 0.25 m/s
      gain: 100 N*s/m
      max_force: 40 N
    plant: { mode: virtual, mass: 40 kg, damping: 100 N*s/m }
properties:
  - { name: collision-free, formula: "always clearance(object) > 0 m" }
  - { name: sng-path-clear, formula: "always robot.sng.path_clearance > 0 m" }
  - { name: tilted-in-doorway, formula: "always (abs(object.pose.x - 5 m) < 0.1 m -> abs(object.rpy.x) > 36.9 deg)" }
  - { name: bounded-force, formula: "always norm(robot.command) <= 40 N" }
  - { name: reaches-goal, formula: "eventually[0 s, 38 s] dist(object, G) < 5 cm" }
