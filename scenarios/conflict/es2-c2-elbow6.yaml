# yaml-language-server: $schema=../../dyad.schema.json
# expect: outcome=violated parks-at-E=violated conflict-latency=violated
# why: as es2-c2-ur5.yaml: the fixed-target APF never yields, so the object stops short of E.
# ES2 under C2 carried by a robot the scenario brings itself: ../robots/elbow6.urdf, a
# hand-written 6-DoF elbow arm with a spherical wrist, its end effector the `tcp` link. The
# task, the human and the properties come from es2-c2-ur5.yaml; only the robot differs. It
# stands beside the table, its shoulder at the table top (base 35 cm behind and 30 cm below
# the task origin): the grasp is then half a metre from the shoulder with the wrist bent
# (wrist_2 = 0.7 rad), clear of its singularity at 0.
include: es2-c2-ur5.yaml
scenario: es2-c2-elbow6
description: "ES2 under C2 (fixed-target APF toward B) carried by a user URDF robot (elbow6)"
partners:
  robot:
    model: { urdf: ../robots/elbow6.urdf, ee_link: tcp }
    base: [-0.35 m, 0, -0.30 m]
# Lists are replaced, not merged: the properties again, the shoulder checked against its own
# 100 N*m rating.
properties:
  - { name: bounded-force, formula: "always norm(robot.wrench.force) <= 40 N" }
  - { name: collision-free, formula: "always clearance(object) > 0 m" }
  - { name: parks-at-E, formula: "eventually[0 s, 13 s] (always[0 s, 2 s] dist(object, E) < 3 cm)" }
  - { name: conflict-latency, formula: "always (human.intent_changed -> eventually[0 s, 1.5 s] robot.role == follower)" }
  - { name: within-joint-limits, formula: "always robot.limits.margin > 0.05" }
  - { name: shoulder-within-rating, formula: "always abs(robot.joints.tau.j2) < 100 N*m" }
  - { name: arm-clear, formula: "always robot.clearance > 0 m" }
