# Bear play (HBKN paper, section V): the teddy-bear robot, a ball and a toy car; the human
# shows an intention with the eight arm behaviours and the bear reads it.
name: bear_play
description: Play with the teddy-bear robot, a ball and a toy car - the HBKN paper's experiments.
table: {model: table.urdf, size: [1.6, 1.0], height: 0.75}
areas:
  inside: {min: [-0.20, -0.26], max: [0.20, 0.06]}
  outside: {min: [-0.80, -0.50], max: [0.80, 0.50]}
camera: {target: [0.0, 0.0], distance: 1.6, fov: 53, width: 256, height: 256, rate_hz: 10}
bear: {model: bear.urdf, base: [0.62, 0.34], yaw: -90}
props:
  - {name: ball, model: ball.urdf, position: [0.54, 0.12]}
  - {name: toy_car, model: toy_car.urdf, position: [0.71, 0.11], yaw: 90}
actions:
  - {name: "WB {target}", motion: behaviour, behaviour: WB, targets: [ball, toy_car]}
  - {name: "WO {target}", motion: behaviour, behaviour: WO, targets: [ball, toy_car]}
  - {name: "Po {target}", motion: behaviour, behaviour: Po, targets: [ball, toy_car]}
  - {name: "Tch {target}", motion: behaviour, behaviour: Tch, targets: [ball, toy_car]}
  - {name: "Pu {target}", motion: behaviour, behaviour: Pu, targets: [ball, toy_car]}
  - {name: "Gr {target}", motion: behaviour, behaviour: Gr, targets: [ball, toy_car]}
  - {name: "Re {target}", motion: behaviour, behaviour: Re, targets: [ball, toy_car]}
  - {name: "Th {target}", motion: behaviour, behaviour: Th, targets: [ball, toy_car]}
  # Not behaviours the bear reads: the human hands back a toy the bear asked for and cannot
  # reach, or sets one back in front of it, by grasping it and placing it where it started.
  - {name: "grasp {target}", motion: grasp, targets: [ball, toy_car]}
  - {name: "place {target}", motion: place, to: home, targets: [ball, toy_car]}
