"""The browser viewer (viser). Never calls PyBullet: it gets a scene description once and
snapshots each tick, and turns button presses into commands for the app's loop."""
