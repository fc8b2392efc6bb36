"""A person in the seat, as the tests script one: the commands a browser sends (moves, presses of
F, gestures), each carried out by the app's loop ticking at 30 Hz until the hand is still."""

from __future__ import annotations

from testbed.contract.snapshot import Pose
from testbed.viewer.state import MoveHand, RestHand, ShapeHand, TakeSeat


class Person:
    def __init__(self, app):
        self.app = app

    @property
    def world(self):
        return self.app.world

    def sit(self) -> None:
        self.app.apply(TakeSeat())

    def wait(self, seconds: float) -> None:
        for _ in range(int(seconds * 30)):
            self.app.tick(1 / 30)

    def until_still(self, extra: float = 0.3) -> None:
        while self.world.human.person.busy:
            self.app.tick(1 / 30)
        self.wait(extra)

    def send(self, command) -> None:
        self.app.apply(command)
        self.until_still(0.1)

    def stack(self, colour: str, rest: float = 0.5, think: float = 0.0) -> None:
        """Over the cube, `think` seconds there with the open hand still (a person making up
        their mind), down 7 presses of F, Grip, up, over the stack, down onto it, open, up,
        back home (the rest key), and `rest` seconds there (under 1.2 s: not a stop)."""
        world = self.world
        cube = world.props[f"cube_{colour}"]
        over = world.human.approach(cube)
        self.send(MoveHand(goal=tuple(over)))
        self.wait(think)
        for _ in range(7):
            self.app.apply(MoveHand(delta=(0, 0, -0.01, 0, 0, 0)))
        self.until_still()
        self.send(ShapeHand("Grip"))
        self.send(MoveHand(goal=tuple(over + [0, 0, 0.08, 0, 0, 0])))
        xy = world.task.places["stack"]
        z = world.support_height(xy, exclude=cube.name) + float(cube.pose().position[2] - cube.aabb()[0][2]) + 0.004
        low = world.human.hand.drive_holding(Pose((xy[0], xy[1], z), cube.pose().orientation))
        self.send(MoveHand(goal=tuple(low + [0, 0, 0.08, 0, 0, 0])))
        self.send(MoveHand(goal=tuple(low)))
        self.send(ShapeHand("Empty"))
        self.send(MoveHand(goal=tuple(low + [0, 0, 0.1, 0, 0, 0])))
        self.app.apply(RestHand())
        self.until_still(rest)
