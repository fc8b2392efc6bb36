"""Hierarchical behaviour knowledge network (HBKN) intention reading (the HBKN paper).

Pure numpy/scipy: never imports pybullet or viser.
"""
