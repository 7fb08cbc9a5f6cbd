# yaml-language-server: $schema=../../dyad.schema.json
# expect: outcome=violated guidance-lets-go=violated
# why: the nominal change of mind holds the guidance against the operator as in s4-change-of-mind; `dyad check` explores when the operator turns, how stiff and fast they are and where the cubes lie.
scenario: s4-change-of-mind-family
description: "S4 guided: changes of mind over operators and layouts (does guidance ever hold against the operator beyond the break time?)"
# The layout: each cube anywhere within 1 cm of S4's scene's place for it (the list replaces
# the included one; the primitives are conditioned on where the cubes lie).
include: [_s4-scene.yaml]
seed: 1
teleop:
  guidance: { mode: guided, primitives: s4.promp }
  objects:
    - { name: red_1, colour: red, at: ["uniform(0.54 m, 0.56 m)", "uniform(-0.16 m, -0.14 m)", 0.02 m] }
    - { name: yellow_1, colour: yellow, at: ["uniform(0.54 m, 0.56 m)", "uniform(-0.06 m, -0.04 m)", 0.02 m] }
    - { name: red_2, colour: red, at: ["uniform(0.54 m, 0.56 m)", "uniform(0.04 m, 0.06 m)", 0.02 m] }
    - { name: yellow_2, colour: yellow, at: ["uniform(0.54 m, 0.56 m)", "uniform(0.14 m, 0.16 m)", 0.02 m] }
  operator:
    stiffness: uniform(200 N/m, 400 N/m)
    peak_speed: uniform(0.18 m/s, 0.32 m/s)
    yield_time: uniform(0.3 s, 1 s)
  changes:
    - { at: "uniform(5.6 s, 8 s)", object: yellow_2 }
