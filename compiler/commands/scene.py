"""``owl2pddl scene``: generate benchmark scenes (pybullet, headless).

    owl2pddl scene --domain blocksworld --variant R --seed 7 -o DIR
    owl2pddl scene --domain all --variant all --count 20 --suite DIR

One scene goes to ``DIR`` (the scene-folder format of ``owl2pddl.sim``); a
suite holds ``--count`` seeds (from ``--seed`` on) for every domain and
variant asked, each in ``DIR/<domain>-<variant>-<seed>/``.
"""
from __future__ import annotations

import argparse
import sys

DOMAIN_IDS = ("blocksworld", "hanoi", "object-arrangement")
VARIANT_IDS = ("plain", "LO", "MO", "R")


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "scene", help="generate a pybullet scene: image, depth, instruction, true problem",
        description="Build a tabletop scene in pybullet (headless), render it from the fixed "
                    "camera and write the scene folder: rgb.png, depth.npy, segmentation.npy, "
                    "camera.json, scene.json, instruction.txt and the ground-truth problem.pddl. "
                    "The same seed always gives the same files.")
    p.add_argument("--domain", action="append", required=True, metavar="ID",
                   help=f"KB id of the domain: {', '.join(DOMAIN_IDS)}, or all (repeatable)")
    p.add_argument("--variant", action="append", metavar="V",
                   help="plain, LO (many objects), MO (several of one kind), R (objects "
                        "already stacked or contained), or all (repeatable; default plain)")
    p.add_argument("--seed", type=int, default=0, metavar="N",
                   help="the seed (default 0); with --suite, the first seed")
    p.add_argument("--objects", type=int, metavar="K",
                   help="how many movable objects (blocks, disks, items); default: the variant draws")
    where = p.add_mutually_exclusive_group(required=True)
    where.add_argument("-o", "--output", metavar="DIR", help="write one scene folder here")
    where.add_argument("--suite", metavar="DIR",
                       help="write a suite: one folder per domain, variant and seed under DIR")
    p.add_argument("--count", type=_positive, default=1, metavar="K",
                   help="with --suite: how many seeds per domain and variant (default 1)")
    p.set_defaults(run=run)


def _positive(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, not {value}")
    return value


def _expand(values, every: tuple[str, ...], default: tuple[str, ...]) -> list[str]:
    out: list[str] = []
    for value in values or default:
        for v in (every if value == "all" else (value,)):
            if v not in out:
                out.append(v)
    return out


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from ..errors import Owl2PddlError
    from ..sim.scene import generate, scene_name, write_scene

    domains = _expand(args.domain, DOMAIN_IDS, DOMAIN_IDS)
    variants = _expand(args.variant, VARIANT_IDS, ("plain",))
    if args.output is not None:
        if len(domains) != 1 or len(variants) != 1:
            raise Owl2PddlError("-o writes one scene: give one --domain and one --variant "
                                "(or use --suite DIR for several)")
        scene = generate(domains[0], variants[0], args.seed, args.objects)
        write_scene(scene, args.output)
        print(f"wrote {args.output}: {scene.name}: {scene.instruction}")
        return 0
    root = Path(args.suite)
    made = 0
    for domain in domains:
        for variant in variants:
            for seed in range(args.seed, args.seed + args.count):
                scene = generate(domain, variant, seed, args.objects)
                write_scene(scene, root / scene_name(domain, variant, seed))
                made += 1
        print(f"{domain}: {len(variants) * args.count} scene(s)", file=sys.stderr)
    print(f"wrote {made} scene(s) under {root}")
    return 0
