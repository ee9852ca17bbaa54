"""bezier: exact cubic Béziers of every segment, against the reference's tangents."""

import numpy as np
import pytest

import cardinal_tess
import reference
from conftest import random_batch


@pytest.mark.parametrize("ends", ["reflect", "clamp", "phantom", "closed"])
@pytest.mark.parametrize("dims", [2, 3, 4])
def test_bezier_matches_reference(rng, ends, dims):
    points, offsets = random_batch(rng, dims=dims)
    k = 0.3
    controls, segs = cardinal_tess.bezier(points, offsets, tension=k, ends=ends)
    assert controls.dtype == np.float32 and segs.dtype == np.int64
    assert controls.shape[1:] == (4, dims) and controls.shape[0] == segs[-1]
    for c in range(len(offsets) - 1):
        w = reference.windows(points[offsets[c] : offsets[c + 1]].astype(np.float64), ends)
        _, c1, c2, c3 = reference.coefficients(w, k)
        t0, t1 = c1, c1 + 2 * c2 + 3 * c3  # F'(0), F'(1)
        want = np.stack([w[:, 1], w[:, 1] + t0 / 3, w[:, 2] - t1 / 3, w[:, 2]], axis=1)
        got = controls[segs[c] : segs[c + 1]]
        reference.assert_close(got, want, points)
        # B0 and B3 are the control points bit for bit.
        np.testing.assert_array_equal(got[:, 0], w[:, 1].astype(np.float32))
        np.testing.assert_array_equal(got[:, 3], w[:, 2].astype(np.float32))


def test_bezier_evaluates_to_tessellation(rng):
    points, offsets = random_batch(rng, dims=2)
    controls, _ = cardinal_tess.bezier(points, offsets, param="centripetal")
    t = cardinal_tess.tessellate(points, offsets, param="centripetal", samples=4, backend="cpu")
    u = np.float32([0, 0.25, 0.5, 0.75]).astype(np.float64)[None, :, None]
    b = controls.astype(np.float64)[:, :, None]
    curve = (1 - u) ** 3 * b[:, 0] + 3 * (1 - u) ** 2 * u * b[:, 1] + 3 * (1 - u) * u**2 * b[:, 2] + u**3 * b[:, 3]
    open_points = np.delete(t.points, t.offsets[1:] - 1, axis=0)  # drop each curve's end point
    reference.assert_close(open_points, curve.reshape(-1, 2), points)
