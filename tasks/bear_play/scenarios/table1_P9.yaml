# Table 1, participant P9: (a) the ball, (b) the toy car, (c) both objects (push the car).
# Written by tools/make_bear_scenarios.py from testbed/hbkn/table1.json; run with `testbed hbkn scenario`.
task: bear_play
name: table1_P9
description: 'Table 1, participant P9: (a) the ball, (b) the toy car, (c) both objects (push the car).'
participant: P9
seed: 180
trials:
- name: P9 (a) ball
  objects:
  - ball
  steps:
  - Th
  - HI(Th)
  expect:
    recognised:
    - Th
    object: ball
    intention: Th
    confirmed: true
- name: P9 (b) toy car
  objects:
  - toy_car
  steps:
  - Po
  - Neg(Tch)
  - Neg(Pu)
  - Pos(Gr)
  - Pu
  - HI(Pu)
  expect:
    recognised:
    - Po
    - Pu
    object: toy_car
    intention: Pu
    confirmed: true
- name: P9 (c) both objects
  objects:
  - ball
  - toy_car
  steps:
  - Po toy_car
  - Pu toy_car
  expect:
    recognised:
    - Po
    - Pu
    object: toy_car
    intention: Pu
