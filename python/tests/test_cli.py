"""The package against the CLI's NPZ output (`cardinal-tess tessellate in.npz -o out.npz`):
the same arrays, bit for bit, on each backend. Needs the release binary (.ci/run builds it)."""

import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import cardinal_tess
from conftest import random_batch

ROOT = Path(__file__).resolve().parents[2]
TOOL = Path(os.environ.get("CARDINAL_TESS_BIN", ROOT / "target" / "release" / "cardinal-tess"))

pytestmark = pytest.mark.skipif(not TOOL.exists(), reason=f"no {TOOL}: build it with cargo build --release")


@pytest.mark.parametrize("ends", ["reflect", "closed", "phantom"])
def test_same_arrays_as_cli(backend, rng, tmp_path, ends):
    points, offsets = random_batch(rng, curves=30, dims=3)
    np.savez(tmp_path / "in.npz", points=points, offsets=offsets)
    args = ["--samples", "7", "--tension", "0.25", "--ends", ends, "--param", "centripetal", "--tangents"]
    subprocess.run([TOOL, "tessellate", tmp_path / "in.npz", "-o", tmp_path / "out.npz", "--backend", backend, "-q", *args], check=True)
    cli = np.load(tmp_path / "out.npz")
    t = cardinal_tess.tessellate(points, offsets, samples=7, tension=0.25, ends=ends, param="centripetal", tangents=True, backend=backend)
    assert sorted(cli.files) == ["curve", "offsets", "points", "segment", "tangents", "u"]
    for name in cli.files:
        got = getattr(t, name)
        assert got.dtype == cli[name].dtype, name
        np.testing.assert_array_equal(got, cli[name], err_msg=name)

