# yaml-language-server: $schema=../../dyad.schema.json
# expect: outcome=violated parks-at-E=violated conflict-latency=violated
# why: as on the UR5 and the Cartesian robot: the fixed-target APF keeps pulling toward B with 10 N and never yields, so the human, a spring toward its reference, stops short of E by F_ATT/K (about 3.6 cm at the nominal 275 N/m). The platform's base carries the motion: it follows the box 0.36 m sideways while the arms hold their posture (joint margin ≥ 0.43).
# The same as es2-c2.yaml with the robot S0's mobile manipulator (`mobile-2x7`: an omnidirectional
# base and two 7-DoF arms holding the box together through a grasp bar), its base 0.65 m behind and
# 0.5 m below the task's origin (the table is the floor's furniture, the chassis stands beside it).
# S3 experimental scenario ES2 under condition C2: direction conflict: 25 cm short of B the human turns toward E.
#
# S3's target layout (its Figure 5) is not in the paper's text, so Dyad fixes one
# [DECISION]: the robot base is at the origin, the virtual task circle of the target
# estimator has radius 0.5 m around it, the object starts at S = (0.30, 0) m inside the
# circle, and targets lie on lines through S: B and E on the circle (+y and -y), C and F
# halfway (parking short), A and D past the circle (parking long). E differs from B in y
# only, as S3 describes ES2. The object (S3: 30 x 25 x 10 cm plexiglass box, 2.5 kg) is
# carried 5 cm above the table.
scenario: es2-c2-mobile
description: "ES2 under C2 (fixed-target APF toward B) carried by S0's mobile manipulator: a 17-joint base and two arms"
seed: 22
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
      - { when: "dist(object, B) < 25 cm", goal: E }
  robot:
    model: mobile-2x7
    base: [-0.65 m, 0, -0.50 m]
    grasp: [-0.15 m, 0, 0]
    sensor_rate: 125 Hz
    controller: { kind: apf, target: B }
assume:
  - { name: human-force-sane, formula: "always norm(human.force) <= 60 N" }
  - { name: human-changes-mind, formula: "eventually human.intent_changed" }
properties:
  - { name: bounded-force, formula: "always norm(robot.wrench.force) <= 40 N" }
  - { name: collision-free, formula: "always clearance(object) > 0 m" }
  - { name: parks-at-E, formula: "eventually[0 s, 13 s] (always[0 s, 2 s] dist(object, E) < 3 cm)" }
  - { name: conflict-latency, formula: "always (human.intent_changed -> eventually[0 s, 1.5 s] robot.role == follower)" }
  - { name: within-joint-limits, formula: "always robot.limits.margin > 0.05" }
  - { name: arm-clear, formula: "always robot.clearance > 0 m" }
