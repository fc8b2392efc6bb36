# The IRL paper's Fig. 10: the human stacks blue, then wrongly red; the model says to remove
# red (a correction, shown in yellow), then leads on to green, red and stop.
task: cube_stacking
seed: 3
description: Fig. 10 (a)-(f), the wrong red cube corrected.
steps:
  - expect: place blue
  - human: place blue
    expect: place green
    correction: false
  - human: place red
    expect: remove red
    correction: true
  - human: remove red
    expect: place green
    correction: false
  - human: place green
    expect: place red
  - human: place red
    expect: stop
