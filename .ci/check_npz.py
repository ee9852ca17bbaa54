"""The tool's .npz output, read by numpy.load with no custom code, and numpy's own files as input.

Run by .ci/run: python3 .ci/check_npz.py path/to/cardinal-tess
"""
import os
import subprocess
import sys
import tempfile

import numpy as np

binary = sys.argv[1]
rng = np.random.default_rng(7)
with tempfile.TemporaryDirectory() as tmp:
    counts = rng.integers(2, 12, size=300)
    points = np.cumsum(rng.normal(size=(counts.sum(), 3)), axis=0)  # float64
    offsets = np.concatenate([[0], np.cumsum(counts)]).astype(np.int32)
    inp, out = os.path.join(tmp, "in.npz"), os.path.join(tmp, "out.npz")
    np.savez_compressed(inp, points=points, offsets=offsets)
    subprocess.run([binary, "tessellate", inp, "-o", out, "--samples", "5", "--tangents",
                    "--backend", "cpu", "-q"], check=True)

    z = np.load(out)
    assert sorted(z.files) == ["curve", "offsets", "points", "segment", "tangents", "u"], z.files
    m = int((counts - 1).sum() * 5 + len(counts))
    assert z["points"].dtype == np.float32 and z["points"].shape == (m, 3), z["points"].shape
    assert z["tangents"].dtype == np.float32 and z["tangents"].shape == (m, 3)
    assert z["offsets"].dtype == np.int64 and z["offsets"][0] == 0 and z["offsets"][-1] == m
    assert np.array_equal(np.diff(z["offsets"]), (counts - 1) * 5 + 1)
    assert np.array_equal(z["curve"], np.repeat(np.arange(len(counts)), (counts - 1) * 5 + 1))
    # Control points come back exactly at u = 0 (and the end point at u = 1).
    at_knots = (z["u"] == 0) | (z["u"] == 1)
    assert np.array_equal(z["points"][at_knots], points.astype(np.float32)), "knots are exact"
    assert np.all(z["segment"][z["u"] == 1] == counts - 2)

    # The output's points and offsets are an input again: read back with one sample per segment.
    again = os.path.join(tmp, "again.npz")
    subprocess.run([binary, "tessellate", out, "-o", again, "--samples", "1", "--backend", "cpu", "-q"], check=True)
    assert np.array_equal(np.load(again)["points"], z["points"])
print("numpy.load reads the .npz output; numpy's savez_compressed files read as input")
