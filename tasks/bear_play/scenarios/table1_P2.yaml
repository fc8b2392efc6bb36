# Table 1, participant P2: (a) the ball, (b) the toy car, (c) both objects (throw the ball).
# Written by tools/make_bear_scenarios.py from testbed/hbkn/table1.json; run with `testbed hbkn scenario`.
task: bear_play
name: table1_P2
description: 'Table 1, participant P2: (a) the ball, (b) the toy car, (c) both objects (throw the ball).'
participant: P2
seed: 110
trials:
- name: P2 (a) ball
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
- name: P2 (b) toy car (1st trial)
  objects:
  - toy_car
  steps:
  - Tch
  - Pu
  expect:
    recognised:
    - Tch
    - Pu
    object: toy_car
    intention: Pu
    confirmed: false
- name: P2 (b) toy car (2nd trial)
  objects:
  - toy_car
  steps:
  - Tch
  - Gr
  - HI(Gr)
  expect:
    recognised:
    - Tch
    - Gr
    object: toy_car
    intention: Gr
    confirmed: true
- name: P2 (c) both objects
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
