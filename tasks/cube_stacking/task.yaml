# Cube stacking (IRL paper, section 4.2, Fig. 10): three 5 cm cubes wait in the outside area;
# the demonstrated plan stacks blue, then green, then red on the stack spot inside.
name: cube_stacking
description: Stack the blue, green and red cubes - the IRL paper's section 4.2 task.
table: {model: table.urdf, size: [1.6, 1.0], height: 0.75}
areas:
  inside: {min: [-0.20, -0.26], max: [0.20, 0.06]}
  outside: {min: [-0.80, -0.50], max: [0.80, 0.50]}
places:
  stack: [0.09, -0.12]
camera: {target: [0.0, 0.0], distance: 1.6, fov: 53, width: 256, height: 256, rate_hz: 10}
robot: {model: franka_panda/panda.urdf, base: [0.0, 0.40], yaw: -90}
props:
  - {name: cube_blue, model: cube.urdf, position: [0.31, 0.15], colour: blue, stackable: true}
  - {name: cube_green, model: cube.urdf, position: [0.31, -0.01], colour: green, stackable: true}
  - {name: cube_red, model: cube.urdf, position: [0.31, -0.17], colour: red, stackable: true}

# Table 4's transport / grasp / release composed into one pick-and-place each: `place` takes
# a cube from the outside area to the top of the stack, `remove` takes the top cube back.
actions:
  - name: "place {target}"
    motion: stack
    targets: &cubes {blue: cube_blue, green: cube_green, red: cube_red}
    to: stack
    assist: true                     # the arm can do it (approved in the browser)
    says: "place the {target} cube"
    when: {stack: {lacks: "{target}"}}
    then: {stack: {push: "{target}"}}
  - name: "remove {target}"
    motion: unstack
    targets: *cubes
    assist: true
    says: "remove the {target} cube"
    when: {stack: {top: "{target}"}}
    then: {stack: pop}
  - {name: stop, motion: stop, says: "stop: the stack is done"}

# The states are the ordered stacks of distinct cubes on the stack spot, bottom to top: the
# empty area, 3 single cubes, 6 pairs, 6 stacks of three: 16 states, as the paper counts them.
model:
  description: The 16 ordered stacks of section 4.2; the demonstrated order blue, green, red.
  features:
    stack: {kind: stack, of: *cubes, at: stack}
  goal: {stack: [cube_blue, cube_green, cube_red]}
  learning: {gamma: 0.5, lambda: 0.65, rule: last, threshold: 20, trials: 100, sampling: exact}
  demonstrations:
    - name: blue_green_red
      description: stack blue, green, red in the demonstrated order (section 4.2)
      plan: [place blue, place green, place red, stop]
      imperfections:
        - {name: place the green cube first and remove it, at: empty, do: [place green, remove green],
           rate: 0.1}
        - {name: place red on blue before green and remove it, at: blue, do: [place red, remove red],
           rate: 0.2}
  # Human populations (testbed evaluate --train-population A --test-population B): the
  # imperfections each shows on the demonstrated plan, in place of the demonstration's own.
  populations:
    - name: careful
      description: follows the demonstrated order, no detours
      imperfections: []
    - name: hasty
      description: often grabs the wrong cube first, then puts it right
      imperfections:
        - {name: place the green cube first and remove it, at: empty, do: [place green, remove green], rate: 0.4}
        - {name: place the red cube first and remove it, at: empty, do: [place red, remove red], rate: 0.3}
        - {name: place red on blue before green and remove it, at: blue, do: [place red, remove red],
           rate: 0.5}
    - name: forgetful
      description: now and then stops before the last cube
      imperfections:
        - {name: stop with the red cube still outside, at: "blue, green", do: [stop], rate: 0.3}
