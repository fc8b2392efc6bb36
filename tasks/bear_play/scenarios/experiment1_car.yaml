# Experiment 1 with the toy car (Section V.2.A, "in the same manner as a ball", Fig. 8): the
# human waves one hand (WO); the bear tries Pu and Gr on the car, gets positive feedback for the
# push and negative for the grasp, is confused and asks; the human pushes the car (Pu): the
# bear infers "push the car" and pushes it, and the human confirms with HI(Pu). The learned
# HBKN(toy car) has the CBKL [WO, Pu] of experiment 2.
task: bear_play
name: experiment1_car
description: Experiment 1, the toy car - WO, trials Pu/Gr, Pu, HI(Pu).
participant: experimenter
seed: 12
trials:
  - name: toy car
    objects: [toy_car]
    steps: [WO, "Pos(Pu)", "Neg(Gr)", Pu, "HI(Pu)"]
    expect:
      recognised: [WO, Pu]
      object: toy_car
      intention: Pu
      confirmed: true
      bear: [Pu, Gr, ask, Pu]
