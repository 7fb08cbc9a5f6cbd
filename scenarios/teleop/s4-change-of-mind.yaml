# yaml-language-server: $schema=../../dyad.schema.json
# expect: outcome=violated guidance-lets-go=violated
# why: mid-reach for yellow_1 the operator turns to yellow_2; their velocity stays off the guidance's axis step, so the break rule never fires and the guidance holds toward yellow_1 for 1.04 s, then toward red_2 as the hand passes its path.
scenario: s4-change-of-mind
description: "S4 guided condition, the operator turning from one cube to another mid-reach"
include: [_s4-scene.yaml]
seed: 1
teleop:
  guidance: { mode: guided, primitives: s4.promp }
  changes:
    - { at: 6.5 s, object: yellow_2 }
