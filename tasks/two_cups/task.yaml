# Two cups of water: one pot, two cups standing side by side, each cup's content a feature of
# the model. Putting the pot down with one cup still empty is the wrong step the model corrects.
name: two_cups
description: Fill both cups from the pot, the left one first.
table: {model: table.urdf, size: [1.6, 1.0], height: 0.75}
areas:
  inside: {min: [-0.20, -0.26], max: [0.20, 0.06]}
  outside: {min: [-0.80, -0.50], max: [0.80, 0.50]}
camera: {target: [0.0, 0.0], distance: 1.6, fov: 53, width: 256, height: 256, rate_hz: 10}
substances:
  water: {colour: [0.55, 0.76, 0.96], form: liquid}
props:
  - {name: pot, model: pot.urdf, position: [-0.56, -0.20], yaw: 90, supplies: water}
  - {name: left_cup, model: cup.urdf, position: [-0.12, -0.12], content: empty}
  - {name: right_cup, model: cup.urdf, position: [0.10, -0.12], colour: [0.85, 0.45, 0.10], content: empty}

actions:
  - {name: grasp pot, motion: grasp, target: pot, gesture: GripTrans, says: grasp the pot,
     when: {hand: free}, then: {hand: pot}}
  - {name: fill left, motion: pour, target: pot, into: left_cup, gesture: GripTrans, says: fill the left cup,
     when: {hand: pot, left: empty}, then: {left: water}}
  - {name: fill right, motion: pour, target: pot, into: right_cup, gesture: GripTrans, says: fill the right cup,
     when: {hand: pot, right: empty}, then: {right: water}}
  - {name: place pot, motion: place, target: pot, to: home, gesture: GripTrans, says: put the pot down,
     when: {hand: pot}, then: {hand: free}}
  - {name: stop, motion: stop, says: "stop: both cups are full", when: {hand: free}}

model:
  description: Two containers, each read by perception; the left filled first.
  features:
    left: {kind: content, of: left_cup, values: [empty, water]}
    right: {kind: content, of: right_cup, values: [empty, water]}
    hand: {kind: holds, values: [pot]}
  goal: {left: water, right: water, hand: free}
  learning: {trials: 40}           # recorded demonstrations: 40 trials of the one demonstrated task
  demonstrations:
    - name: left_then_right
      description: one pour into each cup, the left one first
      plan: [grasp pot, fill left, fill right, place pot, stop]
      imperfections:
        - {name: put the pot down between the cups and take it again, at: {left: water, right: empty, hand: pot},
           do: [place pot, grasp pot], rate: 0.2}
