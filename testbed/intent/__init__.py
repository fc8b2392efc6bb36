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
- `symbolic`: a symbolic task model (preconditions, effects, goal, default policy, wording);
- `coffee`, `stacking`: the paper's two tasks (section 4.1 / 4.2) and their demonstration
  scripts; `demonstrator`: the seeded demonstrator that plays them;
- `random_mdp`: seeded random sparse MDPs for tests and benchmarks.
"""
