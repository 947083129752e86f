"""Pipeline commands of the CLI, one module each.

Each module defines ``register(subparsers)``, which adds its parser and sets
``run`` to a function ``(args) -> exit code``.  Modules import nothing heavy
at module level, so ``owl2pddl --help`` stays fast; ``cli.py`` lists them in
``PIPELINE_COMMANDS``.
"""
