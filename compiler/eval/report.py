"""Result documents -> the table in the paper's layout, as files.

    results --table--> Table(rows: domain x variant, then "all")
    Table --to_markdown / to_csv / to_json / to_png--> bytes, deterministic

Rows follow Table 2 of the paper: one per domain and variant (domains
sorted; variants plain, LO, MO, R, then any other sorted), each the mean
over its items, in percent; a last row ``all`` is the mean over every item.
Columns: the paper's F1 O/I/G, F_plan, F_syn, then ours: F_plan_gt,
equivalence and the aligned F1 O/I/G.  A metric that was not computed
(``--no-plan``) is empty, never 0.
"""
from __future__ import annotations

import csv
import io
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Optional, Sequence

from ..fsutil import atomic_write_bytes, atomic_write_text

#: (metric key, column heading), in table order.
COLUMNS = (
    ("f1_objects", "F1 O"), ("f1_init", "F1 I"), ("f1_goal", "F1 G"),
    ("f_plan", "F_plan"), ("f_syn", "F_syn"),
    ("f_plan_gt", "F_plan_gt"), ("equivalence", "Equiv"),
    ("f1_objects_aligned", "F1 O (al.)"), ("f1_init_aligned", "F1 I (al.)"),
    ("f1_goal_aligned", "F1 G (al.)"),
)
VARIANT_ORDER = ("plain", "LO", "MO", "R")
ALL = "all"


@dataclass(frozen=True)
class Row:
    domain: str
    variant: str
    n: int
    values: tuple[Optional[float], ...]  # percent, COLUMNS order; None: not computed


@dataclass(frozen=True)
class Table:
    rows: tuple[Row, ...]


def table(results: Iterable[dict]) -> Table:
    """Means per (domain, variant), then over everything, in percent."""
    results = list(results)
    groups: dict[tuple[str, str], list[dict]] = {}
    for doc in results:
        groups.setdefault((doc["domain"], doc["variant"]), []).append(doc)
    order = sorted(groups, key=lambda k: (k[0], _variant_rank(k[1]), k[1]))
    rows = [_row(d, v, groups[(d, v)]) for d, v in order]
    if results:
        rows.append(_row(ALL, "", results))
    return Table(tuple(rows))


def _variant_rank(variant: str) -> int:
    return VARIANT_ORDER.index(variant) if variant in VARIANT_ORDER else len(VARIANT_ORDER)


def _row(domain: str, variant: str, docs: Sequence[dict]) -> Row:
    values = []
    for key, _ in COLUMNS:
        xs = [doc["metrics"].get(key) for doc in docs]
        known = [x for x in xs if x is not None]
        values.append(round(100 * math.fsum(known) / len(known), 6) if known else None)
    return Row(domain, variant, len(docs), tuple(values))


def _cell(value: Optional[float]) -> str:
    return "" if value is None else f"{value:.1f}"


def to_markdown(t: Table) -> str:
    head = ["domain", "variant", "n", *(h for _, h in COLUMNS)]
    lines = ["| " + " | ".join(head) + " |",
             "|" + "|".join(["---", "---", "---:"] + ["---:"] * len(COLUMNS)) + "|"]
    for r in t.rows:
        cells = [r.domain, r.variant, str(r.n), *(_cell(v) for v in r.values)]
        lines.append("| " + " | ".join(cells) + " |")
    note = ("\nSolution quality (%), the mean over each row's items. F1 O/I/G, F_plan and "
            "F_syn as in the paper (Table 2); F_plan_gt, Equiv and the aligned F1 (al.) are "
            "stricter metrics of ours (docs/metrics.md).\n")
    return "\n".join(lines) + "\n" + note


def to_csv(t: Table) -> str:
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(["domain", "variant", "n", *(k for k, _ in COLUMNS)])
    for r in t.rows:
        writer.writerow([r.domain, r.variant, r.n, *(_cell(v) for v in r.values)])
    return buf.getvalue()


def to_json(t: Table) -> str:
    doc = {"format": 1, "unit": "percent", "columns": [k for k, _ in COLUMNS],
           "rows": [{"domain": r.domain, "variant": r.variant, "n": r.n,
                     **{k: v for (k, _), v in zip(COLUMNS, r.values)}} for r in t.rows]}
    return json.dumps(doc, indent=1, sort_keys=True) + "\n"


def write_reports(t: Table, out: str | Path) -> list[Path]:
    """``OUT/table.md``, ``.csv``, ``.json`` and ``.png``, each atomically."""
    from .plot import to_png

    out = Path(out)
    paths = []
    for name, text in (("table.md", to_markdown(t)), ("table.csv", to_csv(t)),
                       ("table.json", to_json(t))):
        atomic_write_text(out / name, text)
        paths.append(out / name)
    atomic_write_bytes(out / "table.png", to_png(t))
    paths.append(out / "table.png")
    return paths
