"""The contract between the simulator and the layers above it: plain data, no physics.

The simulator (`testbed/sim/`) fills these types in; the viewer, the models and the app read
them. Neither side owns this package, and it imports nothing but numpy (and the project's
errors; OpenCV only inside `png.write_png`), so a viewer can run
without PyBullet, fed snapshots from anywhere (DESIGN.md, "Layers").

- `scene.py`: the scene description a viewer builds its meshes from, once;
- `snapshot.py`: `Pose`, body states and the ground-truth task state, each tick;
- `camera.py`: an overhead camera frame and its pinhole intrinsics;
- `markers.py`: a marker tracker's sample (the bear's sensor);
- `png.py`: a frame's pixels written as a PNG file (OpenCV, imported only when one is written);
- `palette.py`: colours that mean the same in every picture (a state's learned reward).
"""
