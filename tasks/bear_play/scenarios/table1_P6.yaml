# Table 1, participant P6: (a) the ball, (b) the toy car, (c) both objects (push the car).
# Written by tools/make_bear_scenarios.py from testbed/hbkn/table1.json; run with `testbed hbkn scenario`.
task: bear_play
name: table1_P6
description: 'Table 1, participant P6: (a) the ball, (b) the toy car, (c) both objects (push the car).'
participant: P6
seed: 150
trials:
- name: P6 (a) ball
  objects:
  - ball
  steps:
  - Tch
  - Gr
  - Re
  - HI(Re)
  expect:
    recognised:
    - Tch
    - Gr
    - Re
    object: ball
    intention: Re
    confirmed: true
- name: P6 (b) toy car
  objects:
  - toy_car
  steps:
  - WB
  - Neg(Pu)
  - Neg(Gr)
  - Tch
  - Pu
  - HI(Pu)
  expect:
    recognised:
    - WB
    - Tch
    - Pu
    object: toy_car
    intention: Pu
    confirmed: true
- name: P6 (c) both objects
  objects:
  - ball
  - toy_car
  steps:
  - Tch toy_car
  - Pu toy_car
  expect:
    recognised:
    - Tch
    - Pu
    object: toy_car
    intention: Pu
