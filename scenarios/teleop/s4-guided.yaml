# yaml-language-server: $schema=../../dyad.schema.json
# expect: outcome=holds
# why: S4's guided condition: the stylus guides along the intended cube's or tray's ProMP; the operator agrees with it.
scenario: s4-guided
description: "S4 guided condition: four cubes into two trays with intent-aware haptic guidance"
include: [_s4-scene.yaml]
seed: 1
teleop:
  guidance: { mode: guided, primitives: s4.promp }
