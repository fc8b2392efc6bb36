# The arm carries out the suggested action (approved in the browser): a cube it places
# counts like one the human placed.
task: cube_stacking
seed: 11
description: The human places blue, the arm places green, the human finishes.
steps:
  - human: place blue
    expect: place green
  - robot: place green
    expect: place red
  - human: place red
    expect: stop
