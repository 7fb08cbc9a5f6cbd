# yaml-language-server: $schema=../../dyad.schema.json
# S3 experimental scenario ES2 under condition C2: direction conflict: 25 cm short of B the human turns toward E.
include: _layout.yaml
scenario: es2-c2
description: "ES2 (direction conflict: 25 cm short of B the human turns toward E) under C2 fixed-target APF toward B"
seed: 22
partners:
  human:
    intent:
      - { at: 0 s, goal: B }
      - { when: "dist(object, B) < 25 cm", goal: E }
  robot:
    controller: { kind: apf, target: B }
assume:
  - { name: human-force-sane, formula: "always norm(human.force) <= 60 N" }
properties:
  - { name: bounded-force, formula: "always norm(robot.wrench.force) <= 40 N" }
  - { name: collision-free, formula: "always clearance(object) > 0 m" }
  - { name: reaches-E, formula: "eventually dist(object, E) < 3 cm" }
  - { name: conflict-latency, formula: "always (human.intent_changed -> eventually[0 s, 1.5 s] robot.role == follower)" }
