# Milk tea: a teapot that pours tea, a jug that pours milk, and a cup. Tea goes in first and the
# milk into the tea; milk in an empty cup is the wrong step the model corrects. Written from
# docs/authoring.md alone: its substances, mixture, props and model are all data.
name: milk_tea
description: Pour tea into the cup, then milk into the tea.
table: {model: table.urdf, size: [1.6, 1.0], height: 0.75}
areas:
  inside: {min: [-0.20, -0.26], max: [0.20, 0.06]}
  outside: {min: [-0.80, -0.50], max: [0.80, 0.50]}
camera: {target: [0.0, 0.0], distance: 1.6, fov: 53, width: 256, height: 256, rate_hz: 10}
# What the cup can hold, in the colours the camera sees: tea and milk poured, milk tea made of both.
substances:
  tea: {colour: [0.62, 0.33, 0.10], form: liquid}
  milk: {colour: [0.97, 0.96, 0.92], form: liquid}
  milk_tea: {colour: [0.82, 0.64, 0.44], form: liquid}
mixtures:
  - {of: [tea, milk], gives: milk_tea}
props:
  - {name: teapot, model: pot.urdf, position: [-0.56, -0.20], yaw: 90, colour: [0.55, 0.12, 0.12], supplies: tea}
  - {name: jug, model: pot.urdf, position: [-0.56, 0.12], yaw: 90, colour: [0.20, 0.45, 0.80], supplies: milk}
  - {name: cup, model: cup.urdf, position: [-0.08, -0.12], colour: purple, content: empty}

actions:
  - {name: grasp teapot, motion: grasp, target: teapot, gesture: GripTrans, says: grasp the teapot,
     when: {hand: free}, then: {hand: teapot}}
  - {name: pour tea, motion: pour, target: teapot, into: cup, gesture: GripTrans, says: pour tea into the cup,
     when: {hand: teapot, content: empty}, then: {content: tea}}
  - {name: place teapot, motion: place, target: teapot, to: home, gesture: GripTrans, says: put the teapot down,
     when: {hand: teapot}, then: {hand: free}}
  - {name: grasp jug, motion: grasp, target: jug, gesture: GripTrans, says: grasp the jug,
     when: {hand: free}, then: {hand: jug}}
  - {name: pour milk, motion: pour, target: jug, into: cup, gesture: GripTrans, says: pour milk into the tea,
     when: {hand: jug, content: tea}, then: {content: milk_tea}}
  - {name: place jug, motion: place, target: jug, to: home, gesture: GripTrans, says: put the jug down,
     when: {hand: jug}, then: {hand: free}}
  - {name: stop, motion: stop, says: "stop: the milk tea is ready", when: {hand: free}}

# The model: what is in the cup and what the hand holds. Milk goes only into tea (the recipe),
# though the scene would mix them either way round (the mixture above).
model:
  description: Tea, then milk into the tea.
  features:
    content: {kind: content, of: cup, values: [empty, tea, milk, milk_tea]}
    hand: {kind: holds, values: [teapot, jug]}
  start: {content: empty, hand: free}
  goal: {content: milk_tea, hand: free}
  learning: {trials: 40}           # recorded demonstrations: 40 trials of the one demonstrated task
  demonstrations:
    - name: tea_then_milk
      description: the teapot first, then the jug
      plan: [grasp teapot, pour tea, place teapot, grasp jug, pour milk, place jug, stop]
      imperfections:
        - {name: take the jug first and put it back, at: {content: empty, hand: free}, do: [grasp jug, place jug],
           rate: 0.2}
