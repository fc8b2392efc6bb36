# Table 1, participant P4: (a) the ball, (b) the toy car, (c) both objects (throw the ball).
# Written by tools/make_bear_scenarios.py from testbed/hbkn/table1.json; run with `testbed hbkn scenario`.
task: bear_play
name: table1_P4
description: 'Table 1, participant P4: (a) the ball, (b) the toy car, (c) both objects (throw the ball).'
participant: P4
seed: 130
trials:
- name: P4 (a) ball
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
- name: P4 (b) toy car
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
- name: P4 (c) both objects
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
