# Table 1, participant P5: (a) the ball, (b) the toy car, (c) both objects (throw the ball).
# Written by tools/make_bear_scenarios.py from testbed/hbkn/table1.json; run with `testbed hbkn scenario`.
task: bear_play
name: table1_P5
description: 'Table 1, participant P5: (a) the ball, (b) the toy car, (c) both objects (throw the ball).'
participant: P5
seed: 140
trials:
- name: P5 (a) ball
  objects:
  - ball
  steps:
  - Tch
  - Gr
  - Th
  - HI(Th)
  expect:
    recognised:
    - Tch
    - Gr
    - Th
    object: ball
    intention: Th
    confirmed: true
- name: P5 (b) toy car
  objects:
  - toy_car
  steps:
  - Gr
  - Pu
  - HI(Pu)
  expect:
    recognised:
    - Gr
    - Pu
    object: toy_car
    intention: Pu
    confirmed: true
- name: P5 (c) both objects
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
