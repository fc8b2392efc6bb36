# The default scene (the design card): one table with the robot arm, the coffee props, the
# cubes, the human's hands and the teddy-bear robot with its ball and toy car.
name: tabletop
description: Everything at once - coffee making, cube stacking and bear play on one table.
include: [coffee_making, cube_stacking, bear_play]
