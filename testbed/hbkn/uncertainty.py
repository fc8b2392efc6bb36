"""eq. 3: the robot's uncertainty level UL while it is confused.

    UL = c * k2(t)^2   when the robot is confused (clipped: UL = 1 once c * k2^2 >= 1)
    UL = 0             otherwise

k2 starts at zero, grows by one at each time step while the robot is confused and returns to
zero when the confusion is resolved. The robot asks the human for more information when UL
exceeds U0 (with c = 1/255 and U0 = 0.7: first at k2 = 14, since 13^2/255 = 0.663 and
14^2/255 = 0.769).

Reading chosen: k2 goes back to zero only when the robot stops being confused, as eq. 3's own
definition says, not at every new human action. Experiment 1 (Section V.2.A) forces it: after
WB "the CBKL was not updated from the previous one, UL still remained one and the robot asked
for more information again". The sentence "after receiving new information ... UL is reset to
zero" then describes the usual case, new information that resolves the confusion (experiment 2:
Th or Pu identifies the object and UL drops).
"""

from __future__ import annotations

from dataclasses import dataclass

from testbed.hbkn.constants import U0, C


def uncertainty_level(k2: int, confused: bool = True, c: float = C) -> float:
    """eq. 3 for a given time-step count k2."""
    if not confused:
        return 0.0
    return min(1.0, c * float(k2) ** 2)


@dataclass
class Uncertainty:
    """The k2 counter of eq. 3, advanced explicitly: one `tick()` per time step."""

    k2: int = 0
    confused: bool = False

    def set_confused(self, confused: bool) -> None:
        """Record the status after a search; leaving confusion resets k2."""
        if not confused:
            self.k2 = 0
        self.confused = confused

    def tick(self) -> float:
        """One time step: k2 += 1 while confused. Returns the new UL."""
        if self.confused:
            self.k2 += 1
        return self.level

    @property
    def level(self) -> float:
        return uncertainty_level(self.k2, self.confused)

    @property
    def asks_for_information(self) -> bool:
        """UL exceeds U0: the robot asks the human for more information."""
        return self.level > U0
