# yaml-language-server: $schema=../../dyad.schema.json
# expect: outcome=holds
# why: measured: the certainty gamma stays small (7-D Mahalanobis residuals), so the blend is mostly the planner; u_D falls from 6.4 N to 5.7 N over the five trials.
# S0 condition d): homotopy blending of planning and learning. Layout in _maze.yaml.
scenario: maze-homotopy
description: "S0 maze, condition d): homotopy blending of planning and learning"
include: [_maze.yaml]
partners:
  robot:
    controller: { kind: homotopy, sng: { goal: G } }
properties: # the fragment's three, and the plan's own path (a list replaces the included one)
  - { name: bounded-force, formula: "always norm(robot.command) <= 30 N" }
  - { name: collision-free, formula: "always clearance(object) > 0 m" }
  - { name: reaches-goal, formula: "eventually[0 s, 28 s] dist(object, G) < 3 cm" }
  - { name: sng-path-clear, formula: "always robot.sng.path_clearance > 0 m" }
