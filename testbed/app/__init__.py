"""The app: wires a World, the models and the viewer into one loop (DESIGN.md)."""
