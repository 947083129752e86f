"""Instructions: wording templates, and the symbolic goal each one means.

The generator picks a goal *kind* and fills its slots from the scene; the
seed then picks one of the kind's wordings.  Every wording of a kind means
the same goal, so a controlled-language parser needs to know only the kinds
below (each instruction is one of these sentences, lower case, no final
full stop).

Noun phrases
    a block            ``the COLOUR block`` (COLOUR: red orange yellow lime green mint
                       cyan azure blue purple magenta pink)
    a disk             ``the smallest disk``, ``the largest disk``, ``the COLOUR disk``
    a peg              ``the POSITION peg``: left, middle, right (three pegs); left,
                       middle-left, middle-right, right (four); left, middle-left,
                       middle, middle-right, right (five) -- as seen in the image
    an item            ``the NOUN`` with NOUN the singular of its class (``NOUNS``);
                       used only where the scene holds one item of that class
    a class            ``all the PLURAL`` / ``every SINGULAR`` / ``each SINGULAR``, where
                       the class may be a leaf type or any type above it in the
                       domain (fruit, vegetable, cutlery, dish): "all the fruits"
                       means every item whose type is fruit or below
    a container        ``the bowl`` / ``the basket`` / ``the box``
    a place            ``the shelf``, ``the left side of the table``, ``the centre of
                       the table``, ``the right side of the table`` (table-left,
                       table-centre, table-right; left and right as seen in the image)
    a list             ``A and B`` / ``A, B and C``

Kinds, slots and meaning (the goal is the conjunction of the facts)

blocksworld
    stack       TOP BOTTOM   (on TOP BOTTOM)
    tower       T1 .. Tn     (on T1 T2) ... (on Tn-1 Tn), T1 on top, Tn at the bottom
    table       BLOCK        (ontable BLOCK)
    clear       BLOCK        (clear BLOCK)
    all-table   COLOUR       (ontable B) for every block B of that colour
hanoi
    tower-to    PEG          every disk on PEG, each on the next larger one:
                             (on Dn PEG) (on Dn-1 Dn) ... (on D1 D2), D1 the smallest
    gather      PEG          the same goal, worded for disks spread over several pegs
    disk-to     DISK PEG     (on DISK PEG): DISK directly on the (empty) peg
    clear-peg   PEG          (clear PEG)
object-arrangement
    class-in    CLASS CONT   (in I CONT) for every item I of CLASS (or below it)
    items-in    I1..In CONT  (in I CONT) for each listed item
    class-on    CLASS PLACE  (on I PLACE) for every item I of CLASS (or below it)
    items-on    I1..In PLACE (on I PLACE) for each listed item

The wordings of each kind are in :data:`TEMPLATES`; ``{slot}`` is filled
with words, ``{slot|SEP}`` joins a list with SEP, ``{slot|SEP|LAST}`` uses
LAST before the final element.
"""
from __future__ import annotations

import random
import re
from dataclasses import dataclass
from typing import Union

from .. import ir

Slot = Union[str, tuple[str, ...]]

TEMPLATES: dict[str, tuple[str, ...]] = {
    # blocksworld
    "stack": ("stack the {top} block on the {bottom} block",
              "put the {top} block on top of the {bottom} one",
              "place the {top} block onto the {bottom} block",
              "move the {top} block onto the {bottom} block"),
    "tower": ("build a tower with {tower| on top of }",
              "stack the blocks so that {pairs|, | and }",
              "make a tower of {upward|, | and } from the bottom up"),
    "table": ("put the {block} block on the table",
              "set the {block} block down on the table",
              "place the {block} block directly on the table"),
    "clear": ("clear the {block} block",
              "take everything off the {block} block",
              "make sure nothing is on the {block} block"),
    "all-table": ("put all the {colour} blocks on the table",
                  "put every {colour} block on the table",
                  "place each {colour} block on the table"),
    # hanoi
    "tower-to": ("move the whole tower to the {peg} peg",
                 "move all the disks to the {peg} peg",
                 "rebuild the tower on the {peg} peg"),
    "gather": ("stack all the disks on the {peg} peg",
               "gather every disk into one tower on the {peg} peg",
               "put all the disks onto the {peg} peg in one tower"),
    "disk-to": ("move the {disk} disk to the {peg} peg",
                "put the {disk} disk onto the {peg} peg",
                "place the {disk} disk on the {peg} peg"),
    "clear-peg": ("clear the {peg} peg",
                  "take every disk off the {peg} peg",
                  "empty the {peg} peg"),
    # object-arrangement
    "class-in": ("put all the {plural} in the {container}",
                 "put every {singular} into the {container}",
                 "place each {singular} in the {container}"),
    "items-in": ("place {items|, | and } in the {container}",
                 "put {items|, | and } into the {container}",
                 "move {items|, | and } to the {container}"),
    "class-on": ("put all the {plural} on {place}",
                 "put every {singular} onto {place}",
                 "place each {singular} on {place}"),
    "items-on": ("put {items|, | and } on {place}",
                 "place {items|, | and } onto {place}",
                 "move {items|, | and } to {place}"),
}

#: Class -> (singular, plural), as instructions spell them.
NOUNS: dict[str, tuple[str, str]] = {
    "apple": ("apple", "apples"), "banana": ("banana", "bananas"),
    "orange": ("orange", "oranges"), "lemon": ("lemon", "lemons"), "pear": ("pear", "pears"),
    "carrot": ("carrot", "carrots"), "tomato": ("tomato", "tomatoes"),
    "cucumber": ("cucumber", "cucumbers"), "fork": ("fork", "forks"),
    "knife": ("knife", "knives"), "spoon": ("spoon", "spoons"), "plate": ("plate", "plates"),
    "cup": ("cup", "cups"), "mug": ("mug", "mugs"), "bowl": ("bowl", "bowls"),
    "basket": ("basket", "baskets"), "box": ("box", "boxes"),
    "fruit": ("piece of fruit", "fruits"), "vegetable": ("vegetable", "vegetables"),
    "cutlery": ("piece of cutlery", "pieces of cutlery"), "dish": ("dish", "dishes"),
}

#: PDDL name of a place -> its noun phrase.
PLACES: dict[str, str] = {
    "table-left": "the left side of the table", "table-centre": "the centre of the table",
    "table-right": "the right side of the table",
}


def place_phrase(name: str, cls: str) -> str:
    return PLACES.get(name, f"the {cls}")


@dataclass(frozen=True)
class Goal:
    """A goal of one kind: its slots (name -> words or a list of words) and
    the ground facts it means."""

    kind: str
    slots: tuple[tuple[str, Slot], ...]
    facts: tuple[ir.Atom, ...]

    def slot(self, name: str) -> Slot:
        return dict(self.slots)[name]

    def to_dict(self) -> dict:
        return {"kind": self.kind,
                "slots": {k: (list(v) if isinstance(v, tuple) else v) for k, v in self.slots}}


def _derived(kind: str, slots: dict[str, Slot]) -> dict[str, Slot]:
    """Slots some wordings need that follow from the others."""
    if kind == "tower":
        tower = slots["tower"]
        slots = {**slots, "upward": tuple(reversed(tower)),
                 "pairs": tuple(f"{a} is on {b}" for a, b in zip(tower, tower[1:]))}
    return slots


_PLACEHOLDER = re.compile(r"\{(\w+)(?:\|([^|}]*))?(?:\|([^}]*))?\}")


def fill(template: str, slots: dict[str, Slot]) -> str:
    def one(match: re.Match) -> str:
        value = slots[match.group(1)]
        if isinstance(value, str):
            return value
        sep = match.group(2) if match.group(2) is not None else " "
        last = match.group(3) if match.group(3) is not None else sep
        return value[0] if len(value) == 1 else sep.join(value[:-1]) + last + value[-1]
    return _PLACEHOLDER.sub(one, template)


def word(goal: Goal, rng: random.Random) -> str:
    """One wording of ``goal``, picked by ``rng``."""
    template = rng.choice(TEMPLATES[goal.kind])
    return fill(template, _derived(goal.kind, dict(goal.slots)))


def wordings(goal: Goal) -> tuple[str, ...]:
    """Every wording of ``goal``, in template order."""
    slots = _derived(goal.kind, dict(goal.slots))
    return tuple(fill(t, slots) for t in TEMPLATES[goal.kind])
