"""A NumPy implementation of the uniform cardinal basis (docs/CURVES.md), in float64, that the
package's results are tested against: F(u) = C0 + u C1 + u^2 C2 + u^3 C3 with
C0 = P_i, C1 = -k P_{i-1} + k P_{i+1}, C2 = 2k P_{i-1} + (k-3) P_i + (3-2k) P_{i+1} - k P_{i+2},
C3 = -k P_{i-1} + (2-k) P_i + (k-2) P_{i+1} + k P_{i+2}."""

import numpy as np

# Relative tolerance of float32 results against this float64 reference, times the extent (as
# the Rust tests' RELATIVE_TOLERANCE).
RELATIVE_TOLERANCE = 4e-6


def windows(p: np.ndarray, ends: str) -> np.ndarray:
    """The (segments, 4, D) control-point windows P_{i-1}, P_i, P_{i+1}, P_{i+2} of a curve."""
    n = len(p)
    if ends == "reflect":
        ext = np.concatenate([[2 * p[0] - p[1]], p, [2 * p[-1] - p[-2]]])
    elif ends == "clamp":
        ext = np.concatenate([[p[0]], p, [p[-1]]])
    elif ends == "phantom":
        ext = p
    elif ends == "closed":
        idx = (np.arange(n)[:, None] + np.arange(-1, 3)[None, :]) % n
        return p[idx]
    else:
        raise ValueError(ends)
    segments = len(ext) - 3
    return np.stack([ext[i : i + 4] for i in range(segments)])


def sample_u(samples: int) -> np.ndarray:
    """u = j / S as the library computes it (in float32), j = 0..S-1."""
    return np.arange(samples, dtype=np.float32) / np.float32(samples)


def coefficients(w: np.ndarray, k: float):
    pm, p0, p1, p2 = (w[:, j] for j in range(4))
    c0 = p0
    c1 = -k * pm + k * p1
    c2 = 2 * k * pm + (k - 3) * p0 + (3 - 2 * k) * p1 - k * p2
    c3 = -k * pm + (2 - k) * p0 + (k - 2) * p1 + k * p2
    return c0, c1, c2, c3


def curve(p, k=0.5, samples=16, ends="reflect"):
    """(points, tangents, segment, u) of one curve, float64."""
    p = np.asarray(p, dtype=np.float64)
    w = windows(p, ends)
    c0, c1, c2, c3 = coefficients(w, k)
    u32 = sample_u(samples)
    u = u32.astype(np.float64)[None, :, None]
    pts = c0[:, None] + u * c1[:, None] + u**2 * c2[:, None] + u**3 * c3[:, None]
    tan = c1[:, None] + 2 * u * c2[:, None] + 3 * u**2 * c3[:, None]
    d = p.shape[1]
    segs = len(w)
    pts, tan = pts.reshape(-1, d), tan.reshape(-1, d)
    segment = np.repeat(np.arange(segs, dtype=np.int32), samples)
    us = np.tile(u32, segs)
    if ends != "closed":
        end = c1[-1] + 2 * c2[-1] + 3 * c3[-1]
        pts = np.concatenate([pts, [p[-2] if ends == "phantom" else p[-1]]])
        tan = np.concatenate([tan, [end]])
        segment = np.concatenate([segment, [segs - 1]]).astype(np.int32)
        us = np.concatenate([us, [np.float32(1)]]).astype(np.float32)
    return pts, tan, segment, us


def batch(points, offsets, **kw):
    """The reference for a flat batch: (points, tangents, offsets, curve, segment, u)."""
    parts = [curve(points[a:b], **kw) for a, b in zip(offsets[:-1], offsets[1:])]
    counts = [len(x[0]) for x in parts]
    out_offsets = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
    d = points.shape[1]
    cat = lambda i, dt: np.concatenate([x[i] for x in parts]).astype(dt) if parts else np.zeros((0,), dt)  # noqa: E731
    return (
        np.concatenate([x[0] for x in parts]) if parts else np.zeros((0, d)),
        np.concatenate([x[1] for x in parts]) if parts else np.zeros((0, d)),
        out_offsets,
        np.repeat(np.arange(len(parts), dtype=np.int64), counts),
        cat(2, np.int32),
        cat(3, np.float32),
    )


def assert_close(got, want, points):
    """float32 results within the relative tolerance of the float64 reference."""
    extent = max(1.0, float(np.abs(points).max(initial=0)))
    np.testing.assert_allclose(got, want, rtol=0, atol=RELATIVE_TOLERANCE * extent * 4)
