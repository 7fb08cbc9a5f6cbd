# yaml-language-server: $schema=../../dyad.schema.json
# expect: outcome=holds
# why: yellow_1 is moved 7 cm while the operator reaches for it; its ProMP is conditioned again on where it now lies, and the guidance follows it.
scenario: s4-guided-moved
description: "S4 guided condition, the second cube moved by the experimenter mid-reach"
include: [_s4-scene.yaml]
seed: 1
teleop:
  guidance: { mode: guided, primitives: s4.promp }
  moves:
    - { at: 6.5 s, object: yellow_1, to: [0.60 m, -0.10 m, 0.02 m] }
