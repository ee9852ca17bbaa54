"""Bad input raises ValueError (TypeError for a wrong type) with the library's sentence naming
the curve and point, on both backends, and never crashes the interpreter."""

import re

import numpy as np
import pytest

import cardinal_tess

GOOD = np.array([[0, 0], [1, 2], [2, 0], [3, 2], [4, 0], [5, 1]], np.float32)


def raises(kind, message, *args, **kwargs):
    with pytest.raises(kind, match=re.escape(message)):
        cardinal_tess.tessellate(*args, **kwargs)
    if "samples" in kwargs or "tangents" in kwargs:
        return
    with pytest.raises(kind, match=re.escape(message)):
        # bezier has no GPU path: its backend is the CPU then.
        cardinal_tess.bezier(*args, **{k: ("cpu" if (k, v) == ("backend", "gpu") else v) for k, v in kwargs.items()})


def with_value(row, col, value, dtype=np.float32):
    p = GOOD.astype(dtype)
    p[row, col] = value
    return p


def test_bad_coordinates(backend):
    offsets = [0, 2, 6]
    raises(ValueError, "curve 1, point 1: coordinate NaN is not finite", with_value(3, 1, np.nan), offsets, backend=backend)
    raises(ValueError, "curve 0, point 1: coordinate inf is not finite", with_value(1, 0, np.inf), offsets, backend=backend)
    raises(ValueError, "curve 1, point 3: coordinate -2e30 is outside the accepted range ±1e30", with_value(5, 0, -2e30), offsets, backend=backend)
    # float64 beyond float32: named with its own value, not the infinity it rounds to.
    raises(ValueError, "curve 1, point 0: coordinate 1e300 is outside the accepted range ±1e30", with_value(2, 1, 1e300, np.float64), offsets, backend=backend)
    raises(ValueError, "curve 0, point 0: coordinate NaN is not finite", with_value(0, 0, np.nan, np.float64), backend=backend)
    # In a list of curves, the curve is the list's index.
    curves = [GOOD[:3], with_value(4, 1, np.nan)]
    raises(ValueError, "curve 1, point 4: coordinate NaN is not finite", curves, backend=backend)
    # The limit itself is accepted.
    cardinal_tess.tessellate(with_value(0, 0, 1e30), backend=backend)


def test_too_few_points(backend):
    raises(ValueError, "curve 1 has 2 points but ends `phantom` need at least 4", GOOD, [0, 4, 6], ends="phantom", backend=backend)
    raises(ValueError, "curve 0 has 1 points but ends `reflect` need at least 2", GOOD[:1], backend=backend)
    raises(ValueError, "curve 0 has 2 points but ends `closed` need at least 3", GOOD[:2], ends="closed", backend=backend)
    raises(ValueError, "curve 2 has 0 points but ends `clamp` need at least 2", GOOD, [0, 3, 6, 6], ends="clamp", backend=backend)


def test_bad_offsets():
    raises(ValueError, "curve offsets are invalid at curve 1: offsets must not decrease", GOOD, [0, 4, 3, 6])
    raises(ValueError, "curve offsets are invalid at curve 0: the first offset must be 0", GOOD, [1, 6])
    raises(ValueError, "curve offsets are invalid at curve 0: the first offset must be 0", GOOD, [-1, 6])
    raises(ValueError, "curve offsets are invalid at curve 1: offsets must not decrease", GOOD, [0, 3, -2, 6])
    raises(ValueError, "curve offsets are invalid at curve 1: offset past the last point", GOOD, [0, 3, 7])
    raises(ValueError, "curve offsets are invalid at curve 0: the last offset must equal the number of points", GOOD, [0, 5])
    raises(ValueError, "the first offset must be 0", GOOD, [])
    raises(ValueError, "offset past the last point", GOOD, np.array([0, 2**64 - 1], np.uint64))
    raises(ValueError, "offsets must be one-dimensional, not shape [1, 2]", GOOD, [[0, 6]])
    raises(TypeError, "offsets must be an integer array, not float64", GOOD, [0.0, 6.0])
    raises(TypeError, "offsets must be None when points is a list of curves", [GOOD], [0, 6])


def test_bad_shapes_and_types():
    raises(ValueError, "points must have 2, 3 or 4 components, not 5", np.zeros((4, 5), np.float32))
    raises(ValueError, "points must have 2, 3 or 4 components, not 1", np.zeros((4, 1)))
    raises(ValueError, "points must have shape (N, D) with D in 2..=4, not [8]", np.zeros(8, np.float32))
    raises(ValueError, "points must have shape (N, D) with D in 2..=4, not [2, 2, 2]", np.zeros((2, 2, 2)))
    raises(TypeError, "points must be float32 or float64, not int64", GOOD.astype(np.int64))
    raises(TypeError, "points must be float32 or float64, not float16", GOOD.astype(np.float16))
    raises(TypeError, "points[1] must be float32 or float64, not int32", [GOOD, GOOD.astype(np.int32)])
    raises(ValueError, "curve 1 has 3-component points but the batch holds 2-component points", [GOOD, np.zeros((3, 3))])
    raises(TypeError, "points must be float32 or float64, not <U3", np.array([["abc", "def"]]))
    raises(TypeError, "must be float32 or float64", "not points")
    raises(TypeError, "points must be float32 or float64, not object", np.array([object(), object()]).reshape(1, 2))


def test_bad_options():
    raises(ValueError, "tension 2 is not a finite number in [0, 1]", GOOD, tension=2.0)
    raises(ValueError, "tension -0.1 is not a finite number in [0, 1]", GOOD, tension=-0.1)
    raises(ValueError, "tension NaN is not a finite number in [0, 1]", GOOD, tension=float("nan"))
    raises(ValueError, "tension 1e300 is not a finite number in [0, 1]", GOOD, tension=1e300)
    raises(ValueError, "alpha -1e300 is not a finite number in [0, 1]", GOOD, alpha=-1e300)
    raises(ValueError, "alpha 1.5 is not a finite number in [0, 1]", GOOD, alpha=1.5)
    raises(ValueError, "samples per segment 0 is outside 1..=65536", GOOD, samples=0)
    raises(ValueError, "samples per segment 65537 is outside 1..=65536", GOOD, samples=65537)
    raises(ValueError, "samples per segment -1 is outside 1..=65536", GOOD, samples=-1)
    raises(ValueError, "samples per segment 100000000000000000000 is outside 1..=65536", GOOD, samples=10**20)
    raises(TypeError, "samples must be an int, not float", GOOD, samples=4.0)
    raises(TypeError, "samples must be an int, not bool", GOOD, samples=True)
    raises(ValueError, "unknown end mode `open` (expected reflect, clamp, phantom or closed)", GOOD, ends="open")
    raises(ValueError, "unknown parameterization `fast`", GOOD, param="fast")
    raises(ValueError, 'param "chordal" is alpha 1, but alpha=0.5 was also given', GOOD, param="chordal", alpha=0.5)
    raises(ValueError, 'unknown backend "cuda"', GOOD, backend="cuda")
    raises(TypeError, "tension", GOOD, tension="0.5")
    raises(TypeError, "ends", GOOD, ends=3)
    with pytest.raises(TypeError):
        cardinal_tess.tessellate(GOOD, None, 0.5)  # keywords only
    with pytest.raises(ValueError, match="bezier has no GPU path"):
        cardinal_tess.bezier(GOOD, backend="gpu")


def test_too_large_a_batch(backend):
    points = np.zeros((100_000, 2), np.float32)
    points[:, 0] = np.arange(len(points))
    raises(ValueError, "the batch produces 6553534465 points; at most 4294967295 fit one tessellation (split the batch)", points, samples=65536, backend=backend)


def test_many_hostile_inputs_do_not_crash(rng):
    """A fuzz sweep: every call returns or raises ValueError/TypeError, nothing else."""
    values = [0.0, 1.0, -1.0, np.nan, np.inf, -np.inf, 1e30, 1e31, 1e300, 5e-324, -0.0]
    for _ in range(300):
        n, d = int(rng.integers(0, 7)), int(rng.integers(0, 6))
        points = rng.choice(values, size=(n, d))
        if rng.random() < 0.5:
            with np.errstate(over="ignore"):
                points = points.astype(np.float32)
        offsets = None if rng.random() < 0.3 else rng.integers(-2, n + 3, size=int(rng.integers(0, 4)))
        ends = str(rng.choice(["reflect", "clamp", "phantom", "closed"]))
        try:
            t = cardinal_tess.tessellate(points, offsets, ends=ends, samples=int(rng.integers(1, 5)), tangents=True, backend="cpu")
            assert np.isfinite(t.points).all() and np.isfinite(t.tangents).all()
        except (ValueError, TypeError):
            pass
