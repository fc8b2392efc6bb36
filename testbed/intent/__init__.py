"""Human-intention MDP with linear-programming inverse RL (the IRL paper, section 3.2).

Pure numpy/scipy/cvxpy: never imports pybullet or viser.

Modules, one job each:
- `constants`: lambda = 0.65 and the other constants (the one place they live);
- `mdp`: the typed MDP with action preconditions, eq. 1 (policy evaluation), eq. 2 (value
  iteration), the documented tie rule;
- `episodes`: demonstration episodes (plain (state, action, next_state) lists), counting
  n(s, a, s'), estimating P, the demonstrated action per state, the update gate;
- `irl`: Ng & Russell's LP (eq. 3-4), dense and scalable, margins, ties, R = 0 detection,
  critical lambda, lambda sweep;
- `frequency`: the paper's frequency-based baseline;
- `learn`: episodes -> policy (IRL or frequency), behind the gate;
- `suggest`: the suggested action as text, with the off-plan correction (Fig. 10);
- `task_model`: a task's model compiled from the `model:` section of its task file (the
  paper's two tasks live in `tasks/coffee_making/` and `tasks/cube_stacking/`, not here):
  `features` (the state features and their check side), `state_space` (the reachable states,
  enumerated with arrays), `symbolic` (the compiled task: preconditions, effects, goal,
  default policy, wording), `encoders` (reading -> state), `state_tracker` (frames -> steps);
- `demonstrator`: the seeded demonstrator that plays a demonstration's plan and imperfections;
  `recorded`: the demonstrations recorded in the scene; `compiled`: the one learning path (a
  demonstration's model compiled to its task folder, read back by everything that suggests);
- `random_mdp`: seeded random sparse MDPs for tests and benchmarks.
"""
