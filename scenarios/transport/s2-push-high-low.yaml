# yaml-language-server: $schema=../../dyad.schema.json
# expect: outcome=holds
# why: the end effector is a spring K^P toward the attractor, so a 30 N press pushes it back by about 30 N / 500 N/m (bounded by the 40 N the partner may press with), a 2 N press lets it move in and press harder than the partner, and the path along the carry stays the attractor's.
# S2 §V-B, test 2: the partner presses harder than any demonstration (30 N from 2.5 s; the
# demonstrations pressed 9–12 N), then much softer (2 N from 5 s), then as demonstrated (10 N
# from 7.5 s). Otherwise as s2-reproduce.yaml. The WAM runs the model
# `dyad train tp-gmm` learned from s2-demo-1 … s2-demo-5 (`s2.tpgmm`): every tick GMR at t
# gives the attractor ŷ for this run's frames S and T, and the arm follows
# ẍ = K^P(ŷ − x) − K^V ẋ − F_e (S2 eq. 2). The partner carries the other side pressing as
# in the demonstrations.
# The layout [DECISION: S2 gives none]: the WAM's base frame (its J1 axis) at
# (-0.25, 0, 0) m, 60 cm behind the table's near edge; the load, a 30 x 25 x 10 cm box of 1 kg (S2 gives no size or
# mass; at 2 kg its weight's moment saturates the WAM's 5 N·m wrist joints), carried 25 cm
# above the table between the robot's grasp (-x side) and the partner's (+x side), who press
# along x; carries run along y. The F/T sensor reads at 1 kHz [DECISION: S2 names no rate; S2
# eq. 2 reads F_e every tick of the 1 kHz loop; at S3's 125 Hz the nominal verdicts are the
# same].
scenario: s2-push-high-low
description: "S2 test 2: the partner presses 30 N (harder than any demonstration), then 2 N, then 10 N as demonstrated"
seed: 12
duration: 11 s
rate: 1 kHz
environment:
  gravity: [0, 0, -9.81 m/s^2]
  obstacles:
    - { name: table, box: [0.8 m, 1.4 m, 0.05 m], at: [0.75 m, 0, -0.025 m] }
  targets:
    S: [0.47 m, -0.22 m, 0.25 m]
    T: [0.43 m, 0.18 m, 0.25 m]
object: { box: [0.30 m, 0.25 m, 0.10 m], mass: 1.0 kg, at: [0.47 m, -0.22 m, 0.25 m] }
partners:
  human:
    model: intent-driven
    grasp: [0.15 m, 0, 0]
    squeeze: 10 N
    speed: 0.05 m/s
    intent:
      - { at: 1 s, goal: T }
      - { at: 2.5 s, squeeze: 30 N }
      - { at: 5 s, squeeze: 2 N }
      - { at: 7.5 s, squeeze: 10 N }
  robot:
    model: wam
    base: [-0.25 m, 0, 0]
    grasp: [-0.15 m, 0, 0]
    sensor_rate: 1 kHz
    controller: { kind: tp-gmm-attractor, model: s2.tpgmm, start: S, target: T }
assume:
  - { name: human-within-40-N, formula: "always norm(human.force) <= 40 N" }
properties:
  # Compliance: pushed harder, the end effector gives way behind the attractor, but by no more
  # than the partner's largest force over K^P (40 N / 500 N/m = 8 cm)...
  - { name: yields-under-high-force, formula: "eventually[2.5 s, 3.5 s] (robot.tpgmm.attractor.x - robot.ee.pose.x > 3 cm)" }
  - { name: deviation-bounded, formula: "always[2.5 s, 5 s] (robot.tpgmm.attractor.x - robot.ee.pose.x < 8 cm)" }
  # ... while along the carry it keeps the attractor's path.
  - { name: same-path-along-carry, formula: "always[2.5 s, 11 s] abs(robot.ee.pose.y - robot.tpgmm.attractor.y) < 3 cm" }
  # Pressed softly (2 N), the robot moves in and presses the load harder than the partner does.
  - { name: presses-more-under-low-force, formula: "always[5.5 s, 7.5 s] robot.load_force > 3 N" }
  - { name: reaches-T, formula: "eventually[0 s, 10.5 s] (always[0 s, 0.5 s] dist(object, T) < 3 cm)" }
  - { name: bounded-force, formula: "always norm(robot.wrench.force) <= 40 N" }
  - { name: arm-clear, formula: "always robot.clearance > 0 m" }
