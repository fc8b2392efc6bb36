# The IRL paper's coffee task 3 (Fig. 8), done as demonstrated: the suggestion leads each step.
task: coffee_making
seed: 2
description: Coffee powder, then water (task 3), every step as the plan has it.
steps:
  - expect: grasp cup
  - human: grasp cup
    expect: place cup
  - human: place cup
    expect: grasp spoon
  - human: grasp spoon
    expect: spoon up coffee
  - human: spoon up coffee
    expect: place spoon
  - human: place spoon
    expect: grasp pot
  - human: grasp pot
    expect: pour water
  - human: pour water
    expect: place pot
  - human: place pot
    expect: stop
