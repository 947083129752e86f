"""Breadcrumbs: where in a domain or problem a walker stands.

A crumb is a linked list ``(label, parent)`` so that descending one level
costs O(1) however deep the formula; it is turned into the list of labels
(``bw:stack > precondition > and[1] > atom(on)``) only when an error is
raised.
"""
from __future__ import annotations

from typing import NoReturn, Optional

from ..errors import KBError

Crumb = Optional[tuple]  # (label: str, parent: Crumb)


def push(crumb: Crumb, label: str) -> Crumb:
    return (label, crumb)


def trail(crumb: Crumb) -> list[str]:
    labels = []
    while crumb is not None:
        labels.append(crumb[0])
        crumb = crumb[1]
    labels.reverse()
    return labels


def fail(crumb: Crumb, message: str) -> NoReturn:
    raise KBError(message, breadcrumb=trail(crumb))
