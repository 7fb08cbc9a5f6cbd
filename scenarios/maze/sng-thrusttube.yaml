# yaml-language-server: $schema=../../dyad.schema.json
# expect: outcome=holds
# why: as sng.yaml: the plan brakes the participant and agrees with the bottom route once the object is in it.
# S0 condition a) on the device S0 ran it on: the planar 2-DoF ThrustTube (two prismatic
# axes, 200 N each; strokes, masses and forces are [DECISION]s, see
# engine/robots/README.md), its frame at the maze's centre in the object's plane, instead
# of the free cartesian gripper. Layout in _maze.yaml.
scenario: maze-sng-thrusttube
description: "S0 maze, condition a): feedback planning (SNG) rendered by the 2-DoF ThrustTube device"
include: [_maze.yaml]
partners:
  robot:
    model: thrusttube-2dof
    base: [0.30 m, 0.225 m, 0.05 m]
    controller: { kind: sng, goal: G }
properties: # the fragment's three, the plan's own path, and the device's axes
  - { name: bounded-force, formula: "always norm(robot.command) <= 30 N" }
  - { name: collision-free, formula: "always clearance(object) > 0 m" }
  - { name: reaches-goal, formula: "eventually[0 s, 28 s] dist(object, G) < 3 cm" }
  - { name: sng-path-clear, formula: "always robot.sng.path_clearance > 0 m" }
  - { name: within-strokes, formula: "always robot.limits.margin > 0.05" }
  - { name: x-axis-force, formula: "always abs(robot.joints.tau.j1) < 200 N" }
