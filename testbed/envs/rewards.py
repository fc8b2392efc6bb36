"""The reward and the scores a paper reports, the same in both modes.

Reward per env step (the arm's decision): time passes at a cost, reaching the goal pays, a
conflict or a refused action costs.

- TIME_COST per simulated second, for the whole team (the sooner done, the better);
- GOAL_REWARD once, when the human stops with the task done (the model's goal);
- CONFLICT_COST per conflict: the human reaches for a prop the arm has in hand for another
  action, an action refused because the other actor had changed or taken what it needed, or an
  effect lost because the state changed under it;
- REFUSED_COST per action of the agent's that is not possible now (masked out, or refused by
  the scene): it is a no-op, never an exception.

The scores (`Scores`, in `info` at every step; the human alone's time and the relative
efficiency once the episode is over): success, the team's time to the end, the human alone's
time with the same seed, relative efficiency (Habitat 3.0's: the human alone's time over the
team's, 1 for an arm that never helps; 0 for a team that did not get the task done), the share of the task's steps the arm did (stop
aside), conflicts, refused actions and the corrections shown (suggestions flagged as leaving
the plan after a human step).
"""

from __future__ import annotations

from dataclasses import dataclass

TIME_COST = 0.1
GOAL_REWARD = 10.0
CONFLICT_COST = 1.0
REFUSED_COST = 0.5


@dataclass
class Scores:
    success: bool = False
    time_s: float = 0.0
    human_steps: int = 0
    arm_steps: int = 0
    conflicts: int = 0
    refused: int = 0
    corrections: int = 0
    time_alone_s: float | None = None

    @property
    def arm_share(self) -> float:
        total = self.human_steps + self.arm_steps
        return self.arm_steps / total if total else 0.0

    @property
    def relative_efficiency(self) -> float | None:
        """The human alone's time over the team's for a team that got the task done, 0 for one
        that did not (None until both times are known)."""
        if self.time_alone_s is None or self.time_s <= 0:
            return None
        return self.time_alone_s / self.time_s if self.success else 0.0

    def counts(self) -> tuple[float, int, int]:
        """What the reward charges for, so far: time, conflicts, refused actions."""
        return self.time_s, self.conflicts, self.refused

    def to_dict(self) -> dict:
        return {"success": self.success, "time_s": self.time_s, "human_steps": self.human_steps,
                "arm_steps": self.arm_steps, "conflicts": self.conflicts, "refused": self.refused,
                "corrections": self.corrections, "time_alone_s": self.time_alone_s,
                "arm_share": self.arm_share, "relative_efficiency": self.relative_efficiency}


def step_reward(before: tuple[float, int, int], after: Scores, terminated: bool) -> float:
    """The reward between two decision points (`before`: `Scores.counts()` at the first)."""
    time_s, conflicts, refused = before
    return float(-TIME_COST * (after.time_s - time_s) - CONFLICT_COST * (after.conflicts - conflicts)
                 - REFUSED_COST * (after.refused - refused) + (GOAL_REWARD if terminated and after.success else 0.0))
