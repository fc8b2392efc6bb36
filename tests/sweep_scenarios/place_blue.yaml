# A short scenario for the sweep tests and the backend benchmark: the first suggestion, and
# one cube placed (a few seconds of simulated scene).
task: cube_stacking
seed: 0
description: The first suggestion, then the blue cube placed.
steps:
  - expect: place blue
  - human: place blue
    expect: place green
