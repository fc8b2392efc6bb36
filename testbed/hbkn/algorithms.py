"""Algorithms 1-5 of the HBKN paper, and the reading status they return.

The pseudo-code is ambiguous in places; Table 1 (every row of (a), (b) and (c)) and the
narrative of experiments 1 and 2 are the arbiter. Each place where we depart from the most
literal reading says so, and names the rows that force it. In short:

- Alg. 1, class-1 behaviours: no lower class, so no TF changes (exp. 1: after Po, the TPs
  from Po stay equal).
- Alg. 1, chain case: TF(maxUB, B_{i-1}^k)++ and TF(B_{i-1}^k, B)++ only when maxUB has no
  edge out yet; otherwise TF(maxUB, B)++ (1(b) P6 against 1(a) P10, 1(b) P3 and exp. 1).
- Alg. 2 / eq. 2: the exact fixed point (see `network.bellman_utilities`; 1(a) P1).
- Alg. 3, recursion: the recursive call walks on to NB without comparing CBKLs again.
- Alg. 3, no next behaviour: a recognised behaviour (or a walk that moved) ends in an
  inferred intention that waits for HI confirmation; positive feedback on a trial that leads
  nowhere is Confused (exp. 1's Th against Pos(Tch); 1(b) P2's Wrong row).
- Alg. 3, negative feedback: no branch in the pseudo-code; the previous status stands with
  the rejected behaviour struck out.
- Alg. 4, ties in transition probability: broken by utility (1(c) P3, also P9).
- Alg. 5: the HBKNs are only read; the intention is the max-utility node of HBKN(HIO).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from enum import Enum

import numpy as np

from testbed.hbkn.actions import ActionKind, HumanAction
from testbed.hbkn.constants import BEHAVIOURS, CLASS_OF, CLASSES, TIE_TOLERANCE
from testbed.hbkn.network import HBKN, INDEX


# --------------------------------------------------------------------------------------------
# status
# --------------------------------------------------------------------------------------------
class StatusKind(Enum):
    HUMAN_INTENT = "human_intent"
    TRIAL_BEHAVIOURS = "trial_behaviours"
    CONFUSED = "confused"


@dataclass(frozen=True)
class Status:
    """curStatus (Section IV.2): the robot infers the intent, performs trials, or is confused.

    `intent` is set for HUMAN_INTENT; `confirmed` says the human gave the right-intent feedback
    HI(intent) (Fig. 3(a) ends there). An unconfirmed intent is the robot's inference that it
    acts out and waits on (exp. 1: "inferred ... 'throwing the ball to her' and waited for her
    feedback for confirmation"). `trials` lists the trial behaviours TB(NB) to perform.
    """

    kind: StatusKind
    intent: str | None = None
    confirmed: bool = False
    trials: tuple[str, ...] = ()

    @classmethod
    def confused(cls) -> Status:
        return cls(StatusKind.CONFUSED)

    @classmethod
    def trial(cls, behaviours: Iterable[str]) -> Status:
        return cls(StatusKind.TRIAL_BEHAVIOURS, trials=tuple(behaviours))

    @classmethod
    def human_intent(cls, behaviour: str, confirmed: bool) -> Status:
        return cls(StatusKind.HUMAN_INTENT, intent=behaviour, confirmed=confirmed)

    @property
    def is_confused(self) -> bool:
        return self.kind is StatusKind.CONFUSED

    def __str__(self) -> str:
        if self.kind is StatusKind.HUMAN_INTENT:
            return f"human intent {self.intent} ({'confirmed' if self.confirmed else 'awaiting HI feedback'})"
        if self.kind is StatusKind.TRIAL_BEHAVIOURS:
            return f"trial behaviours {', '.join(self.trials)}"
        return "confused"

    def to_dict(self) -> dict:
        return {
            "kind": self.kind.value,
            "intent": self.intent,
            "confirmed": self.confirmed,
            "trial_behaviours": list(self.trials),
        }


# --------------------------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------------------------
def _tied_max(values: Mapping[str, float]) -> tuple[str, ...]:
    """Every key whose value is within TIE_TOLERANCE of the maximum (argmax as a set)."""
    if not values:
        return ()
    top = max(values.values())
    return tuple(k for k, v in values.items() if v >= top - TIE_TOLERANCE)


def max_utility_nodes(hbkn: HBKN, behaviours: Sequence[str] = BEHAVIOURS) -> tuple[str, ...]:
    return _tied_max({b: hbkn.u(b) for b in behaviours})


# --------------------------------------------------------------------------------------------
# Algorithm 1
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class TransitionUpdate:
    """What Algorithm 1 did: maxUB, the TF edges it incremented, and which case applied."""

    behaviour: str
    max_utility: tuple[str, ...]
    incremented: tuple[tuple[str, str], ...]
    case: str


def update_transition_probability(hbkn: HBKN, behaviour: str) -> TransitionUpdate:
    """Algorithm 1, UPDATE_TRANSITION_PROBABILITY(HBKN, B_i^j); mutates `hbkn.TF`.

    TP is derived from TF on every read (`HBKN.transition_probability`), which is the
    algorithm's last step, "for all B, B': TP(B, B') <- TF(B, B') / sum TF(B, .)".

    maxUB = the nodes of Class i-1 with the maximum utility (ties within TIE_TOLERANCE).

    * Class 1 (no Class 0): nothing to increment. Forced by exp. 1: after Po, "there were
      three possible next behavior nodes from node Po, and they had the same TP" (1/3 each),
      and by every row that starts with WB, WO or Po.
    * n(maxUB) > 1: maxTFB = the maxUBs with the largest TF to B (ties: all of them), and
      TF(maxTFB, B)++ for each. Forced by 1(a) P8 / 1(b) P1 (Gr first: all of WB, WO, Po tie
      at U = 0 and at TF = 1, and all three edges to Gr are incremented: U(WB) = 2.40,
      U(Po) = 1.80) and by 1(a) P2 (Th first: only Gr has TF to Th, so only Gr -> Th).
    * n(maxUB) = 1 and exactly one Class i-1 node B_{i-1}^k already has TF to B, B_{i-1}^k is
      not maxUB, **and maxUB has no edge out yet**: B_{i-1}^k must come before B, so
      TF(maxUB, B_{i-1}^k)++ and TF(B_{i-1}^k, B)++ (the chain case).
      Otherwise TF(maxUB, B)++.

      The bold condition is not in the pseudo-code. Without it 1(b) P6 (WB, Neg(Pu), Neg(Gr),
      Tch, Pu, HI(Pu)) does not come out: at Tch, maxUB = WB and Po is Tch's only
      predecessor, and the literal chain WB -> Po -> Tch gives U(WB) = 3.33 and U(Po) = 1.35,
      where the table has 3.25 and 1.50, which are exactly TF(WB, Tch)++ alone. The chain
      itself is forced where maxUB had nowhere to go: exp. 1 (Th after Pos(Tch): "a new
      transition TP(Tch, Gr) = 1 was created and TP(Gr, Th) was updated to 0.67"), 1(a) P10
      (U(Tch) = 2.80) and 1(b) P3 (Tch, Re: U(Tch) = 3.70). In all of those maxUB = Tch had no
      edge out; in P6 WB already led to Pu and Gr. Reading: a dead-end maxUB is continued
      through B's known prerequisite; a maxUB that already branches gets B as one more direct
      continuation. (Restricting the chain to Class-3 behaviours fits Table 1 equally well;
      no row tells the two apart.)
    """
    i = CLASS_OF[behaviour]
    lower = CLASSES.get(i - 1, ())
    if not lower:
        return TransitionUpdate(behaviour, (), (), "class 1: no lower class")
    max_ub = max_utility_nodes(hbkn, lower)
    if len(max_ub) == 1:
        top = max_ub[0]
        predecessors = [k for k in lower if hbkn.tf(k, behaviour) != 0]
        dead_end = not hbkn.successors(top)
        if len(predecessors) == 1 and predecessors[0] != top and dead_end:
            via = predecessors[0]
            hbkn.increment(top, via)
            hbkn.increment(via, behaviour)
            return TransitionUpdate(behaviour, max_ub, ((top, via), (via, behaviour)), f"chain through {via}")
        hbkn.increment(top, behaviour)
        return TransitionUpdate(behaviour, max_ub, ((top, behaviour),), "direct")
    max_tf = _tied_max({k: float(hbkn.tf(k, behaviour)) for k in max_ub})
    for k in max_tf:
        hbkn.increment(k, behaviour)
    return TransitionUpdate(behaviour, max_ub, tuple((k, behaviour) for k in max_tf), "max TF of tied maxUB")


# --------------------------------------------------------------------------------------------
# Algorithm 2
# --------------------------------------------------------------------------------------------
def update_behaviornode_utility(hbkn: HBKN, action: HumanAction) -> None:
    """Algorithm 2, UPDATE_BEHAVIORNODE_UTILITY(HBKN, HA); mutates R and U.

    R(B) <- alpha for B or PosFeed(B), beta for NegFeed(B), gamma for RightFeed(B); a reward
    stays until the node gets another one (1(a) P7: Neg(Pu) leaves U(Pu) = -1.00 at the end).
    Then eq. 2 for all nodes, solved exactly (`network.bellman_utilities`, forced by 1(a) P1).
    """
    hbkn.set_reward(action.behaviour, action.reward)
    hbkn.update_utilities()


# --------------------------------------------------------------------------------------------
# Algorithm 4
# --------------------------------------------------------------------------------------------
def find_cbkl(hbkn: HBKN) -> tuple[str, ...]:
    """Algorithm 4, FIND_CBKL(HBKN): the candidate behaviour knowledge link.

    CBKL[0]: searching from Class 1 upwards, the first class whose maximum utility is held by
    exactly one node. If no class has one, the CBKL is empty (the literal `while CBKL[0] =
    NULL` would run past Class 3; 1(a) P10 reaches this after its WB, where WB = Po, the
    class-2 nodes all sit at -1 and Re = Th = 0).

    Then CBKL[j+1] = the node with the maximum TP from CBKL[j], until there is no edge out or
    more than one such node. Reading: **a tie in TP is broken by utility**; only a tie in both
    stops the link. The pseudo-code stops at any TP tie, but then 1(c) P3 cannot come out:
    participant 3's ball HBKN has TP(Po, Tch) = TP(Po, Pu) = 3/7 (forced by 1(a) P3's
    U(Po) = 2.31 = 0.9 * (3/7 * 1 + 3/7 * 5)), its literal CBKL is just [Po], the car's is
    [Po, Tch, Gr, Re], and Pu would be in neither, leaving the robot confused where the table
    says it read "push the ball". Breaking the tie by utility gives [Po, Pu] (U(Pu) = 5 >
    U(Tch) = 1); it also makes P9's last action Pu resolve to the car ([Po, Pu] there too).
    Exp. 2's ball CBKL {Po, Tch, Gr, Th} has no TP tie and is the same under both readings.

    A node already in the link ends it (a guard against cycles, which Algorithm 1 could in
    principle create with its intra-class chain edges).
    """
    first: str | None = None
    for number in sorted(CLASSES):
        top = max_utility_nodes(hbkn, CLASSES[number])
        if len(top) == 1:
            first = top[0]
            break
    if first is None:
        return ()
    link = [first]
    tp = hbkn.transition_probability
    while True:
        row = tp[INDEX[link[-1]]]
        out = {BEHAVIOURS[j]: float(row[j]) for j in np.flatnonzero(row > 0)}
        if not out:
            break
        best = _tied_max(out)
        if len(best) > 1:
            best = max_utility_nodes(hbkn, best)
        if len(best) != 1 or best[0] in link:
            break
        link.append(best[0])
    return tuple(link)


# --------------------------------------------------------------------------------------------
# Algorithm 3
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class SearchResult:
    """SEARCH_HBKN's answer: the updated CBKL, curStatus, and the nodes the search walked."""

    cbkl: tuple[str, ...]
    status: Status
    walked: tuple[str, ...] = field(default=())


def next_behaviours(hbkn: HBKN, behaviour: str) -> tuple[str, ...]:
    """NB = argmax over pNB = {B | TP(behaviour, B) != 0} of U(B) * TP(behaviour, B).

    Empty when the node has no edge out. Ties are kept (they become trial behaviours).
    Negative products count like any other (the pseudo-code has no floor); no Table 1 row
    depends on it.
    """
    tp = hbkn.transition_probability[INDEX[behaviour]]
    scores = {BEHAVIOURS[j]: hbkn.utility[j] * tp[j] for j in np.flatnonzero(tp)}
    return _tied_max(scores)


def search_hbkn(
    hbkn: HBKN,
    prev_cbkl: Sequence[str],
    action: HumanAction,
    prev_status: Status | None = None,
) -> SearchResult:
    """Algorithm 3, SEARCH_HBKN(HBKN, prevCBKL, HA).

    CBKL <- FIND_CBKL(HBKN), always (also for feedback, so the next call compares against it).

    * HA = RightFeed(B): Human_Intent, confirmed. The intent is B, the node the human named.
      The paper names "the behavior node with the maximum utility"; after HI(B) that is B in
      every row of Table 1 (tested), but it need not be in general (a predecessor P with
      TP(P, B) = 1 and R(P) = alpha has U(P) = 1 + 0.9 * U(B) > U(B)), so we keep the
      human's word.
    * HA = B or PosFeed(B), and CBKL = prevCBKL: Confused (nothing new was learned).
    * Otherwise walk: NB = `next_behaviours(node)`:
        - n(NB) > 1: TB(NB), trial behaviours for every NB.
        - n(NB) = 1: the pseudo-code recurses, SEARCH_HBKN(HBKN, CBKL, NB). Read literally
          that call always returns Confused at once (it is handed prevCBKL = CBKL and the
          HBKN is unchanged), so the branch would be dead; we read the recursion as walking
          on to NB as the next node, without a second CBKL comparison. (No Table 1 step has
          a unique NB, so no row depends on this.)
        - NB = NULL (the node has no edge out). The pseudo-code returns Confused; the
          experiments show two outcomes, and we read:
            . positive feedback on a trial behaviour that leads nowhere: Confused. Exp. 1,
              after Pos(Tch): "Because there were no more possible next behavior nodes from
              node Tch, UL was increased". The robot has already performed B and the human
              said "right step", not "right intent".
            . a recognised human behaviour B (or a walk that moved on to a new node): the
              node reached is the inferred intention, unconfirmed; the robot acts it out and
              waits for HI. Exp. 1, after Th: "the robot inferred the human intention as
              'throwing the ball to her' and waited for her feedback for confirmation"; and
              1(b) P2's first trial (Tch, Pu; Result Wrong): "the robot inferred the human
              intention as pushing the toy car ... After the robot pushed the toy car, the
              object left". There the utilities of Tch and Pu tie at 1.00, so it is the search
              from Pu, not the maximum utility, that tells the robot to push.
    * HA = NegFeed(B): the pseudo-code has no branch. Reading: the previous status stands,
      with B struck out of what the robot was offering: from TB(...) (none left: Confused),
      or an unconfirmed intent B (then Confused). 1(b) P6: WB -> TB(Pu, Gr); Neg(Pu) ->
      TB(Gr); Neg(Gr) -> Confused.
    """
    cbkl = find_cbkl(hbkn)
    b = action.behaviour
    if action.kind is ActionKind.RIGHT_INTENT:
        return SearchResult(cbkl, Status.human_intent(b, confirmed=True))
    if action.kind is ActionKind.NEGATIVE:
        return SearchResult(cbkl, _after_negative(prev_status, b))
    if tuple(prev_cbkl) == cbkl:
        return SearchResult(cbkl, Status.confused())
    walked = [b]
    node = b
    while True:
        nb = next_behaviours(hbkn, node)
        if len(nb) > 1:
            return SearchResult(cbkl, Status.trial(nb), tuple(walked))
        if not nb:
            if len(walked) == 1 and action.kind is ActionKind.POSITIVE:
                return SearchResult(cbkl, Status.confused(), tuple(walked))
            return SearchResult(cbkl, Status.human_intent(node, confirmed=False), tuple(walked))
        node = nb[0]
        if node in walked:  # a cycle: nowhere new to go
            return SearchResult(cbkl, Status.confused(), tuple(walked))
        walked.append(node)


def _after_negative(prev: Status | None, behaviour: str) -> Status:
    if prev is None:
        return Status.confused()
    if prev.kind is StatusKind.TRIAL_BEHAVIOURS:
        rest = tuple(t for t in prev.trials if t != behaviour)
        return Status.trial(rest) if rest else Status.confused()
    if prev.kind is StatusKind.HUMAN_INTENT and not prev.confirmed and prev.intent == behaviour:
        return Status.confused()
    return prev


# --------------------------------------------------------------------------------------------
# Algorithm 5
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class ObjectInference:
    """INFER_INTENT_FROM_HBKN's answer: the HIO (or None), curStatus, and every objCBKL."""

    hio: str | None
    status: Status
    cbkls: Mapping[str, tuple[str, ...]]
    holders: tuple[str, ...]


def infer_intent_from_hbkn(hbkns: Mapping[str, HBKN], action: HumanAction) -> ObjectInference:
    """Algorithm 5, INFER_INTENT_FROM_HBKN(HBKN(for all O), HA).

    objCBKL(O) = FIND_CBKL(HBKN(O)) for every object. If HA's behaviour is in exactly one
    objCBKL, that object is the HIO and the status Human_Intent, with HI = the node of maximum
    utility in HBKN(HIO) (Fig. 3(b): "the behavior node that has the maximum utility of all
    the behavior nodes in HBKN(HIO) is inferred as HI"; a tie is broken by Table 1's order).
    In no objCBKL or in several: no object, Confused.

    Negative feedback names a behaviour the human does not want, which is no evidence for any
    object: Confused. The HBKNs are only read here (Fig. 3(b) learns nothing).
    """
    cbkls = {name: find_cbkl(net) for name, net in hbkns.items()}
    if action.kind is ActionKind.NEGATIVE:
        return ObjectInference(None, Status.confused(), cbkls, ())
    holders = tuple(name for name, link in cbkls.items() if action.behaviour in link)
    if len(holders) != 1:
        return ObjectInference(None, Status.confused(), cbkls, holders)
    hio = holders[0]
    intent = max_utility_nodes(hbkns[hio])[0]
    return ObjectInference(hio, Status.human_intent(intent, confirmed=False), cbkls, holders)
