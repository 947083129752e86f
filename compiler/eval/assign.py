"""The assignment problem (Hungarian algorithm), exact and deterministic.

    integer weights W[r][c] --max_weight_assignment--> column of each row

Kuhn-Munkres with potentials (Jonker-Volgenant style shortest augmenting
paths), O(rows^2 * cols) for rows <= cols; a wider-than-tall matrix is
solved transposed.  Integer weights keep it exact; ties go to the lowest
column index met first, so the same matrix gives the same assignment.
Written here rather than imported: scipy is not a dependency of owl2pddl,
and the matrices (objects of one problem) are small.
"""
from __future__ import annotations

from typing import Optional, Sequence


def max_weight_assignment(weights: Sequence[Sequence[int]]) -> list[Optional[int]]:
    """For each row, the column it is assigned (``None`` when there are more
    rows than columns and the row is left out), maximising the total weight
    over assignments that match ``min(rows, cols)`` pairs."""
    rows = len(weights)
    cols = len(weights[0]) if rows else 0
    if any(len(r) != cols for r in weights):
        raise ValueError("weights must be a rectangular matrix")
    if rows == 0 or cols == 0:
        return [None] * rows
    if rows > cols:
        by_col = _min_cost([[-weights[r][c] for r in range(rows)] for c in range(cols)])
        out: list[Optional[int]] = [None] * rows
        for c, r in enumerate(by_col):
            out[r] = c
        return out
    return list(_min_cost([[-w for w in row] for row in weights]))


def _min_cost(cost: list[list[int]]) -> list[int]:
    """Rows <= columns; the column of each row in a least-cost assignment.

    Arrays are 1-based as in the textbook form: ``match[j]`` is the row
    holding column ``j`` (0: free), ``u``/``v`` the row/column potentials."""
    n, m = len(cost), len(cost[0])
    inf = float("inf")
    u, v = [0] * (n + 1), [0] * (m + 1)
    match, way = [0] * (m + 1), [0] * (m + 1)
    for i in range(1, n + 1):
        match[0], j0 = i, 0
        minv, used = [inf] * (m + 1), [False] * (m + 1)
        while True:  # grow a shortest augmenting path from row i
            used[j0] = True
            i0, delta, j1 = match[j0], inf, 0
            for j in range(1, m + 1):
                if used[j]:
                    continue
                reduced = cost[i0 - 1][j - 1] - u[i0] - v[j]
                if reduced < minv[j]:
                    minv[j], way[j] = reduced, j0
                if minv[j] < delta:
                    delta, j1 = minv[j], j
            for j in range(m + 1):
                if used[j]:
                    u[match[j]] += delta
                    v[j] -= delta
                else:
                    minv[j] -= delta
            j0 = j1
            if match[j0] == 0:
                break
        while j0:  # flip the path
            j1 = way[j0]
            match[j0] = match[j1]
            j0 = j1
    out = [0] * n
    for j in range(1, m + 1):
        if match[j]:
            out[match[j] - 1] = j - 1
    return out
