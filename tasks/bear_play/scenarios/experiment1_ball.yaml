# Experiment 1 with the ball (HBKN paper, Section V.2.A, Figs. 4-7): the ball appears in front
# of the bear, which creates its initial HBKN. The human points (Po); the bear tries Tch, Pu and
# Gr on the ball, getting positive feedback for the touch and negative for the others; with
# nothing left to try it is confused and asks (UL > U0); the human waves both hands (WB), still
# confused, it asks again; the human throws (Th): the bear infers "throw the ball to me",
# throws it, and the human confirms with HI(Th). The learned HBKN(ball) has the CBKL
# [Po, Tch, Gr, Th] of experiment 2.
task: bear_play
name: experiment1_ball
description: Experiment 1, the ball - Po, trials Tch/Pu/Gr, WB, Th, HI(Th).
participant: experimenter
seed: 11
trials:
  - name: ball
    objects: [ball]
    steps: [Po, "Pos(Tch)", "Neg(Pu)", "Neg(Gr)", WB, Th, "HI(Th)"]
    expect:
      recognised: [Po, WB, Th]
      object: ball
      intention: Th
      confirmed: true
      bear: [Tch, Pu, Gr, ask, ask, Th]
