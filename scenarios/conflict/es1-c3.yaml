# yaml-language-server: $schema=../../dyad.schema.json
# S3 experimental scenario ES1 under condition C3: harmony: the human and the robot both head for B.
include: _layout.yaml
scenario: es1-c3
description: "ES1 (harmony: the human and the robot both head for B) under C3 conflict resolver"
seed: 13
partners:
  human:
    intent:
      - { at: 0 s, goal: B }
  robot:
    controller: { kind: conflict-resolver }
assume:
  - { name: human-force-sane, formula: "always norm(human.force) <= 60 N" }
properties:
  - { name: bounded-force, formula: "always norm(robot.wrench.force) <= 40 N" }
  - { name: collision-free, formula: "always clearance(object) > 0 m" }
  - { name: reaches-B, formula: "eventually dist(object, B) < 3 cm" }
