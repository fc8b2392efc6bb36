# The first cube is the wrong one: green on the empty area instead of blue.
task: cube_stacking
seed: 5
description: A wrong first cube (green), removed, then the demonstrated order.
steps:
  - expect: place blue
  - human: place green
    expect: remove green
    correction: true
  - human: remove green
    expect: place blue
  - human: place blue
    expect: place green
  - human: place green
    expect: place red
