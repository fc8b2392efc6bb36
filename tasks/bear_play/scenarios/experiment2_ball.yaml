# Experiment 2, first case (Section V.2.B, Figs. 9(a)-(e) and 10): both the ball and the toy car
# appear; the bear loads the HBKNs learned in experiment 1 (CBKL [Po, Tch, Gr, Th] for the
# ball, [WO, Pu] for the car). Both IFs rise together, so it is confused about the object, UL
# rises and it asks. The human throws the ball (Th); Th is only in the ball's CBKL: the bear
# infers the ball and "throw the ball", and throws it to the human.
task: bear_play
name: experiment2_ball
description: Experiment 2, case 1 - both objects, the human throws, the bear throws the ball.
participant: experimenter
seed: 21
learned:
  ball: "Po, Pos(Tch), Neg(Pu), Neg(Gr), WB, Th, HI(Th)"
  toy_car: "WO, Pos(Pu), Neg(Gr), Pu, HI(Pu)"
trials:
  - name: both objects, Th
    objects: [ball, toy_car]
    steps: ["Th ball"]
    expect:
      recognised: [Th]
      object: ball
      intention: Th
      bear: [ask, Th]
