# Table 1, participant P7: (a) the ball, (b) the toy car, (c) both objects (release the car).
# Written by tools/make_bear_scenarios.py from testbed/hbkn/table1.json; run with `testbed hbkn scenario`.
task: bear_play
name: table1_P7
description: 'Table 1, participant P7: (a) the ball, (b) the toy car, (c) both objects (release the car).'
participant: P7
seed: 160
trials:
- name: P7 (a) ball
  objects:
  - ball
  steps:
  - WO
  - Neg(Pu)
  - Pos(Gr)
  - Gr
  - HI(Gr)
  expect:
    recognised:
    - WO
    - Gr
    object: ball
    intention: Gr
    confirmed: true
- name: P7 (b) toy car
  objects:
  - toy_car
  steps:
  - WB
  - Neg(Pu)
  - Pos(Gr)
  - Re
  - HI(Re)
  expect:
    recognised:
    - WB
    - Re
    object: toy_car
    intention: Re
    confirmed: true
- name: P7 (c) both objects
  objects:
  - ball
  - toy_car
  steps:
  - WB toy_car
  - Po toy_car
  - Gr toy_car
  - Re toy_car
  expect:
    recognised:
    - WB
    - Po
    - Gr
    - Re
    object: toy_car
    intention: Re
