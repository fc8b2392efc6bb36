"""Intention models behind one interface: anyone's predictor fitted, followed and checked.

Pure (numpy, and torch where a predictor wants it): never imports pybullet or viser.

- `interface`: `Predictor` (fit, reset, observe, predict), `PredictorTask`, `Observed`;
- `check`: `check_predictor`, the interface's executable specification;
- `session`: one episode of a predictor, its answers checked, the suggestion derived;
- `loading`: a predictor by name, `module:Class`, `file.py:Class` or entry point;
- `task_view`: a compiled model's task and episodes as a predictor gets them;
- the shipped predictors: `policies` (irl, frequency: the IRL paper's two), `markov`,
  `bayes` (inverse planning), `gru` (a recurrent network), `bounds` (oracle, uniform).
"""
