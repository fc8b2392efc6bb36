"""Training data and training loops (they drive the simulator, so they live above it)."""
