# Table 1, participant P8: (a) the ball, (b) the toy car, (c) both objects (throw the ball).
# Written by tools/make_bear_scenarios.py from testbed/hbkn/table1.json; run with `testbed hbkn scenario`.
task: bear_play
name: table1_P8
description: 'Table 1, participant P8: (a) the ball, (b) the toy car, (c) both objects (throw the ball).'
participant: P8
seed: 170
trials:
- name: P8 (a) ball
  objects:
  - ball
  steps:
  - Gr
  - Th
  - HI(Th)
  expect:
    recognised:
    - Gr
    - Th
    object: ball
    intention: Th
    confirmed: true
- name: P8 (b) toy car
  objects:
  - toy_car
  steps:
  - WO
  - Neg(Pu)
  - Pos(Gr)
  - WB
  - Pu
  - HI(Pu)
  expect:
    recognised:
    - WO
    - WB
    - Pu
    object: toy_car
    intention: Pu
    confirmed: true
- name: P8 (c) both objects
  objects:
  - ball
  - toy_car
  steps:
  - Th ball
  expect:
    recognised:
    - Th
    object: ball
    intention: Th
