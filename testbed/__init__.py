"""testbed: a PyBullet tabletop testbed for human-robot collaboration.

Layers (see DESIGN.md): tasks -> sim -> perception / intent / hbkn -> viewer -> app -> cli.
"""

__version__ = "0.1.0"
