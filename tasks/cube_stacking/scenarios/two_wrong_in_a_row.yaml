# Two wrong cubes in a row: red, then green on top of it, before any blue. The model has the
# human undo both, top first.
task: cube_stacking
seed: 7
description: Two wrong cubes in a row (red, then green), undone top first.
steps:
  - human: place red
    expect: remove red
    correction: true
  - human: place green
    expect: remove green
    correction: true
  - human: remove green
    expect: remove red
  - human: remove red
    expect: place blue
