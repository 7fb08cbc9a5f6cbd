scenario: x
duration: 10 s
environment:
  targets: { B: [0.3, 0.4, 0.1], E: [0.3, -0.4, 0.1] }
object: { box: [0.3 m, 0.25 m, 0.1 m], mass: 2.5 kg, at: [0.3, 0, 0.1] }
partners:
  human:
    model: intent-driven
    grasp: [0.15, 0, 0]
    intent:
      - { at: 0 s, goal: B, squeeze: 5 N }
  robot:
    model: cartesian
    grasp: [-0.15, 0, 0]
    controller: { kind: passive }
properties:
  - { name: f, formula: "always norm(robot.wrench.force) <= 40 N" }
