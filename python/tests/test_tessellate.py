"""Results against the NumPy reference, on both backends: every end mode, dimension and
tension; endpoints exact; the per-point arrays; GPU equal to CPU."""

import numpy as np
import pytest

import cardinal_tess
import reference
from conftest import random_batch

ENDS = ["reflect", "clamp", "phantom", "closed"]


@pytest.mark.parametrize("ends", ENDS)
@pytest.mark.parametrize("dims", [2, 3, 4])
def test_matches_numpy_reference(backend, rng, ends, dims):
    points, offsets = random_batch(rng, dims=dims)
    for tension, samples in [(0.5, 16), (0.0, 3), (1.0, 1), (0.25, 7)]:
        t = cardinal_tess.tessellate(points, offsets, tension=tension, samples=samples, ends=ends, tangents=True, backend=backend)
        want = reference.batch(points, offsets, k=tension, samples=samples, ends=ends)
        assert t.backend == backend
        assert t.points.dtype == np.float32 and t.points.shape == want[0].shape
        reference.assert_close(t.points, want[0], points)
        reference.assert_close(t.tangents, want[1], points)
        np.testing.assert_array_equal(t.offsets, want[2])
        np.testing.assert_array_equal(t.curve, want[3])
        np.testing.assert_array_equal(t.segment, want[4])
        np.testing.assert_array_equal(t.u, want[5])
        assert len(t) == len(want[0])


def test_dtypes_and_shapes(backend, rng):
    points, offsets = random_batch(rng, dims=3)
    t = cardinal_tess.tessellate(points, offsets, backend=backend, tangents=True)
    assert (t.points.dtype, t.offsets.dtype, t.curve.dtype, t.segment.dtype, t.u.dtype, t.tangents.dtype) == (
        np.float32, np.int64, np.int64, np.int32, np.float32, np.float32,
    )
    m = t.offsets[-1]
    assert t.points.shape == (m, 3) and t.tangents.shape == (m, 3)
    assert t.curve.shape == t.segment.shape == t.u.shape == (m,)
    assert t.points.flags.c_contiguous and t.points.flags.owndata is False  # the library's memory
    assert cardinal_tess.tessellate(points, offsets, backend=backend).tangents is None


@pytest.mark.parametrize("ends", ENDS)
def test_endpoints_exact(backend, rng, ends):
    points, offsets = random_batch(rng, scale=1e6)
    samples = 5
    t = cardinal_tess.tessellate(points, offsets, samples=samples, ends=ends, backend=backend)
    for c in range(len(offsets) - 1):
        p = points[offsets[c] : offsets[c + 1]]
        out = t.points[t.offsets[c] : t.offsets[c + 1]]
        first = 1 if ends == "phantom" else 0
        segments = len(out) // samples
        # Every u = 0 sample is its control point, bit for bit.
        np.testing.assert_array_equal(out[::samples][:segments], p[first : first + segments])
        if ends != "closed":
            np.testing.assert_array_equal(out[-1], p[-2] if ends == "phantom" else p[-1])


def test_gpu_equals_cpu(rng):
    from conftest import SKIP_GPU, SKIP_REASON

    if SKIP_GPU:
        pytest.skip(SKIP_REASON)
    points, offsets = random_batch(rng, curves=200, dims=2)
    for param in [None, "centripetal", "chordal"]:
        g = cardinal_tess.tessellate(points, offsets, param=param, tangents=True, backend="gpu")
        c = cardinal_tess.tessellate(points, offsets, param=param, tangents=True, backend="cpu")
        for name in ["offsets", "curve", "segment", "u"]:
            np.testing.assert_array_equal(getattr(g, name), getattr(c, name))
        reference.assert_close(g.points, c.points, points)
        reference.assert_close(g.tangents, c.tangents, points)


def test_param_and_alpha(backend, rng):
    points, offsets = random_batch(rng)
    a = cardinal_tess.tessellate(points, offsets, param="centripetal", backend=backend)
    b = cardinal_tess.tessellate(points, offsets, alpha=0.5, backend=backend)
    np.testing.assert_array_equal(a.points, b.points)
    u = cardinal_tess.tessellate(points, offsets, param="uniform", backend=backend)
    assert not np.array_equal(u.points, a.points)
    # alpha changes the tangents, never the endpoints.
    np.testing.assert_array_equal(u.points[u.offsets[1:] - 1], a.points[a.offsets[1:] - 1])


def test_one_curve_and_empty(backend):
    p = np.array([[0, 1], [1, 3], [2, 1], [3, 3]], np.float32)
    t = cardinal_tess.tessellate(p, samples=4, backend=backend)
    assert t.points.shape == (13, 2)
    assert t.points[2].tolist() == [0.5, 2.25]  # the crate docs' example
    np.testing.assert_array_equal(t.offsets, [0, 13])
    empty = cardinal_tess.tessellate(np.zeros((0, 3), np.float32), [0], backend=backend)
    assert empty.points.shape == (0, 3) and empty.offsets.tolist() == [0] and len(empty.curve) == 0
    nothing = cardinal_tess.tessellate([], backend=backend)
    assert nothing.points.shape == (0, 2) and nothing.offsets.tolist() == [0]


def test_repr_and_info(backend):
    t = cardinal_tess.tessellate(np.array([[0, 0], [1, 1]], np.float32), backend=backend, tangents=True)
    assert repr(t) == f"<cardinal_tess.Tessellation of 17 2D points with tangents in 1 curves, on the {backend.upper()}>"
    info = cardinal_tess.info()
    assert set(info) >= {"backend", "adapter", "error", "adapters", "wgpu_backends", "version"}
    if backend == "gpu":
        assert info["adapter"]["name"] and info["error"] is None
    # "auto": a hardware GPU for big jobs only; software adapters (lavapipe) never pay.
    hardware = any(a["device_type"] in ("DiscreteGpu", "IntegratedGpu", "VirtualGpu") for a in info["adapters"])
    assert info["backend"] == ("gpu" if hardware and info["adapter"] else "cpu"), info
    assert info["auto"].startswith("the GPU " if hardware else "the CPU: "), info["auto"]
    assert cardinal_tess.tessellate(np.array([[0, 0], [1, 1]], np.float32)).backend == "cpu"  # auto, a small job


def test_per_point_arrays_are_kept(backend, rng):
    points, offsets = random_batch(rng)
    t = cardinal_tess.tessellate(points, offsets, backend=backend)
    assert t.curve is t.curve and t.u is t.u and t.segment is t.segment


def test_package_has_stubs_and_docstrings():
    import inspect
    from pathlib import Path

    package = Path(cardinal_tess.__file__).parent
    assert (package / "py.typed").exists() and (package / "_native.pyi").exists()
    assert inspect.signature(cardinal_tess.tessellate).parameters["samples"].default == 16
    for f in [cardinal_tess.tessellate, cardinal_tess.bezier, cardinal_tess.info]:
        assert len(f.__doc__) > 100, f
    assert "float32 (M, D)" in cardinal_tess.Tessellation.points.__doc__
