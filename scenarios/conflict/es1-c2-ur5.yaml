# yaml-language-server: $schema=../../dyad.schema.json
# expect: outcome=holds
# why: human and APF agree on B.
# The same as es1-c2.yaml with the robot a simulated UR5 (multibody, DLS IK, rated torques)
# mounted 20 cm behind the task's origin, so the grasp is 35 cm in front of its base.
# S3 experimental scenario ES1 under condition C2: harmony: the human and the robot both head for B.
#
# S3's target layout (its Figure 5) is not in the paper's text, so Dyad fixes one
# [DECISION]: the robot base is at the origin, the virtual task circle of the target
# estimator has radius 0.5 m around it, the object starts at S = (0.30, 0) m inside the
# circle, and targets lie on lines through S: B and E on the circle (+y and -y), C and F
# halfway (parking short), A and D past the circle (parking long). E differs from B in y
# only, as S3 describes ES2. The object (S3: 30 x 25 x 10 cm plexiglass box, 2.5 kg) is
# carried 5 cm above the table.
scenario: es1-c2-ur5
description: "ES1 (harmony: the human and the robot both head for B) under C2 fixed-target APF toward B, carried by a simulated UR5"
seed: 12
duration: 15 s
rate: 1 kHz
environment:
  gravity: [0, 0, -9.81 m/s^2]
  obstacles:
    - { name: table, box: [1.2 m, 1.4 m, 0.05 m], at: [0.35 m, 0, -0.025 m] }
  targets:
    A: [0.30 m, 0.55 m, 0.10 m]
    B: [0.30 m, 0.40 m, 0.10 m]
    C: [0.30 m, 0.20 m, 0.10 m]
    D: [0.30 m, -0.55 m, 0.10 m]
    E: [0.30 m, -0.40 m, 0.10 m]
    F: [0.30 m, -0.20 m, 0.10 m]
object: { box: [0.30 m, 0.25 m, 0.10 m], mass: 2.5 kg, at: [0.30 m, 0, 0.10 m] }
partners:
  human:
    model: intent-driven
    grasp: [0.15 m, 0, 0]
    stiffness: uniform(150 N/m, 400 N/m)
    reaction_delay: uniform(100 ms, 300 ms)
    speed: uniform(0.08 m/s, 0.15 m/s)
    intent:
      - { at: 0 s, goal: B }
  robot:
    model: ur5
    base: [-0.20 m, 0, 0]
    grasp: [-0.15 m, 0, 0]
    sensor_rate: 125 Hz
    controller: { kind: apf, target: B }
assume:
  - { name: human-force-sane, formula: "always norm(human.force) <= 60 N" }
properties:
  - { name: bounded-force, formula: "always norm(robot.wrench.force) <= 40 N" }
  - { name: collision-free, formula: "always clearance(object) > 0 m" }
  - { name: parks-at-B, formula: "eventually[0 s, 13 s] (always[0 s, 2 s] dist(object, B) < 3 cm)" }
  - { name: within-joint-limits, formula: "always robot.limits.margin > 0.05" }
  - { name: shoulder-within-rating, formula: "always abs(robot.joints.tau.j2) < 150 N*m" }
  - { name: arm-clear, formula: "always robot.clearance > 0 m" }
