# The wrong step: the jug before the teapot. Milk goes only into tea, so the model has the human
# put the jug down (a correction, shown in yellow), then leads on: tea first, then the milk.
task: milk_tea
seed: 2
description: The jug taken first, put back, then tea and milk.
steps:
  - expect: grasp teapot
  - human: grasp jug
    expect: place jug
    correction: true
  - human: place jug
    expect: grasp teapot
    correction: false
  - human: grasp teapot
    expect: pour tea
  - human: pour tea
    expect: place teapot
  - human: place teapot
    expect: grasp jug
  - human: grasp jug
    expect: pour milk
  - human: pour milk
    expect: place jug
  - human: place jug
    expect: stop
