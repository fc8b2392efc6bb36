"""What a task's containers can hold: its substances, how each looks, and what two give together.

A task is data (DESIGN.md), down to its vocabulary of contents. A task file declares

    substances:
      tea: {colour: [0.62, 0.36, 0.12], form: liquid}
      milk: {colour: [0.97, 0.96, 0.92], form: liquid}
      milk_tea: {colour: [0.80, 0.62, 0.42], form: liquid}
    mixtures:
      - {of: [tea, milk], gives: milk_tea}

and everything else reads it from here: the loader checks that a prop `supplies` a declared
substance and that a container's `content` is one (or `empty`); the simulator paints a
container's content disc in the substance's colour and mixes by the declared table; the
object layer learns each content's look from the scene painted that way (the IRL paper's
object attributes, Fig. 7, read from the overhead camera); the intention model's `content`
features take their values from the same names.

Mixing (`Substances.mix`): a container that is empty takes what is added; more of what a
content is made of changes nothing (water on water_coffee stays water_coffee); otherwise the
declared mixture of the two, or failing that the declared substance made of exactly the
ingredients of both (tea + milk gives milk_tea, so milk_tea + sugar may give sweet_milk_tea
whichever way round they went in). No declared result: `mix` says None, and the container
keeps what it holds.
"""

from __future__ import annotations

from dataclasses import dataclass, field

#: The content of a container that holds nothing (a reserved word: no substance is called so).
EMPTY = "empty"
#: How a substance is given: a liquid is poured from a spout, a solid spooned from an opening.
FORMS = ("liquid", "solid")
#: The links a container's model needs: the disc its content is painted on, its mouth.
CONTAINER_LINKS = ("content", "opening")
#: The links a source's model needs, by the form of what it supplies: a liquid's spout; a
#: solid's mouth, and the surface a spoon dips to.
SOURCE_LINKS = {"liquid": ("spout",), "solid": ("opening", "powder")}


@dataclass(frozen=True)
class Substance:
    """One declared substance: its `colour` as the camera sees it (RGBA in 0..1), its `form`,
    and the base substances it is made of (itself, unless a mixture gives it)."""

    name: str
    colour: tuple[float, float, float, float]
    form: str
    ingredients: tuple[str, ...]


@dataclass(frozen=True)
class Mixture:
    """Two contents that give a third when they meet in a container."""

    of: tuple[str, str]
    gives: str


@dataclass(frozen=True)
class Substances:
    """A task's substances by name, in the order the task file declares them, and its mixtures."""

    by_name: dict[str, Substance] = field(default_factory=dict)
    mixtures: tuple[Mixture, ...] = ()

    @property
    def contents(self) -> tuple[str, ...]:
        """Everything a container can hold: empty, then each substance in declared order."""
        return (EMPTY, *self.by_name)

    def __bool__(self) -> bool:
        return bool(self.by_name)

    def __contains__(self, name: object) -> bool:
        return name in self.by_name

    def colour(self, content: str) -> tuple[float, float, float, float] | None:
        """The colour a content is painted in (None for empty: a container shows its own)."""
        substance = self.by_name.get(content)
        return None if substance is None else substance.colour

    def form(self, name: str) -> str | None:
        substance = self.by_name.get(name)
        return None if substance is None else substance.form

    def mix(self, content: str, added: str) -> str | None:
        """What a container holding `content` holds once `added` went in (None: the task
        declares nothing the two give)."""
        if content == EMPTY:
            return added
        have, more = self._made_of(content), self._made_of(added)
        if more <= have:
            return content
        for mixture in self.mixtures:
            if set(mixture.of) == {content, added}:
                return mixture.gives
        union = have | more
        return next((s.name for s in self.by_name.values() if set(s.ingredients) == union), None)

    def _made_of(self, name: str) -> frozenset[str]:
        substance = self.by_name.get(name)
        return frozenset(substance.ingredients) if substance is not None else frozenset((name,))


def ingredients(substances: dict[str, tuple], mixtures: list[tuple[tuple[str, str], str]]) -> dict[str, tuple[str, ...]]:
    """Each substance's base ingredients: a substance no mixture gives is its own; one a
    mixture gives is made of what its two parts are made of. Assumes the mixtures were
    checked to form no cycle (`cycle`)."""
    gives = {}
    for of, result in mixtures:
        gives.setdefault(result, of)
    out: dict[str, tuple[str, ...]] = {}

    def made_of(name: str, seen: tuple[str, ...] = ()) -> frozenset[str]:
        if name in out:
            return frozenset(out[name])
        if name not in gives or name in seen:
            return frozenset((name,))
        parts = frozenset().union(*(made_of(p, (*seen, name)) for p in gives[name]))
        out[name] = tuple(sorted(parts))
        return parts

    for name in substances:
        out[name] = tuple(sorted(made_of(name)))
    return out


def cycle(mixtures: list[tuple[tuple[str, str], str]]) -> list[str] | None:
    """A substance that a chain of mixtures makes out of itself (milk_tea from milk_tea and
    tea), as the chain, or None."""
    parts: dict[str, set[str]] = {}
    for of, result in mixtures:
        parts.setdefault(result, set()).update(of)

    def visit(name: str, path: list[str]) -> list[str] | None:
        for part in sorted(parts.get(name, ())):
            if part in path:
                return [*path[path.index(part):], part]
            found = visit(part, [*path, part])
            if found:
                return found
        return None

    for result in sorted(parts):
        found = visit(result, [result])
        if found:
            return found
    return None
