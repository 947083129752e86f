"""Point-cloud geometry for the classical detector: numpy only.

    depth + camera --backproject--> world points (H x W x 3)
    points --support_height--> the table plane's height
    points --voxel_components--> which points belong together (3D connectivity)
    points --fit_circle / fit_sphere / extents--> centres, radii, sizes

Connected components are computed by label propagation with pointer
jumping over neighbour pairs, fully vectorised: no recursion, no Python
loop over pixels, and the same labels for the same input.
"""
from __future__ import annotations

from typing import Any

from .base import CameraModel


def backproject(depth, camera: CameraModel):
    """Depth (metres along the optical axis, H x W) -> world points
    (H x W x 3), through the camera's view and projection matrices."""
    import numpy as np

    h, w = depth.shape
    view = np.asarray(camera.view_matrix, dtype=np.float64).reshape(4, 4).T
    proj = np.asarray(camera.projection_matrix, dtype=np.float64).reshape(4, 4).T
    cols = (np.arange(w) + 0.5) / w * 2 - 1
    rows = 1 - (np.arange(h) + 0.5) / h * 2
    d = np.asarray(depth, dtype=np.float64)
    # A perspective matrix maps eye (x, y, -d) to ndc (P00 x / d + P02, P11 y / d + P12).
    x_eye = (cols[None, :] - proj[0, 2]) * d / proj[0, 0]
    y_eye = (rows[:, None] - proj[1, 2]) * d / proj[1, 1]
    eye = np.stack([x_eye, y_eye, -d, np.ones_like(d)], axis=-1)
    world = eye @ np.linalg.inv(view).T
    return world[..., :3]


def support_height(z, valid, bin_size: float = 0.002) -> float:
    """The height of the dominant horizontal surface (the table): the mode
    of the points' heights."""
    import numpy as np

    values = np.asarray(z)[valid]
    if values.size == 0:
        return 0.0
    lo = np.floor(values.min() / bin_size)
    counts = np.bincount(np.floor(values / bin_size - lo).astype(np.int64))
    peak = int(np.argmax(counts))
    near = values[np.abs(values - (lo + peak + 0.5) * bin_size) <= bin_size]
    return float(np.median(near))


def connected_components(n: int, a, b):
    """Labels 0..k-1 for ``n`` nodes joined by the edges ``a[i]-b[i]``;
    components are numbered by their smallest node."""
    import numpy as np

    labels = np.arange(n, dtype=np.int64)
    a = np.asarray(a, dtype=np.int64)
    b = np.asarray(b, dtype=np.int64)
    while True:
        low = np.minimum(labels[a], labels[b])
        new = labels.copy()
        np.minimum.at(new, a, low)
        np.minimum.at(new, b, low)
        new = new[new]  # pointer jumping: follow each label to its own label
        while True:
            jumped = new[new]
            if np.array_equal(jumped, new):
                break
            new = jumped
        if np.array_equal(new, labels):
            break
        labels = new
    _, dense = np.unique(labels, return_inverse=True)
    return dense.reshape(-1)


def voxel_components(points, voxel: float = 0.006):
    """Component labels (one per point) for points that touch in 3D: two
    points belong together when their voxels are 26-neighbours."""
    import numpy as np

    pts = np.asarray(points, dtype=np.float64)
    if len(pts) == 0:
        return np.zeros(0, dtype=np.int64)
    cells = np.floor(pts / voxel).astype(np.int64)
    cells -= cells.min(axis=0)
    span = cells.max(axis=0) + 3
    keys = ((cells[:, 0] + 1) * span[1] + cells[:, 1] + 1) * span[2] + cells[:, 2] + 1
    unique, inverse = np.unique(keys, return_inverse=True)
    inverse = inverse.reshape(-1)
    a_all, b_all = [], []
    for dx in (-1, 0, 1):
        for dy in (-1, 0, 1):
            for dz in (-1, 0, 1):
                if (dx, dy, dz) <= (0, 0, 0):
                    continue  # each pair once
                step = (dx * span[1] + dy) * span[2] + dz
                where = np.searchsorted(unique, unique + step)
                where = np.minimum(where, len(unique) - 1)
                hit = unique[where] == unique + step
                a_all.append(np.nonzero(hit)[0])
                b_all.append(where[hit])
    labels = connected_components(len(unique), np.concatenate(a_all), np.concatenate(b_all))
    return labels[inverse]


def image_components(mask):
    """Component labels over an H x W boolean mask (4-neighbours); -1
    outside the mask."""
    import numpy as np

    mask = np.asarray(mask, dtype=bool)
    index = -np.ones(mask.shape, dtype=np.int64)
    index[mask] = np.arange(int(mask.sum()))
    right = mask[:, :-1] & mask[:, 1:]
    down = mask[:-1, :] & mask[1:, :]
    a = np.concatenate([index[:, :-1][right], index[:-1, :][down]])
    b = np.concatenate([index[:, 1:][right], index[1:, :][down]])
    out = -np.ones(mask.shape, dtype=np.int64)
    out[mask] = connected_components(int(mask.sum()), a, b)
    return out


def fit_circle(xy) -> tuple[float, float, float]:
    """Least-squares circle (cx, cy, r) through 2D points (Kasa's method):
    good on an arc, which is all a camera sees of a cylinder."""
    import numpy as np

    xy = np.asarray(xy, dtype=np.float64)
    m = xy.mean(axis=0)
    x, y = (xy - m).T
    a = np.c_[x, y, np.ones_like(x)]
    sol, *_ = np.linalg.lstsq(a, x * x + y * y, rcond=None)
    cx, cy = sol[0] / 2, sol[1] / 2
    r = float(np.sqrt(max(sol[2] + cx * cx + cy * cy, 0.0)))
    return float(cx + m[0]), float(cy + m[1]), r


def fit_sphere(points) -> tuple[tuple[float, float, float], float, float]:
    """Least-squares sphere: (centre, radius, rms residual)."""
    import numpy as np

    pts = np.asarray(points, dtype=np.float64)
    m = pts.mean(axis=0)
    q = pts - m
    a = np.c_[2 * q, np.ones(len(q))]
    sol, *_ = np.linalg.lstsq(a, (q * q).sum(axis=1), rcond=None)
    centre = sol[:3]
    r = float(np.sqrt(max(sol[3] + centre @ centre, 0.0)))
    residual = float(np.sqrt(np.mean((np.linalg.norm(q - centre, axis=1) - r) ** 2)))
    return tuple(float(c) for c in centre + m), r, residual


def extents(xy, low: float = 2.0, high: float = 98.0) -> tuple[Any, Any, tuple[float, float]]:
    """Principal axes of 2D points: (centre of the extent box, unit major
    axis, (length along the major axis, length across it)), using
    percentiles so that a few stray points do not count."""
    import numpy as np

    xy = np.asarray(xy, dtype=np.float64)
    m = xy.mean(axis=0)
    if len(xy) < 3:
        return m, np.array([1.0, 0.0]), (0.0, 0.0)
    cov = np.cov((xy - m).T)
    values, vectors = np.linalg.eigh(cov)
    major = vectors[:, int(np.argmax(values))]
    if major[0] < 0 or (major[0] == 0 and major[1] < 0):
        major = -major  # a fixed sign, so the answer is deterministic
    minor = np.array([-major[1], major[0]])
    u = (xy - m) @ major
    v = (xy - m) @ minor
    u0, u1 = np.percentile(u, [low, high])
    v0, v1 = np.percentile(v, [low, high])
    centre = m + major * (u0 + u1) / 2 + minor * (v0 + v1) / 2
    return centre, major, (float(u1 - u0), float(v1 - v0))


def box_extents(xy, low: float = 1.0, high: float = 99.0, step_deg: float = 3.0):
    """The smallest-area rectangle around 2D points (over yaws in
    ``step_deg`` steps, percentiles for the edges): (centre, yaw in
    [0, 90) degrees as radians, (length along yaw, length across))."""
    import numpy as np

    xy = np.asarray(xy, dtype=np.float64)
    best = None
    for deg in np.arange(0.0, 90.0, step_deg):
        a = np.radians(deg)
        u = xy @ np.array([np.cos(a), np.sin(a)])
        v = xy @ np.array([-np.sin(a), np.cos(a)])
        (u0, u1), (v0, v1) = np.percentile(u, [low, high]), np.percentile(v, [low, high])
        area = (u1 - u0) * (v1 - v0)
        if best is None or area < best[0] - 1e-12:
            best = (area, a, u0, u1, v0, v1)
    _, a, u0, u1, v0, v1 = best
    along, across = np.array([np.cos(a), np.sin(a)]), np.array([-np.sin(a), np.cos(a)])
    centre = along * (u0 + u1) / 2 + across * (v0 + v1) / 2
    return centre, float(a), (float(u1 - u0), float(v1 - v0))


def fit_circle_radius(xy, radius: float, iterations: int = 20) -> tuple[float, float]:
    """The centre of a circle of known ``radius`` through 2D points (Gauss-
    Newton from their mean): for a thin rod, of which a camera sees one
    side, so the plain mean lies off the axis."""
    import numpy as np

    xy = np.asarray(xy, dtype=np.float64)
    c = xy.mean(axis=0)
    for _ in range(iterations):
        d = xy - c
        dist = np.maximum(np.linalg.norm(d, axis=1), 1e-9)
        residual = dist - radius
        jac = -d / dist[:, None]
        step, *_ = np.linalg.lstsq(jac, -residual, rcond=None)
        c = c + step
        if np.linalg.norm(step) < 1e-7:
            break
    return float(c[0]), float(c[1])
