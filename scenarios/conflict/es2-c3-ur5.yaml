# yaml-language-server: $schema=../../dyad.schema.json
# expect: outcome=holds
# why: measured: CD is voted and the robot yields at 2.53 s, re-estimates once (proactive again at 2.77 s) and its estimate lands 6.6 cm from E, where the cartesian robot's lands 18 cm from E; the object rests 2.0 cm from E, inside the 3 cm. The nominal subject who fails on the cartesian robot passes here: a sensitivity of C3's target estimate to the force directions the arm's dynamics produce, not a property of the UR5.
# ES2 under C3 (the conflict resolver) carried by the simulated UR5, mounted 20 cm behind the
# task origin as in es2-c2-ur5.yaml. The resolver's workspace circle stays where the
# cartesian file has it, around the task origin (`workspace_centre`), rather than around the
# arm's base: S3 centres it on its robot's base, which in es2-c3.yaml is the origin, and a
# UR5 based at the origin would work next to its own shoulder singularity.
include: es2-c3.yaml
scenario: es2-c3-ur5
description: "ES2 under C3 (conflict resolver) carried by a simulated UR5: joints, torque limits, DLS IK"
partners:
  robot:
    model: ur5
    base: [-0.20 m, 0, 0]
    controller: { kind: conflict-resolver, workspace_centre: [0, 0, 0] }
properties:
  - { name: bounded-force, formula: "always norm(robot.wrench.force) <= 40 N" }
  - { name: collision-free, formula: "always clearance(object) > 0 m" }
  - { name: parks-at-E, formula: "eventually[0 s, 13 s] (always[0 s, 2 s] dist(object, E) < 3 cm)" }
  - { name: conflict-latency, formula: "always (human.intent_changed -> eventually[0 s, 1.5 s] robot.role == follower)" }
  - { name: within-joint-limits, formula: "always robot.limits.margin > 0.05" }
  - { name: shoulder-within-rating, formula: "always abs(robot.joints.tau.j2) < 150 N*m" }
  - { name: arm-clear, formula: "always robot.clearance > 0 m" }
