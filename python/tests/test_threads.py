"""Threads: the GIL is released while computing, and concurrent calls (on the one shared GPU
device or the CPU) give the results a lone call gives."""

import threading
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np

import cardinal_tess
from conftest import random_batch


def test_concurrent_calls_equal_serial(backend, rng):
    batches = [random_batch(rng, curves=50, dims=int(rng.integers(2, 5))) for _ in range(8)]
    serial = [cardinal_tess.tessellate(p, o, tangents=True, backend=backend) for p, o in batches]
    with ThreadPoolExecutor(max_workers=4) as pool:
        for _ in range(3):
            futures = [pool.submit(cardinal_tess.tessellate, p, o, tangents=True, backend=backend) for p, o in batches]
            for want, future in zip(serial, futures):
                got = future.result()
                np.testing.assert_array_equal(got.points, want.points)
                np.testing.assert_array_equal(got.tangents, want.tangents)
                np.testing.assert_array_equal(got.curve, want.curve)


def test_gil_is_released(backend):
    """Python code in this thread keeps running while another thread tessellates: with the GIL
    held through the call, no iteration below could fall inside it."""
    points = np.random.default_rng(0).uniform(-1, 1, size=(100_000, 2)).astype(np.float32)
    offsets = np.arange(0, len(points) + 1, 100)
    window = {}

    def work():
        for _ in range(3):
            start = time.perf_counter()
            cardinal_tess.tessellate(points, offsets, samples=64, tangents=True, backend=backend)
            window.setdefault("calls", []).append((start, time.perf_counter()))

    worker = threading.Thread(target=work)
    stamps = []
    worker.start()
    while worker.is_alive():
        stamps.append(time.perf_counter())
    worker.join()
    stamps = np.array(stamps)
    inside = 0
    for start, end in window["calls"]:
        margin = (end - start) * 0.1
        inside += int(((stamps > start + margin) & (stamps < end - margin)).sum())
    assert inside > 100, f"only {inside} Python iterations ran during the calls ({window['calls']})"
