# yaml-language-server: $schema=../../dyad.schema.json
# expect: outcome=holds
# why: with the partner gone F_e falls to the load's own weight and inertia, so the end effector settles onto the attractor (moving in by the 2 cm the press had held it back) and follows the learned path to T instead of pushing on.
# S2 §V-B, test 3: the partner lets go of the load mid-transport (at 5 s). Otherwise as
# s2-reproduce.yaml.
# The layout [DECISION: S2 gives none]: the WAM's base frame (its J1 axis) at
# (-0.25, 0, 0) m, 60 cm behind the table's near edge; the load, a 30 x 25 x 10 cm box of 1 kg (S2 gives no size or
# mass; at 2 kg its weight's moment saturates the WAM's 5 N·m wrist joints), carried 25 cm
# above the table between the robot's grasp (-x side) and the partner's (+x side), who press
# along x; carries run along y. The F/T sensor reads at 1 kHz [DECISION: S2 names no rate; S2
# eq. 2 reads F_e every tick of the 1 kHz loop; at S3's 125 Hz the nominal verdicts are the
# same].
scenario: s2-release
description: "S2 test 3: the partner lets go mid-transport"
seed: 13
duration: 11 s
rate: 1 kHz
environment:
  gravity: [0, 0, -9.81 m/s^2]
  obstacles:
    - { name: table, box: [0.8 m, 1.4 m, 0.05 m], at: [0.75 m, 0, -0.025 m] }
  targets:
    S: [0.47 m, -0.22 m, 0.25 m]
    T: [0.43 m, 0.18 m, 0.25 m]
object: { box: [0.30 m, 0.25 m, 0.10 m], mass: 1.0 kg, at: [0.47 m, -0.22 m, 0.25 m] }
partners:
  human:
    model: intent-driven
    grasp: [0.15 m, 0, 0]
    squeeze: 10 N
    speed: 0.05 m/s
    intent:
      - { at: 1 s, goal: T }
      - { at: 5 s, release: true }
  robot:
    model: wam
    base: [-0.25 m, 0, 0]
    grasp: [-0.15 m, 0, 0]
    sensor_rate: 1 kHz
    controller: { kind: tp-gmm-attractor, model: s2.tpgmm, start: S, target: T }
properties:
  # After the release the end effector stays with the attractor — inside the demonstrations'
  # region plus the controller's steady-state offset (F_e → 0, so the offset is the load's
  # weight over K^P in z, none across) — rather than pushing on.
  - { name: bounded-after-release, formula: "always[6 s, 11 s] (abs(robot.ee.pose.x - robot.tpgmm.attractor.x) < 2 cm and abs(robot.ee.pose.y - robot.tpgmm.attractor.y) < 2 cm)" }
  # The release fires at 5 s and takes the partner's 0.15 s reaction.
  - { name: no-push-after-release, formula: "always[5.5 s, 11 s] robot.load_force < 2 N" }
  - { name: reaches-T, formula: "eventually[0 s, 10.5 s] (always[0 s, 0.5 s] dist(object, T) < 3 cm)" }
  - { name: bounded-force, formula: "always norm(robot.wrench.force) <= 40 N" }
  - { name: arm-clear, formula: "always robot.clearance > 0 m" }
