# yaml-language-server: $schema=../../dyad.schema.json
# expect: outcome=holds
# why: measured: trial 6 is the planner (no model yet); from trial 7 the learner's force, turned onto the planner's frontier only where it opposes the plan: u_D falls from 6.4 N to 0.5 N by trial 10.
# S0 condition e): MCDM fusion of planning and learning. Layout in _maze.yaml.
scenario: maze-mcdm
description: "S0 maze, condition e): MCDM fusion of planning and learning"
include: [_maze.yaml]
partners:
  robot:
    controller: { kind: mcdm, sng: { goal: G } }
properties: # the fragment's three, and the plan's own path (a list replaces the included one)
  - { name: bounded-force, formula: "always norm(robot.command) <= 30 N" }
  - { name: collision-free, formula: "always clearance(object) > 0 m" }
  - { name: reaches-goal, formula: "eventually[0 s, 28 s] dist(object, G) < 3 cm" }
  - { name: sng-path-clear, formula: "always robot.sng.path_clearance > 0 m" }
