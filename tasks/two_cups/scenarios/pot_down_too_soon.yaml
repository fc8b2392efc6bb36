# The wrong step: the pot put down with the right cup still empty. The model says so (a
# correction) and has the human take the pot again for the right cup.
task: two_cups
seed: 3
description: The pot put down after one cup, taken again for the other.
steps:
  - expect: grasp pot
  - human: grasp pot
    expect: fill left
  - human: fill left
    expect: fill right
  - human: place pot
    expect: grasp pot
    correction: true
  - human: grasp pot
    expect: fill right
    correction: false
  - human: fill right
    expect: place pot
  - human: place pot
    expect: stop
