# Table 1, participant P3: (a) the ball, (b) the toy car, (c) both objects (push the ball).
# Written by tools/make_bear_scenarios.py from testbed/hbkn/table1.json; run with `testbed hbkn scenario`.
task: bear_play
name: table1_P3
description: 'Table 1, participant P3: (a) the ball, (b) the toy car, (c) both objects (push the ball).'
participant: P3
seed: 120
trials:
- name: P3 (a) ball
  objects:
  - ball
  steps:
  - Tch
  - Tch
  - Pu
  - Pu
  - HI(Pu)
  expect:
    recognised:
    - Tch
    - Tch
    - Pu
    - Pu
    object: ball
    intention: Pu
    confirmed: true
- name: P3 (b) toy car
  objects:
  - toy_car
  steps:
  - Tch
  - Re
  - HI(Re)
  expect:
    recognised:
    - Tch
    - Re
    object: toy_car
    intention: Re
    confirmed: true
- name: P3 (c) both objects
  objects:
  - ball
  - toy_car
  steps:
  - Pu ball
  expect:
    recognised:
    - Pu
    object: ball
    intention: Pu
