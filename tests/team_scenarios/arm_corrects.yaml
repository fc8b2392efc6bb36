# The human places the wrong cube; the arm carries out the suggested correction (a step of the
# team): the next suggestion is the plan again, not a correction.
task: cube_stacking
seed: 5
steps:
  - expect: place blue
  - human: place green
    expect: remove green
    correction: true
  - robot: remove green
    expect: place blue
    correction: false
  - human: place blue
    expect: place green
    correction: false
