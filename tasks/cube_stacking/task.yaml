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
actions:
  - name: "place {target}"
    motion: stack
    targets: {blue: cube_blue, green: cube_green, red: cube_red}
    to: stack
  - name: "remove {target}"
    motion: unstack
    targets: {blue: cube_blue, green: cube_green, red: cube_red}
  - {name: stop, motion: stop}
