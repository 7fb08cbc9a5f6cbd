# yaml-language-server: $schema=../../dyad.schema.json
# expect: outcome=violated within-reach=violated reaches-far=violated collision-free=violated
# why: the human leads the box toward a target 1.35 m from the UR5's base, past its 0.85 m reach; the stretched arm's damped least squares trades height for reach (the flange sinks 6 cm, the box touches the table, the arm's links stay 3 mm clear of it), the grasp spring reaches its 150 N limit, and the reachability property fails — the run itself completes.
# A passive UR5 follower asked to go where it cannot: the reachability check of the
# articulated robots issue. Same table and box as S3's scenarios; the robot's base is at the
# origin, the box starts 30 cm in front of it, and the human's only goal, FAR, is 1.2 m out.
scenario: out-of-reach-ur5
description: "A passive UR5 follower led toward a target outside its reach: the reachability property fails, the run does not crash"
seed: 5
duration: 12 s
rate: 1 kHz
environment:
  gravity: [0, 0, -9.81 m/s^2]
  obstacles:
    - { name: table, box: [2.0 m, 1.4 m, 0.05 m], at: [0.7 m, 0, -0.025 m] }
  targets:
    FAR: [1.35 m, 0, 0.10 m]
object: { box: [0.30 m, 0.25 m, 0.10 m], mass: 2.5 kg, at: [0.45 m, 0, 0.10 m] }
partners:
  human:
    model: intent-driven
    grasp: [0.15 m, 0, 0]
    stiffness: uniform(150 N/m, 400 N/m)
    reaction_delay: uniform(100 ms, 300 ms)
    speed: uniform(0.08 m/s, 0.15 m/s)
    intent:
      - { at: 0 s, goal: FAR }
  robot:
    model: ur5
    grasp: [-0.15 m, 0, 0]
    sensor_rate: 125 Hz
    controller: { kind: passive }
assume:
  - { name: human-force-sane, formula: "always norm(human.force) <= 60 N" }
properties:
  - { name: within-reach, formula: "always robot.limits.margin > 0.02" }
  - { name: reaches-far, formula: "eventually dist(object, FAR) < 5 cm" }
  - { name: collision-free, formula: "always clearance(object) > 0 m" }
  - { name: arm-clear, formula: "always robot.clearance > 0 m" }
