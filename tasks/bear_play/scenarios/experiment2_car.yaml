# Experiment 2, second case (Section V.2.B, Figs. 9(c')-(e') and 10): as in the first case the
# bear is confused about the object and asks; the human pushes the toy car (Pu); Pu is only in
# the car's CBKL: the bear infers the toy car and "push the car", and pushes it.
task: bear_play
name: experiment2_car
description: Experiment 2, case 2 - both objects, the human pushes, the bear pushes the car.
participant: experimenter
seed: 22
learned:
  ball: "Po, Pos(Tch), Neg(Pu), Neg(Gr), WB, Th, HI(Th)"
  toy_car: "WO, Pos(Pu), Neg(Gr), Pu, HI(Pu)"
trials:
  - name: both objects, Pu
    objects: [ball, toy_car]
    steps: ["Pu toy_car"]
    expect:
      recognised: [Pu]
      object: toy_car
      intention: Pu
      bear: [ask, Pu]
