# Table 1, participant P1: (a) the ball, (b) the toy car, (c) both objects (push the ball).
# Written by tools/make_bear_scenarios.py from testbed/hbkn/table1.json; run with `testbed hbkn scenario`.
task: bear_play
name: table1_P1
description: 'Table 1, participant P1: (a) the ball, (b) the toy car, (c) both objects (push the ball).'
participant: P1
seed: 100
trials:
- name: P1 (a) ball
  objects:
  - ball
  steps:
  - Pu
  - HI(Pu)
  expect:
    recognised:
    - Pu
    object: ball
    intention: Pu
    confirmed: true
- name: P1 (b) toy car
  objects:
  - toy_car
  steps:
  - Gr
  - Th
  - HI(Th)
  expect:
    recognised:
    - Gr
    - Th
    object: toy_car
    intention: Th
    confirmed: true
- name: P1 (c) both objects
  objects:
  - ball
  - toy_car
  steps:
  - WB ball
  - WB ball
  - Pu ball
  expect:
    recognised:
    - WB
    - WB
    - Pu
    object: ball
    intention: Pu
