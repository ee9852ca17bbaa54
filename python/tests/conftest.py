"""Shared fixtures: every backend test runs on the CPU and the GPU (lavapipe in CI). The GPU
tests are skipped only when CARDINAL_TESS_SKIP_GPU=1, and then say so; without it a missing
GPU fails them."""

import os

import numpy as np
import pytest

SKIP_GPU = os.environ.get("CARDINAL_TESS_SKIP_GPU") == "1"
SKIP_REASON = "CARDINAL_TESS_SKIP_GPU=1: the GPU tests are skipped"


def pytest_report_header(config):
    import cardinal_tess

    info = cardinal_tess.info()
    adapter = info["adapter"]
    where = f"{adapter['name']} ({adapter['backend']})" if adapter else f"none ({info['error']})"
    return [f"cardinal_tess GPU: {where}" + (f"; {SKIP_REASON}" if SKIP_GPU else "")]


@pytest.fixture(params=["cpu", pytest.param("gpu", marks=pytest.mark.skipif(SKIP_GPU, reason=SKIP_REASON))])
def backend(request):
    """Each backend in turn."""
    return request.param


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


def random_batch(rng, curves=20, dims=2, min_points=4, max_points=12, scale=100.0, dtype=np.float32):
    """Random curves as flat points and offsets."""
    counts = rng.integers(min_points, max_points + 1, size=curves)
    offsets = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
    points = rng.uniform(-scale, scale, size=(offsets[-1], dims)).astype(dtype)
    return points, offsets
