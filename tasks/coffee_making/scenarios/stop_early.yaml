# Stopping early: the cup is in place and the human rests (the stop of Table 1, the open
# hand at rest). The model reminds them of the next step, as a correction.
task: coffee_making
seed: 6
description: Stopping after placing the cup; the model asks for the spoon.
steps:
  - human: grasp cup
  - human: place cup
    expect: grasp spoon
    correction: false
  - human: stop
    expect: grasp spoon
    correction: true
