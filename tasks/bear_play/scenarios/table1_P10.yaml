# Table 1, participant P10: (a) the ball, (b) the toy car, (c) both objects (throw the ball).
# Written by tools/make_bear_scenarios.py from testbed/hbkn/table1.json; run with `testbed hbkn scenario`.
task: bear_play
name: table1_P10
description: 'Table 1, participant P10: (a) the ball, (b) the toy car, (c) both objects (throw the ball).'
participant: P10
seed: 190
trials:
- name: P10 (a) ball
  objects:
  - ball
  steps:
  - Po
  - Neg(Tch)
  - Neg(Pu)
  - Neg(Gr)
  - Po
  - WB
  - Tch
  - Th
  - HI(Th)
  expect:
    recognised:
    - Po
    - Po
    - WB
    - Tch
    - Th
    object: ball
    intention: Th
    confirmed: true
- name: P10 (b) toy car
  objects:
  - toy_car
  steps:
  - Pu
  - HI(Pu)
  expect:
    recognised:
    - Pu
    object: toy_car
    intention: Pu
    confirmed: true
- name: P10 (c) both objects
  objects:
  - ball
  - toy_car
  steps:
  - Po ball
  - Th ball
  expect:
    recognised:
    - Po
    - Th
    object: ball
    intention: Th
