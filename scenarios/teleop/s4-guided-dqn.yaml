# yaml-language-server: $schema=../../dyad.schema.json
# expect: outcome=violated arm-clear-of-table=violated
# why: S4's guided condition with the trained DQN (s4.intent, 55-59 % agreement with the oracle on held-out positions, 74 % in this run) as the intent engine; at 8.875 s the fingertips are 2.5 mm below the table top: the mapped target is kept 2 mm above it, the arm's tracking carries the gripper below.
scenario: s4-guided-dqn
description: "S4 guided condition, intents from the trained DQN (s4.intent)"
include: [_s4-scene.yaml]
seed: 1
teleop:
  guidance: { mode: guided, primitives: s4.promp, intent: s4.intent }
