# yaml-language-server: $schema=../../dyad.schema.json
# expect: outcome=violated guidance-lets-go=violated
# why: the study family's nominal operator (every range's midpoint) sorts the four cubes under guidance, but reaching for red_1 past yellow_1 the guidance pulls toward yellow_1 for 0.305 s (1.323-1.628 s), 4 ms beyond the break time plus a tick.
#
# S4's user study (§IV) in simulation: `dyad report teleop` draws one operator per subject
# from these ranges and runs them under both conditions (it sets `guidance.mode`), three
# trials each. The ranges were fixed in this file's first commit, before the study was run
# [DECISION each; their centres are docs/human-models.md §9's values]: hand stiffness over
# the hundreds of N/m Mussa-Ivaldi, Hogan & Bizzi (1985) measured, damping over the few to
# tens of N·s/m of Tsuji et al. (1995), and ±30–50 % about the other defaults.
scenario: s4-study
description: "S4's study: simulated operators sorting four cubes, manual and guided"
include: [_s4-scene.yaml]
seed: 100
teleop:
  guidance: { mode: guided, primitives: s4.promp }
  operator:
    stiffness: uniform(200 N/m, 400 N/m)
    damping: uniform(3 N*s/m, 7 N*s/m)
    peak_speed: uniform(0.18 m/s, 0.32 m/s)
    perception_lateral: uniform(5 mm, 11 mm)
    perception_height: uniform(8 mm, 16 mm)
    dwell: uniform(0.2 s, 0.4 s)
    yield_time: uniform(0.3 s, 0.7 s)
