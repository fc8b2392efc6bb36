# The arm sorts a cube for the human (approved in the browser): the green cube it puts on its
# spot counts like one the human put there, and the suggestion moves on to blue.
task: cube_sorting
seed: 11
description: The human sorts red, the arm sorts green, the human sorts blue.
steps:
  - expect: sort red
  - human: sort red
    expect: sort green
  - robot: sort green
    expect: sort blue
  - human: sort blue
    expect: stop
