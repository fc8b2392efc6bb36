# Pouring water before the coffee powder: at state 3 the plan is the spoon; the human takes
# the pot, and the model asks to put it back (Table 3, task 3: "place pot" at state 4). The
# human pours anyway: the model still says to put the pot down.
task: coffee_making
seed: 4
description: The pot before the spoon, and water into the empty cup.
steps:
  - human: grasp cup
  - human: place cup
    expect: grasp spoon
  - human: grasp pot
    expect: place pot
    correction: true
  - human: pour water
    expect: place pot
    correction: true
  - human: place pot
    expect: stop
