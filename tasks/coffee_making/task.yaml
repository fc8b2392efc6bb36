# Coffee making (IRL paper, section 4.1, Fig. 6-8): pot, spoon, cup and coffee can wait in the
# outside area; the human brings the cup inside, spoons coffee powder and pours water into it.
name: coffee_making
description: Make coffee in the cup - the IRL paper's section 4.1 task.
table: {model: table.urdf, size: [1.6, 1.0], height: 0.75}
areas:
  inside: {min: [-0.20, -0.26], max: [0.20, 0.06]}
  outside: {min: [-0.80, -0.50], max: [0.80, 0.50]}
places:
  cup_spot: [-0.08, -0.12]
camera: {target: [0.0, 0.0], distance: 1.6, fov: 53, width: 256, height: 256, rate_hz: 10}
robot: {model: franka_panda/panda.urdf, base: [0.0, 0.40], yaw: -90}
# What the cup can hold (Fig. 7's cup attributes), each in the colour the camera sees it in:
# the pot pours water, the can gives coffee powder, and the two in the cup give coffee.
substances:
  water: {colour: [0.55, 0.76, 0.96], form: liquid}
  coffee_powder: {colour: [0.28, 0.16, 0.08], form: solid}
  water_coffee: {colour: [0.55, 0.32, 0.16], form: liquid}
mixtures:
  - {of: [water, coffee_powder], gives: water_coffee}
props:
  - {name: pot, model: pot.urdf, position: [-0.56, -0.20], yaw: 90, supplies: water}
  - {name: coffee_can, model: coffee_can.urdf, position: [-0.56, 0.08], supplies: coffee_powder}
  - {name: spoon, model: spoon.urdf, position: [-0.36, 0.12], yaw: 90}
  - {name: cup, model: cup.urdf, position: [-0.36, -0.20], content: empty}

# The actions: what the simulated human does (motion), the gesture it shows (Table 1), what
# the suggestion says, and for the intention model when it is possible and what it changes.
actions:
  - name: grasp cup
    motion: grasp
    target: cup
    gesture: Hold                    # Table 1: Hold, holding the cup
    says: grasp the cup
    when: {hand: free, cup: outside}
    then: {hand: cup, cup: hand}
  - name: place cup
    motion: place
    target: cup
    to: cup_spot
    gesture: Grip                    # Table 1: Grip, place cup
    says: place the cup
    when: {hand: cup}
    then: {hand: free, cup: inside}
  - name: grasp pot
    motion: grasp
    target: pot
    gesture: GripTrans
    says: grasp the pot
    when: {hand: free, cup: inside}
    then: {hand: pot}
  - name: pour water
    motion: pour
    target: pot
    into: cup
    gesture: GripTrans
    says: pour water into the cup
    when: {hand: pot}
    then: {content: liquid}          # water on powder is liquid too: 10 -> 5
    cue: {near: cup, radius: 0.3, rise: 0.28}   # more water at 5: the pot tipped up over the cup
  - name: place pot
    motion: place
    target: pot
    to: home
    gesture: GripTrans               # Table 1: GripTrans, place pot and pour water
    says: place the pot
    when: {hand: pot}
    then: {hand: free}
  - name: grasp spoon
    motion: grasp
    target: spoon
    gesture: Spoon
    says: grasp the spoon
    when: {hand: free, cup: inside, content: [empty, powder]}
    then: {hand: spoon}
  - name: spoon up coffee
    motion: spoon
    target: spoon
    source: coffee_can
    into: cup
    gesture: Spoon                   # Table 1: Spoon, spoon up and down coffee powder
    says: spoon coffee powder into the cup
    when: {hand: spoon, content: [empty, powder]}
    then: {content: powder}
    cue: {near: coffee_can, radius: 0.15}       # another spoonful at 8: the spoon visits the can
  - name: place spoon
    motion: place
    target: spoon
    to: home
    gesture: Spoon
    says: place the spoon
    when: {hand: spoon}
    then: {hand: free}
  - name: stop
    motion: stop
    says: "stop: the task is done"
    when: {hand: free}               # Table 1 puts stop with the Empty gesture

# The intention model (section 3.2): the cup's attributes of Fig. 7 (area, content) composed
# with what the hand holds, |S| = |S_o| x |S_m|; of the 36 combinations the start reaches the
# paper's ten, numbered as Table 3 numbers them.
model:
  description: The ten states of Fig. 7 and Table 3, three demonstrated tasks.
  features:
    cup: {kind: area, values: [outside, inside, hand]}
    content:
      kind: content
      of: cup
      values: {empty: [empty], liquid: [water, water_coffee], powder: [coffee_powder]}
    hand: {kind: holds, values: [cup, pot, spoon]}
  start: {cup: outside, content: empty, hand: free}
  goal: {cup: inside, content: liquid, hand: free}
  states:
    - {number: 1, name: "cup outside, hand free", when: {cup: outside}}
    - {number: 2, name: "cup in hand", when: {hand: cup}}
    - {number: 3, name: "cup inside and empty, hand free", when: {cup: inside, content: empty, hand: free}}
    - {number: 4, name: "pot in hand, cup empty", when: {content: empty, hand: pot}}
    - {number: 5, name: "pot in hand, cup with liquid", when: {content: liquid, hand: pot}}
    - {number: 6, name: "cup with liquid, hand free", when: {content: liquid, hand: free}}
    - {number: 7, name: "spoon in hand, cup empty", when: {content: empty, hand: spoon}}
    - {number: 8, name: "spoon in hand, cup with coffee powder", when: {content: powder, hand: spoon}}
    - {number: 9, name: "cup with coffee powder, hand free", when: {content: powder, hand: free}}
    - {number: 10, name: "pot in hand, cup with coffee powder", when: {content: powder, hand: pot}}
  learning: {gamma: 0.5, lambda: 0.65, rule: last, threshold: 20, trials: 100, sampling: exact}
  learn_from: task_3
  # The three tasks of section 4.1, 100 trials each, with what a human does now and then.
  # Why task 3's rates give Table 3 (frequency and IRL columns): tests/test_irl_tasks.py.
  demonstrations:
    - name: task_1
      description: take the pot and pour water in the cup
      plan: [grasp cup, place cup, grasp pot, pour water, place pot, stop]
      imperfections:
        - {name: grasp the spoon and put it back, at: 3, do: [grasp spoon, place spoon], rate: 0.2}
        - {name: pour a second time, at: 5, do: [pour water], rate: 0.3}
    - name: task_2
      description: take the spoon and spoon up coffee in the cup
      goal: {cup: inside, content: powder, hand: free}
      plan: [grasp cup, place cup, grasp spoon, spoon up coffee, place spoon, stop]
      imperfections:
        - {name: grasp the pot and put it back, at: 3, do: [grasp pot, place pot], rate: 0.2}
        - {name: a second spoonful, at: 8, do: [spoon up coffee], rate: 0.3}
    - name: task_3
      description: coffee powder, then water (Fig. 8)
      plan: [grasp cup, place cup, grasp spoon, spoon up coffee, place spoon, grasp pot, pour water,
             place pot, stop]
      imperfections:
        - {name: grasp the pot and put it back, at: 3, do: [grasp pot, place pot], rate: 0.3}
        - name: grasp the pot, pour water into the empty cup, finish without coffee
          at: 3
          do: [grasp pot, pour water, place pot, stop]
          rate: 0.2
        - {name: two extra spoonfuls, at: 8, do: [spoon up coffee, spoon up coffee], rate: 0.625}
