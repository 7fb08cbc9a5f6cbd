# yaml-language-server: $schema=../../dyad.schema.json
# expect: outcome=holds
# why: GMR of the five demonstrations' TP-GMM for the new frames drives the attractor; the partner presses 10 N as demonstrated, so the press stays in the demonstrated band and the load reaches T.
# S2 §V-B, test 1: reproduction with new start and target frames. The WAM runs the model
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
scenario: s2-reproduce
description: "S2 test 1: the learned TP-GMM carries the load with a partner between new frames"
seed: 11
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
  robot:
    model: wam
    base: [-0.25 m, 0, 0]
    grasp: [-0.15 m, 0, 0]
    sensor_rate: 1 kHz
    controller: { kind: tp-gmm-attractor, model: s2.tpgmm, start: S, target: T }
properties:
  # The demonstrations pressed between 7.87 N and 13.08 N (measured on s2-demo-1 … 5 after
  # their first 0.5 s; the README shows how).
  - { name: press-in-band, formula: "always[0.5 s, 11 s] (robot.load_force > 7.8 N and robot.load_force < 13.1 N)" }
  - { name: reaches-T, formula: "eventually[0 s, 10.5 s] (always[0 s, 0.5 s] dist(object, T) < 3 cm)" }
  - { name: bounded-force, formula: "always norm(robot.wrench.force) <= 40 N" }
  - { name: arm-clear, formula: "always robot.clearance > 0 m" }
