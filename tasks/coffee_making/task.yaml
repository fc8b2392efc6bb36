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
props:
  - {name: pot, model: pot.urdf, position: [-0.56, -0.20], yaw: 90, supplies: water}
  - {name: coffee_can, model: coffee_can.urdf, position: [-0.56, 0.08], supplies: coffee_powder}
  - {name: spoon, model: spoon.urdf, position: [-0.36, 0.12], yaw: 90}
  - {name: cup, model: cup.urdf, position: [-0.36, -0.20], content: empty}
actions:
  - {name: "grasp {target}", motion: grasp, targets: [cup, pot, spoon]}
  - {name: place cup, motion: place, target: cup, to: cup_spot}
  - {name: "place {target}", motion: place, targets: [pot, spoon], to: home}
  - {name: pour water, motion: pour, target: pot, into: cup}
  - {name: spoon up coffee, motion: spoon, target: spoon, source: coffee_can, into: cup}
  - {name: stop, motion: stop}
