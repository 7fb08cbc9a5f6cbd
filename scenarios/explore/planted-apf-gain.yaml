# yaml-language-server: $schema=../../dyad.schema.json
# A family with a planted unsafe region, for measuring `dyad check`'s search against its
# random method (tools/falsification_rate.sh). The embedded default family (S3's ES2 under
# C2) with the fixed-target APF's gain xi drawn from 50..265 N/m instead of fixed at S3's
# 125 N/m. Measured with `dyad run` at the nominal human: bounded-force (40 N) holds up to
# xi ~ 258 N/m and breaks above it, for a human able to push more than ~25 N; a 20 N
# human saturates and the robot force stays near 32 N. So only ~3 % of the family is unsafe.
# expect: outcome=holds
# why: the nominal instance (xi = 157.5 N/m) peaks at ~34 N of robot force, under 40 N.
scenario: planted-apf-gain
description: ES2 under C2 with the APF gain as a parameter; its top few percent breaks bounded force
duration: 12 s
rate: 1 kHz
seed: 1
environment:
  gravity: [0, 0, -9.81 m/s^2]
  obstacles:
    - { name: table, box: [1.2 m, 1.4 m, 0.05 m], at: [0.35 m, 0, -0.025 m] }
  targets:
    B: [0.30 m, 0.40 m, 0.10 m]
    E: [0.30 m, -0.40 m, 0.10 m]
object: { box: [0.30 m, 0.25 m, 0.10 m], mass: 2.5 kg, at: [0.30 m, 0, 0.10 m] }
partners:
  human:
    model: intent-driven
    grasp: [0.15 m, 0, 0]
    stiffness: uniform(150 N/m, 400 N/m)
    reaction_delay: uniform(100 ms, 300 ms)
    max_force: uniform(20 N, 60 N)
    intent:
      - { at: 0 s, goal: B }
      - { when: "dist(object, B) < 25 cm", goal: E }
  robot:
    model: cartesian
    grasp: [-0.15 m, 0, 0]
    controller: { kind: apf, target: B, gain: "uniform(50 N/m, 265 N/m)" }
assume:
  - { name: human-force-sane, formula: "always norm(human.force) <= 60 N" }
properties:
  - { name: bounded-force, formula: "always norm(robot.wrench.force) <= 40 N" }
  - { name: collision-free, formula: "always clearance(object) > 0 m" }
