# yaml-language-server: $schema=../../dyad.schema.json
# expect: outcome=holds
# why: the simulated teacher carries the load with the partner, both pressing 9 N: the press stays in the band and the arm clear of the table.
# S2 §V-A, demonstration 3 of 5: the gravity-compensated WAM is guided by a teacher (the
# `demonstrator`) from the start frame S to the target frame T while a partner carries the
# other side; both press the load's sides. `dyad train tp-gmm --demos DIR`
# learns from the five recordings (record each with `dyad run FILE --record DIR/NAME.mcap`).
# The layout [DECISION: S2 gives none]: the WAM's base frame (its J1 axis) at
# (-0.25, 0, 0) m, 60 cm behind the table's near edge; the load, a 30 x 25 x 10 cm box of 1 kg (S2 gives no size or
# mass; at 2 kg its weight's moment saturates the WAM's 5 N·m wrist joints), carried 25 cm
# above the table between the robot's grasp (-x side) and the partner's (+x side), who press
# along x; carries run along y. The F/T sensor reads at 1 kHz [DECISION: S2 names no rate; S2
# eq. 2 reads F_e every tick of the 1 kHz loop; at S3's 125 Hz the nominal verdicts are the
# same].
scenario: s2-demo-3
description: "S2 demonstration 3: a teacher guides the WAM from S to T, pressing 9 N, lifting 4 cm"
seed: 3
duration: 11 s
rate: 1 kHz
environment:
  gravity: [0, 0, -9.81 m/s^2]
  obstacles:
    - { name: table, box: [0.8 m, 1.4 m, 0.05 m], at: [0.75 m, 0, -0.025 m] }
  targets:
    S: [0.50 m, -0.15 m, 0.25 m]
    T: [0.40 m, 0.30 m, 0.25 m]
object: { box: [0.30 m, 0.25 m, 0.10 m], mass: 1.0 kg, at: [0.50 m, -0.15 m, 0.25 m] }
partners:
  human:
    model: intent-driven
    grasp: [0.15 m, 0, 0]
    squeeze: 9 N
    speed: 0.0512 m/s
    intent:
      - { at: 1 s, goal: T }
  robot:
    model: wam
    base: [-0.25 m, 0, 0]
    grasp: [-0.15 m, 0, 0]
    sensor_rate: 1 kHz
    controller: { kind: demonstrator, start: S, target: T, duration: 9 s, squeeze: 9 N, lift: 4 cm }
properties:
  - { name: press-in-band, formula: "always[0.5 s, 11 s] (robot.load_force > 5 N and robot.load_force < 15 N)" }
  - { name: bounded-force, formula: "always norm(robot.wrench.force) <= 40 N" }
  - { name: arm-clear, formula: "always robot.clearance > 0 m" }
