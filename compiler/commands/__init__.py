"""Pipeline commands of the CLI, one module each.

Each module here defines ``register(subparsers)``, which adds its parser
and sets ``run`` to a function ``(args) -> exit code``.  Modules import
nothing heavy at module level, so ``owl2pddl --help`` stays fast.
:func:`register_all` adds them in the order of ``ORDER``, then any other
module found here, by name.
"""
from __future__ import annotations

import importlib
import pkgutil

#: The order the pipeline's commands appear in ``owl2pddl --help``.
ORDER = ("prompt", "problem", "plan", "run", "scene", "eval")


def register_all(subparsers) -> None:
    found = {m.name for m in pkgutil.iter_modules(__path__) if not m.name.startswith("_")}
    for name in [n for n in ORDER if n in found] + sorted(found - set(ORDER)):
        importlib.import_module(f"{__name__}.{name}").register(subparsers)
