"""`testbed evaluate`: intention models compared where this testbed is about, on what perception saw.

- `next_action`: next-action prediction on held-out folds of the recorded trials (top-1,
  top-3, negative log-likelihood);
- `wrong_steps`: the wrong steps generated from a model, and whether a predictor flags them,
  raises false alarms on the plain plan, and leads a human who follows it back to the goal;
- `jobs`: one predictor, task, noise level and fold (or suite) as a job for batch's pools;
- `leaderboard`: the rows summed up with 95 % intervals, as Markdown and JSON;
- `runner`: the jobs run, resumably, and the leaderboard and its figures written.
"""
