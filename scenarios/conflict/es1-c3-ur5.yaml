# yaml-language-server: $schema=../../dyad.schema.json
# expect: outcome=holds
# why: as es1-c3.yaml: the resolver settles on the human's direction and pulls toward B; the object parks 1.1 cm from B (cartesian: 0.6 cm); the arm stays 0.15 of a limit away, the shoulder below 43 N*m, its links 3.9 cm above the table.
# ES1 under C3 (the conflict resolver) carried by the simulated UR5, mounted 20 cm behind the
# task origin as in es1-c2-ur5.yaml. The resolver's workspace circle stays where the
# cartesian file has it, around the task origin (`workspace_centre`), rather than around the
# arm's base: S3 centres it on its robot's base, which in es1-c3.yaml is the origin, and a
# UR5 based at the origin would work next to its own shoulder singularity.
include: es1-c3.yaml
scenario: es1-c3-ur5
description: "ES1 under C3 (conflict resolver) carried by a simulated UR5: joints, torque limits, DLS IK"
partners:
  robot:
    model: ur5
    base: [-0.20 m, 0, 0]
    controller: { kind: conflict-resolver, workspace_centre: [0, 0, 0] }
properties:
  - { name: bounded-force, formula: "always norm(robot.wrench.force) <= 40 N" }
  - { name: collision-free, formula: "always clearance(object) > 0 m" }
  - { name: parks-at-B, formula: "eventually[0 s, 13 s] (always[0 s, 2 s] dist(object, B) < 3 cm)" }
  - { name: within-joint-limits, formula: "always robot.limits.margin > 0.05" }
  - { name: shoulder-within-rating, formula: "always abs(robot.joints.tau.j2) < 150 N*m" }
  - { name: arm-clear, formula: "always robot.clearance > 0 m" }
