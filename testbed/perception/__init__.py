"""Perception from the overhead camera (the IRL paper, section 3.1).

Images (numpy arrays) in, observations out: never imports pybullet or viser.
"""
