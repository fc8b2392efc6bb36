# The main job's script (`testbed run`): coffee making as the IRL paper's task 3 (powder, then
# water), then the cubes with the wrong step of its Fig. 10 (red before green), corrected.
task: tabletop
seed: 0
description: Coffee (task 3) then cube stacking with one wrong step.
steps:
  - human: grasp cup
  - human: place cup
  - human: grasp spoon
  - human: spoon up coffee
  - human: place spoon
  - human: grasp pot
  - human: pour water
  - human: place pot
  - human: stop
  - human: place blue
  - human: place red
  - human: remove red
  - human: place green
  - human: place red
  - human: stop
