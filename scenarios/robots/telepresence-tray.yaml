# yaml-language-server: $schema=../../dyad.schema.json
# expect: outcome=violated base-clear=violated reaches-door=violated
# why: the base trails its handle like a trailer and cuts inside the bend: its body passes the pillar 4 cm away (10 cm wanted) while the tray keeps 18 cm; and it turns the tray with its heading, 75° by the door, so the tray's centre ends 30 cm from DOOR although the person's hand went where it aimed (the person steers the hand, not the tray's yaw).
# A person leads S1's telepresence base across a room, the two carrying a tray between
# them: the base holds its side on a handle 0.30 m ahead of its wheel axle (a differential
# drive cannot move sideways, the handle can). At the corner the person turns left; the base
# has to turn with the path, and its heading, not a wrist, decides how the tray is held.
# [DECISION] S1 gives no co-manipulation task; the room, tray and speeds are Dyad's: walking
# at S1's observed approach speeds (0.3–0.5 m/s; S1 §4 reports a 0.45 m/s mean), a wall
# along the first leg and a pillar inside the bend. The admittance gain is raised from S3's
# tabletop 0.0167 to 0.05 (m/s)/N so that walking pace takes ~15 N, not ~45.
scenario: telepresence-tray
description: "A person leads a telepresence base around a corner, carrying a tray together"
seed: 7
duration: 20 s
rate: 1 kHz
environment:
  gravity: [0, 0, -9.81 m/s^2]
  obstacles:
    - { name: pillar, cylinder: { radius: 0.15 m, height: 2.5 m }, at: [2.0 m, 0.75 m, 1.25 m] }
    - { name: wall, box: [4.0 m, 0.1 m, 2.5 m], at: [1.0 m, -0.9 m, 1.25 m] }
  targets:
    CORNER: [2.6 m, 0, 0.9 m]
    DOOR: [2.6 m, 2.0 m, 0.9 m]
object: { box: [0.50 m, 0.35 m, 0.03 m], mass: 1.5 kg, at: [0.0, 0, 0.9 m] }
partners:
  human:
    model: intent-driven
    grasp: [0.25 m, 0, 0]
    stiffness: uniform(150 N/m, 400 N/m)
    reaction_delay: uniform(100 ms, 300 ms)
    speed: uniform(0.3 m/s, 0.5 m/s)
    intent:
      - { at: 0 s, goal: CORNER }
      - { when: "dist(object, CORNER) < 0.3 m", goal: DOOR }
  robot:
    model: telepresence
    base: [-1.0 m, 0, 0]
    grasp: [-0.25 m, 0, 0]
    sensor_rate: 125 Hz
    plant: { mode: admittance, gain: 0.05 m/(N*s) }
    controller: { kind: passive }
assume:
  - { name: human-force-sane, formula: "always norm(human.force) <= 60 N" }
properties:
  - { name: bounded-force, formula: "always norm(robot.wrench.force) <= 40 N" }
  - { name: base-clear, formula: "always robot.clearance > 0.10 m" }
  - { name: tray-clear, formula: "always clearance(object) > 0 m" }
  - { name: reaches-door, formula: "eventually dist(object, DOOR) < 10 cm" }
