# yaml-language-server: $schema=https://dyad.invalid/dyad.schema.json
# The embedded default family (what `dyad check` runs with no file): S3's direction
# conflict ES2 under condition C2. The robot pulls toward target B with a fixed-target
# hybrid potential field; 25 cm short of B the human changes their mind and heads for E.
# Human timing, grip and strength vary across the family.
scenario: default-es2-apf
description: ES2 direction conflict (B -> E) against a fixed-target APF robot (S3 C2)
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
    controller: { kind: apf, target: B }
assume:
  - { name: human-force-sane, formula: "always norm(human.force) <= 60 N" }
properties:
  - { name: bounded-force, formula: "always norm(robot.wrench.force) <= 40 N" }
  - { name: collision-free, formula: "always clearance(object) > 0 m" }
