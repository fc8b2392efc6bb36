# Cube sorting: three 5 cm cubes wait in the outside area; each goes on its own spot inside,
# in any order. Unlike cube_stacking no step waits for another, so the arm can sort one cube
# while the human sorts another (a team finishes sooner than the human alone).
# The demonstrated plan sorts red, then green, then blue.
name: cube_sorting
description: Put the red, green and blue cubes each on its own spot, in any order.
table: {model: table.urdf, size: [1.6, 1.0], height: 0.75}
areas:
  inside: {min: [-0.20, -0.26], max: [0.20, 0.06]}
  outside: {min: [-0.80, -0.50], max: [0.80, 0.50]}
# A row of three spots, each a hand's width and more (20 cm) from the next: red at the front
# right (the human's working hand's side), blue at the front left, green at the back, nearest
# the arm. The arm's forearm, reaching a front spot, passes over the middle of the inside area;
# spread like this the human's hand at one spot and the arm at another keep apart.
places:
  red_spot: [0.15, -0.16]
  green_spot: [0.00, 0.00]
  blue_spot: [-0.15, -0.16]
camera: {target: [0.0, 0.0], distance: 1.6, fov: 53, width: 256, height: 256, rate_hz: 10}
robot: {model: franka_panda/panda.urdf, base: [0.0, 0.40], yaw: -90}
# Each cube waits on the side of its spot: red on the right, blue on the left, green at the
# back, just in front of the arm's base (the camera sees it past the gripper). The hand
# and the arm then cross least when they sort two cubes at once (the arm and the hand were
# checked on every pair, seeds 0-4). Every cube and spot is within the arm's reach (0.80 m
# from its base) and the human's (1.1 m from the shoulder).
props:
  - {name: cube_red, model: cube.urdf, position: [0.32, -0.14], colour: red, stackable: true}
  - {name: cube_green, model: cube.urdf, position: [0.00, 0.14], colour: green, stackable: true}
  - {name: cube_blue, model: cube.urdf, position: [-0.32, 0.04], colour: blue, stackable: true}

# One pick-and-place each (the `stack` motion: take the cube, set it on its spot), and one
# that takes a sorted cube back home (`unstack`). The arm can do both (approved in the browser).
# Each cube has its own spot, and `to:` takes no {target}, so the three sorts are written out;
# a sort is allowed whenever its cube is not on its spot, whatever the others are doing.
actions:
  - name: sort red
    motion: stack
    target: cube_red
    to: red_spot
    assist: true
    says: "put the red cube on its spot"
    when: {cube_red: {not: red_spot}}
    then: {cube_red: red_spot}
  - name: sort green
    motion: stack
    target: cube_green
    to: green_spot
    assist: true
    says: "put the green cube on its spot"
    when: {cube_green: {not: green_spot}}
    then: {cube_green: green_spot}
  - name: sort blue
    motion: stack
    target: cube_blue
    to: blue_spot
    assist: true
    says: "put the blue cube on its spot"
    when: {cube_blue: {not: blue_spot}}
    then: {cube_blue: blue_spot}
  - name: "unsort {target}"
    motion: unstack
    targets: {red: cube_red, green: cube_green, blue: cube_blue}
    assist: true
    says: "take the {target} cube back"
    when: {"{target}": {not: home}}  # on its spot: the feature has no third value
    then: {"{target}": home}
  - {name: stop, motion: stop, says: "stop: the cubes are sorted"}

# One feature per cube: at home (where it started) or on its spot; a cube between the two (in
# a hand, in the gripper) reads as neither, and the model holds its last value. 2 x 2 x 2 = 8
# states, every one reachable (any cube can be sorted or taken back at any time). The plan
# visits four of them; at the other four (a cube sorted out of order, by the human or by the
# arm) the learned policy goes on forward, to the next cube still at home.
model:
  description: Three cubes each at home or on its spot; 8 states, the demonstrated order red, green, blue.
  features:
    cube_red: {kind: area, values: [home, red_spot]}
    cube_green: {kind: area, values: [home, green_spot]}
    cube_blue: {kind: area, values: [home, blue_spot]}
  # start: left out: every cube at home, as the scene has it
  goal: {cube_red: red_spot, cube_green: green_spot, cube_blue: blue_spot}
  learning: {gamma: 0.5, lambda: 0.65, rule: last, threshold: 20, trials: 100, sampling: exact}
  demonstrations:
    - name: red_green_blue
      description: sort red, green, blue in the demonstrated order
      plan: [sort red, sort green, sort blue, stop]
      # Fumbles that end where they began: a cube put on its spot is taken back and put there
      # again. (Sorting a cube out of order and taking it back would teach the model that the
      # order matters, which it does not: it would tell the human to undo a cube the arm had
      # sorted early, and its IRL reward is zero at lambda 0.65, every action a tie.)
      imperfections:
        - {name: put the red cube back and sort it again, at: {cube_red: red_spot, cube_green: home, cube_blue: home},
           do: [unsort red, sort red], rate: 0.15}
        - {name: put the green cube back and sort it again, at: {cube_red: red_spot, cube_green: green_spot, cube_blue: home},
           do: [unsort green, sort green], rate: 0.1}
  # Human populations (testbed evaluate --train-population A --test-population B): the
  # imperfections each shows on the demonstrated plan, in place of the demonstration's own.
  populations:
    - name: careful
      description: follows the demonstrated order, no detours
      imperfections: []
    - name: hasty
      description: often sorts a cube out of order, then takes it back (never demonstrated)
      imperfections:
        - {name: sort the green cube first and take it back, at: {cube_red: home, cube_green: home, cube_blue: home},
           do: [sort green, unsort green], rate: 0.4}
        - {name: sort the blue cube first and take it back, at: {cube_red: home, cube_green: home, cube_blue: home},
           do: [sort blue, unsort blue], rate: 0.3}
        - {name: sort blue before green and take it back, at: {cube_red: red_spot, cube_green: home, cube_blue: home},
           do: [sort blue, unsort blue], rate: 0.5}
    - name: forgetful
      description: now and then stops before the last cube
      imperfections:
        - {name: stop with the blue cube still outside,
           at: {cube_red: red_spot, cube_green: green_spot, cube_blue: home}, do: [stop], rate: 0.3}
