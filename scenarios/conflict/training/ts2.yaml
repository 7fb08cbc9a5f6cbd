# yaml-language-server: $schema=../../../dyad.schema.json
# expect: outcome=holds
# why: training data only; the robot's fixed pull and the human stay within the force bound.
# S3 training scenario TS2 (Table 1): robot target E, human E -> E, expected WH.
# S3's layout (see ../es1-c1.yaml for the [DECISION] behind it) and the subjects' parameter
# ranges of the ES files; the robot pulls toward a fixed target whatever the human wants
# (S3 §3.1.1), so harmony and conflicts arise from (dis)agreement. Used by
# `dyad train conflict-classifier`.
scenario: ts2
description: "S3 TS2: the robot pulls toward E; the human heads for E throughout (expected: WH)"
seed: 102
duration: 15 s
rate: 1 kHz
environment:
  gravity: [0, 0, -9.81 m/s^2]
  obstacles:
    - { name: table, box: [1.2 m, 1.4 m, 0.05 m], at: [0.35 m, 0, -0.025 m] }
  targets:
    A: [0.30 m, 0.55 m, 0.10 m]
    B: [0.30 m, 0.40 m, 0.10 m]
    C: [0.30 m, 0.20 m, 0.10 m]
    D: [0.30 m, -0.55 m, 0.10 m]
    E: [0.30 m, -0.40 m, 0.10 m]
    F: [0.30 m, -0.20 m, 0.10 m]
object: { box: [0.30 m, 0.25 m, 0.10 m], mass: 2.5 kg, at: [0.30 m, 0, 0.10 m] }
partners:
  human:
    model: intent-driven
    grasp: [0.15 m, 0, 0]
    stiffness: uniform(150 N/m, 400 N/m)
    reaction_delay: uniform(100 ms, 300 ms)
    speed: uniform(0.08 m/s, 0.15 m/s)
    intent:
      - { at: 0 s, goal: E }
  robot:
    model: cartesian
    grasp: [-0.15 m, 0, 0]
    sensor_rate: 125 Hz
    controller: { kind: apf, target: E }
assume:
  - { name: human-force-sane, formula: "always norm(human.force) <= 60 N" }
properties:
  - { name: bounded-force, formula: "always norm(robot.wrench.force) <= 40 N" }
  - { name: collision-free, formula: "always clearance(object) > 0 m" }
