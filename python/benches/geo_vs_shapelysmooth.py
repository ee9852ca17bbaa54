"""cardinal_tess.geo.smooth against shapelysmooth's catmull_rom_smooth, shapely objects in and out.

    python benches/geo_vs_shapelysmooth.py [--lines 100000] [--vertices 50] [--subdivs 10]
           [--shapelysmooth-lines 100000] [--backend cpu]

Random-walk LineStrings (float64). Reports, side by side in one run:

- throughput: output points per second of both, at equal subdivisions (uniform, alpha 0: each
  segment split in `subdivs`), medians of three runs (shapelysmooth: one run over its lines,
  one geometry per call, as its API takes them), and the ratio;
- agreement where the definitions coincide: interior segments of open lines (shapelysmooth
  takes the point after an end as the phantom before it, so its end tangents vanish, where ours
  reflect) and whole closed rings: the largest difference over the extent;
- our tolerance mode beside the fixed count: the worst deviation of the fixed-count polyline
  from the curve (measured densely in f64), then our vertex count at that tolerance and its own
  worst deviation.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np
import shapely
import shapelysmooth

import cardinal_tess
from cardinal_tess.geo import smooth


def walks(lines, vertices, seed=1):
    rng = np.random.default_rng(seed)
    return np.cumsum(rng.normal(size=(lines, vertices, 2)), axis=1)


def median_seconds(f, runs=3):
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        f()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def points_of(geoms):
    return int(shapely.get_num_coordinates(geoms).sum())


def coefficients(window, k=0.5):
    pm, p0, p1, p2 = (window[..., j, :] for j in range(4))
    return (
        p0,
        -k * pm + k * p1,
        2 * k * pm + (k - 3) * p0 + (3 - 2 * k) * p1 - k * p2,
        -k * pm + (2 - k) * p0 + (k - 2) * p1 + k * p2,
    )


def deviation(p, segment, u, dense=32):
    """The worst distance from the curve of control points p (reflect ends) to the polyline of
    its samples (segment, u in order), over every chord, the curve taken at `dense` points a
    chord, in f64."""
    ext = np.concatenate([[2 * p[0] - p[1]], p, [2 * p[-1] - p[-2]]])
    windows = np.stack([ext[i : i + 4] for i in range(len(p) - 1)])
    c0, c1, c2, c3 = coefficients(windows)
    s = segment.astype(np.int64)
    u = u.astype(np.float64)
    # A chord from sample i to i + 1 (the end point's u is 1 on the last segment).
    a_s, a_u, b_u = s[:-1], u[:-1], np.where(s[1:] == s[:-1], u[1:], 1.0)
    f = lambda seg, t: c0[seg] + t * c1[seg] + t**2 * c2[seg] + t**3 * c3[seg]  # noqa: E731
    a, b = f(a_s, a_u[:, None])[:, None, :], f(a_s, b_u[:, None])[:, None, :]
    ts = a_u[:, None] + (b_u - a_u)[:, None] * np.linspace(0, 1, dense)[None, :]
    x = f(a_s[:, None], ts[..., None])
    d = b - a
    along = np.clip(np.sum((x - a) * d, axis=-1) / np.maximum(np.sum(d * d, axis=-1), 1e-300), 0, 1)
    return float(np.max(np.linalg.norm(x - (a + along[..., None] * d), axis=-1)))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--lines", type=int, default=100_000)
    parser.add_argument("--vertices", type=int, default=50)
    parser.add_argument("--subdivs", type=int, default=10)
    parser.add_argument("--shapelysmooth-lines", type=int, default=None, help="default: --lines")
    parser.add_argument("--backend", default="cpu", choices=["auto", "gpu", "cpu"])
    args = parser.parse_args()
    s = args.subdivs
    lines = shapely.linestrings(walks(args.lines, args.vertices))

    ours = smooth(lines, samples=s, backend=args.backend)
    ours_seconds = median_seconds(lambda: smooth(lines, samples=s, backend=args.backend))
    ours_rate = points_of(ours) / ours_seconds
    theirs_lines = lines[: args.shapelysmooth_lines or args.lines]
    start = time.perf_counter()
    theirs = [shapelysmooth.catmull_rom_smooth(g, alpha=0.0, subdivs=s) for g in theirs_lines]
    theirs_seconds = time.perf_counter() - start
    theirs_rate = points_of(np.array(theirs, dtype=object)) / theirs_seconds
    print(f"{args.lines} lines of {args.vertices} vertices, {s} subdivisions a segment, backend {args.backend}")
    print(f"  cardinal_tess.geo.smooth:        {ours_seconds:8.3f} s  {ours_rate / 1e6:8.2f} M points/s")
    print(f"  shapelysmooth ({len(theirs_lines)} lines): {theirs_seconds:8.3f} s  {theirs_rate / 1e6:8.2f} M points/s")
    print(f"  ratio: {ours_rate / theirs_rate:.1f}x")

    # Agreement on interior segments (1 .. n-3) of open lines, and on whole rings.
    worst = 0.0
    for a, b in zip(ours[: len(theirs)], theirs):
        pa, pb = np.array(a.coords), np.array(b.coords)
        extent = np.ptp(pa, axis=0).max()
        worst = max(worst, np.abs(pa[s : -s] - pb[s : -s]).max() / extent)
    rng = np.random.default_rng(2)
    centres = rng.uniform(-100, 100, size=(2000, 2))
    rings = [shapely.Polygon(c + rng.uniform(1, 2, size=(9, 1)) * np.c_[np.cos(t), np.sin(t)])
             for c, t in zip(centres, np.sort(rng.uniform(0, 2 * np.pi, size=(2000, 9)), axis=1))]
    rings = [r for r in rings if r.is_valid]
    ring_worst = 0.0
    for a, b in zip(smooth(rings, samples=s, backend="cpu"), (shapelysmooth.catmull_rom_smooth(r, 0.0, s) for r in rings)):
        pa, pb = np.array(a.exterior.coords), np.array(b.exterior.coords)
        if len(pa) == len(pb):
            ring_worst = max(ring_worst, np.abs(pa - pb).max() / np.ptp(pa, axis=0).max())
        else:
            ring_worst = np.inf
    print(f"  agreement: interior segments {worst:.2e}, {len(rings)} closed rings {ring_worst:.2e} (of the extent)")

    # Tolerance mode beside the fixed count, on the first 1000 lines.
    sample = walks(args.lines, args.vertices)[:1000]
    fixed_worst, fixed_count, tol_counts, tol_worst = 0.0, 0, 0, 0.0
    for p in sample:
        t = cardinal_tess.tessellate(p, samples=s, backend="cpu")
        fixed_worst = max(fixed_worst, deviation(p, t.segment, t.u))
        fixed_count += len(t.points)
    for p in sample:
        t = cardinal_tess.tessellate(p, tolerance=fixed_worst, backend="cpu")
        tol_worst = max(tol_worst, deviation(p, t.segment, t.u))
        tol_counts += len(t.points)
    print(
        f"  1000 lines: {s} a segment gives {fixed_count} points, worst deviation {fixed_worst:.4g}; "
        f"tolerance {fixed_worst:.4g} gives {tol_counts} ({tol_counts / fixed_count:.2f}x), worst {tol_worst:.4g}"
    )


if __name__ == "__main__":
    main()
