"""The Python call's overhead over the Rust library's own time, for about a million output points.

    python python/benches/overhead.py [--backend cpu|gpu] [--repeats N]

The library's time is `CurveBatch::from_flat` + tessellate on the same batch, timed in Rust
(`cardinal_tess._native._library_seconds`); the Python call is `cardinal_tess.tessellate` with
`points`, `offsets` (and `tangents`) made; the first access of `curve`, `segment` and `u`, which
are derived then, is timed apart. Both report the best of N runs, taken alternately (and the medians' ratio).
"""

import argparse
import time

import numpy as np

import cardinal_tess
from cardinal_tess import _native


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--backend", default="cpu")
    parser.add_argument("--repeats", type=int, default=15)
    parser.add_argument("--curves", type=int, default=1000)
    args = parser.parse_args()

    # 1000 curves of 64 points, 16 samples: 1000 * (63 * 16 + 1) = 1,009,000 output points.
    rng = np.random.default_rng(1)
    points = rng.uniform(-100, 100, size=(args.curves * 64, 2)).astype(np.float32)
    offsets = np.arange(0, len(points) + 1, 64, dtype=np.int64)
    samples = 16

    library, python, per_point = [], [], []
    for _ in range(args.repeats):
        library += _native._library_seconds(points, offsets, samples, backend=args.backend, repeats=1)
        start = time.perf_counter()
        t = cardinal_tess.tessellate(points, offsets, samples=samples, backend=args.backend)
        python.append(time.perf_counter() - start)
        # curve, segment and u are made on first access: timed apart.
        start = time.perf_counter()
        t.curve, t.segment, t.u
        per_point.append(time.perf_counter() - start)
        del t
    m = len(cardinal_tess.tessellate(points, offsets, samples=samples, backend=args.backend))
    lib, py = min(library), min(python)
    median = float(np.median(python) / np.median(library) - 1) * 100
    print(f"{m} output points on {args.backend}: library {lib * 1e3:.2f} ms, Python call {py * 1e3:.2f} ms, "
          f"overhead {(py / lib - 1) * 100:+.1f}% (best of {args.repeats}; of the medians {median:+.1f}%); "
          f"first access of curve, segment and u {min(per_point) * 1e3:.2f} ms")


if __name__ == "__main__":
    main()
