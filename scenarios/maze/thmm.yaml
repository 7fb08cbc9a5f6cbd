# yaml-language-server: $schema=../../dyad.schema.json
# expect: outcome=holds
# why: measured: trial 6 is unassisted (no model yet); from trial 7 the learner reproduces the participant's own path (x_RMS < 1 mm, u_D ~0.15 N).
# S0 condition b): learning from demonstration (tHMM). Layout in _maze.yaml.
scenario: maze-thmm
description: "S0 maze, condition b): learning from demonstration (tHMM)"
include: [_maze.yaml]
partners:
  robot:
    controller: { kind: thmm }
