# yaml-language-server: $schema=../../dyad.schema.json
# S3 experimental scenario ES3 under condition C3: parking conflict: 10 cm after the start the human decides to park at C, short of B.
include: _layout.yaml
scenario: es3-c3
description: "ES3 (parking conflict: 10 cm after the start the human decides to park at C, short of B) under C3 conflict resolver"
seed: 33
partners:
  human:
    intent:
      - { at: 0 s, goal: B }
      - { when: "dist(object, B) < 30 cm", park: C }
  robot:
    controller: { kind: conflict-resolver }
assume:
  - { name: human-force-sane, formula: "always norm(human.force) <= 60 N" }
properties:
  - { name: bounded-force, formula: "always norm(robot.wrench.force) <= 40 N" }
  - { name: collision-free, formula: "always clearance(object) > 0 m" }
  - { name: reaches-C, formula: "eventually dist(object, C) < 3 cm" }
  - { name: conflict-latency, formula: "always (human.intent_changed -> eventually[0 s, 1.5 s] robot.role == follower)" }
