# yaml-language-server: $schema=../../dyad.schema.json
# expect: outcome=holds
# why: measured: the planner brakes the participant to xdot_d = 0.025 m/s and pulls toward the top route at the start (u_D ~6.4 N, completion 22.7 s vs 22.05 s unassisted); the feedback plan agrees with the bottom route once the object is in it, so it stays collision-free.
# S0 condition a): assisted by the SNG feedback planner (S0 eq. 2). Layout in _maze.yaml.
scenario: maze-sng
description: "S0 maze, condition a): feedback planning (SNG)"
include: [_maze.yaml]
partners:
  robot:
    controller: { kind: sng, goal: G }
properties: # the fragment's three, and the plan's own path (a list replaces the included one)
  - { name: bounded-force, formula: "always norm(robot.command) <= 30 N" }
  - { name: collision-free, formula: "always clearance(object) > 0 m" }
  - { name: reaches-goal, formula: "eventually[0 s, 28 s] dist(object, G) < 3 cm" }
  - { name: sng-path-clear, formula: "always robot.sng.path_clearance > 0 m" }
