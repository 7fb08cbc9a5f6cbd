# yaml-language-server: $schema=../../dyad.schema.json
# expect: outcome=violated bounded-force=violated collision-free=violated reaches-goal=violated
# why: measured: the learner starts from the simulated plan over the top of the block; the participant goes under it, and the learner pulls back toward the plan's time-indexed path with up to 88 N (K_p x 0.3 m), into the block. After the participant's trials are added, one left-to-right HMM averages demonstrations on both sides of the block and its prediction runs through it (S0 excludes furcations), so no trial reaches the goal. S0 saw this as discomfort that fades with repetitions; the spring-like simulated participant cannot overpower the learner.
# S0 condition c): learning initialised with a simulated plan. Layout in _maze.yaml.
scenario: maze-plan-init
description: "S0 maze, condition c): learning initialised with a simulated plan"
include: [_maze.yaml]
partners:
  robot:
    controller: { kind: plan-init, sng: { goal: G } }
properties: # the fragment's three, and the plan's own path (a list replaces the included one)
  - { name: bounded-force, formula: "always norm(robot.command) <= 30 N" }
  - { name: collision-free, formula: "always clearance(object) > 0 m" }
  - { name: reaches-goal, formula: "eventually[0 s, 28 s] dist(object, G) < 3 cm" }
  - { name: sng-path-clear, formula: "always robot.sng.path_clearance > 0 m" }
