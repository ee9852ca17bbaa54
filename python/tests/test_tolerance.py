"""tolerance= and spacing=: each segment's own sample count, the same arrays as the CLI's
`--tolerance` and `--spacing`."""

import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import cardinal_tess
from conftest import random_batch

ROOT = Path(__file__).resolve().parents[2]
TOOL = Path(os.environ.get("CARDINAL_TESS_BIN", ROOT / "target" / "release" / "cardinal-tess"))


@pytest.mark.parametrize("ends", ["reflect", "closed"])
def test_same_arrays_as_the_cli(rng, tmp_path, ends):
    assert TOOL.exists(), f"no {TOOL}: build it with cargo build --release"
    points, offsets = random_batch(rng, curves=20, dims=2)
    np.savez(tmp_path / "in.npz", points=points, offsets=offsets)
    cmd = [TOOL, "tessellate", tmp_path / "in.npz", "-o", tmp_path / "out.npz", "--backend", "cpu", "-q"]
    subprocess.run([*cmd, "--tolerance", "0.01", "--ends", ends, "--tangents"], check=True)
    cli = np.load(tmp_path / "out.npz")
    t = cardinal_tess.tessellate(points, offsets, tolerance=0.01, ends=ends, tangents=True, backend="cpu")
    for name in cli.files:
        np.testing.assert_array_equal(getattr(t, name), cli[name], err_msg=name)
    # Segments really differ in their counts, and u = j / n_i within each.
    counts = np.bincount(t.curve * 100000 + t.segment)
    assert len(set(counts[counts > 1])) > 1
    auto = cardinal_tess.tessellate(points, offsets, tolerance=0.01, ends=ends, tangents=True)
    np.testing.assert_array_equal(auto.points, t.points)


@pytest.mark.parametrize("ends", ["clamp", "closed"])
def test_spacing_same_arrays_as_the_cli(rng, tmp_path, ends):
    points, offsets = random_batch(rng, curves=20, dims=3, scale=1.0)
    np.savez(tmp_path / "in.npz", points=points, offsets=offsets)
    cmd = [TOOL, "tessellate", tmp_path / "in.npz", "-o", tmp_path / "out.npz", "--backend", "cpu", "-q"]
    subprocess.run([*cmd, "--spacing", "0.05", "--ends", ends, "--tangents"], check=True)
    cli = np.load(tmp_path / "out.npz")
    t = cardinal_tess.tessellate(points, offsets, spacing=0.05, ends=ends, tangents=True, backend="cpu")
    for name in cli.files:
        np.testing.assert_array_equal(getattr(t, name), cli[name], err_msg=name)
    # Consecutive points of a curve are about a spacing apart (chords: at most D).
    for c in range(len(offsets) - 1):
        gaps = np.linalg.norm(np.diff(t.points[t.offsets[c] : t.offsets[c + 1]], axis=0), axis=1)
        assert np.all(gaps[:-1] <= 0.05 * (1 + 1e-4)) and np.median(gaps) > 0.04


def test_spacing_runs_on_the_gpu_too(backend, rng):
    points, offsets = random_batch(rng, curves=10, dims=2, scale=1.0)
    cpu = cardinal_tess.tessellate(points, offsets, spacing=0.01, backend="cpu")
    t = cardinal_tess.tessellate(points, offsets, spacing=0.01, backend=backend)
    np.testing.assert_array_equal(t.offsets, cpu.offsets)
    np.testing.assert_allclose(t.points, cpu.points, atol=1e-4)


def test_tolerance_errors():
    points = np.array([[0, 0], [1, 2], [3, 1]], np.float32)
    with pytest.raises(ValueError, match="exclusive"):
        cardinal_tess.tessellate(points, samples=8, tolerance=0.1)
    with pytest.raises(ValueError, match="exclusive"):
        cardinal_tess.tessellate(points, tolerance=0.1, spacing=0.1)
    for bad in [0.0, -1.0, float("nan"), float("inf")]:
        with pytest.raises(ValueError, match="spacing"):
            cardinal_tess.tessellate(points, spacing=bad, backend="cpu")
    for bad in [0.0, -1.0, float("nan"), float("inf")]:
        with pytest.raises(ValueError, match="tolerance"):
            cardinal_tess.tessellate(points, tolerance=bad, backend="cpu")
