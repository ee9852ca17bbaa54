"""Every input dtype and layout gives the same result: float32 and float64, C- and Fortran-order,
strided views, a list of curves, and offsets of every integer dtype or a plain list."""

import numpy as np
import pytest

import cardinal_tess
from conftest import random_batch


def same(a, b):
    for name in ["points", "offsets", "curve", "segment", "u"]:
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)


def test_layouts(backend, rng):
    points, offsets = random_batch(rng, dims=3)
    want = cardinal_tess.tessellate(points, offsets, backend=backend)
    wide = np.zeros((len(points) * 2, 5), np.float32)
    wide[::2, 1:4] = points
    variants = {
        "fortran": np.asfortranarray(points),
        "strided view": wide[::2, 1:4],
        "float64": points.astype(np.float64),
        "float64 fortran": np.asfortranarray(points.astype(np.float64)),
        "float64 reversed view": points.astype(np.float64)[::-1][::-1],
    }
    for name, variant in variants.items():
        assert not (name != "float64" and variant.flags.c_contiguous and variant.dtype == np.float32)
        same(cardinal_tess.tessellate(variant, offsets, backend=backend), want)


def test_input_is_not_modified_and_not_kept(rng):
    points, offsets = random_batch(rng)
    before = points.copy()
    t = cardinal_tess.tessellate(points, offsets, backend="cpu")
    points[:] = 0  # the result does not alias the input
    np.testing.assert_array_equal(before[offsets[:-1]], t.points[t.offsets[:-1]])


@pytest.mark.parametrize("dtype", [np.int8, np.int16, np.int32, np.int64, np.uint8, np.uint16, np.uint32, np.uint64])
def test_offset_dtypes(rng, dtype):
    points, offsets = random_batch(rng, curves=5, max_points=8)
    want = cardinal_tess.tessellate(points, offsets, backend="cpu")
    same(cardinal_tess.tessellate(points, offsets.astype(dtype), backend="cpu"), want)
    same(cardinal_tess.tessellate(points, list(map(int, offsets)), backend="cpu"), want)
    same(cardinal_tess.tessellate(points, offsets[::-1][::-1].astype(dtype), backend="cpu"), want)


def test_list_of_curves(backend, rng):
    points, offsets = random_batch(rng, dims=4)
    want = cardinal_tess.tessellate(points, offsets, backend=backend)
    curves = [points[a:b] for a, b in zip(offsets[:-1], offsets[1:])]
    same(cardinal_tess.tessellate(curves, backend=backend), want)
    same(cardinal_tess.tessellate(tuple(c.astype(np.float64) for c in curves), backend=backend), want)
    nested = [c.astype(np.float64).tolist() for c in curves]  # plain lists go through numpy.asarray
    same(cardinal_tess.tessellate(nested, backend=backend), want)


def test_float64_rounds_once(rng):
    p64 = rng.uniform(-1, 1, size=(10, 2))
    t = cardinal_tess.tessellate(p64, samples=1, backend="cpu")
    np.testing.assert_array_equal(t.points, p64.astype(np.float32))


def test_bezier_inputs(rng):
    points, offsets = random_batch(rng, dims=2)
    controls, segs = cardinal_tess.bezier(points, offsets)
    c2, s2 = cardinal_tess.bezier(np.asfortranarray(points.astype(np.float64)), offsets.astype(np.int32), backend="cpu")
    np.testing.assert_array_equal(controls, c2)
    np.testing.assert_array_equal(segs, s2)


def test_numpy_integers_big_endian_floats_and_masked_arrays(rng):
    """NumPy integers are ints; points in the other byte order are the same values; a masked
    array with masked values is refused (its mask would be ignored), one without is used."""
    points, offsets = random_batch(rng, dtype=np.float64)
    want = cardinal_tess.tessellate(points, offsets, samples=4, backend="cpu")
    got = cardinal_tess.tessellate(points, offsets, samples=np.int64(4), backend="cpu")
    np.testing.assert_array_equal(got.points, want.points)
    swapped = points.astype(points.dtype.newbyteorder(">" if np.little_endian else "<"))
    np.testing.assert_array_equal(cardinal_tess.tessellate(swapped, offsets, samples=4, backend="cpu").points, want.points)
    masked = np.ma.masked_array(points, mask=np.zeros_like(points, bool))
    np.testing.assert_array_equal(cardinal_tess.tessellate(masked, offsets, samples=4, backend="cpu").points, want.points)
    masked.mask[3, 0] = True
    with pytest.raises(ValueError, match="masked"):
        cardinal_tess.tessellate(masked, offsets, samples=4, backend="cpu")


def test_values_f32_cannot_hold_are_named_as_given():
    line = np.array([[0, 0], [1, 1]], np.float32)
    with pytest.raises(ValueError, match=r"tolerance=1e-300 is below the smallest normal f32"):
        cardinal_tess.tessellate(line, tolerance=1e-300)
    with pytest.raises(ValueError, match=r"spacing=1e300 is past the largest f32"):
        cardinal_tess.tessellate(line, spacing=1e300)
