"""Cardinal (Catmull-Rom) spline tessellation on the GPU (wgpu) or the CPU, NumPy in and out.

The data model is the Rust library's: flat points (an (N, D) float array, D = 2, 3 or 4) with
per-curve offsets (one per curve plus one, from 0 to N), or a list of (n_i, D) arrays.

>>> import numpy as np, cardinal_tess
>>> t = cardinal_tess.tessellate(np.array([[0, 1], [1, 3], [2, 1], [3, 3]], np.float32), samples=4)
>>> t.points.shape, t.points[2].tolist()
((13, 2), [0.5, 2.25])

See ``tessellate``, ``bezier`` and ``info``.
"""

import os

# Mesa's device-select Vulkan layer prints "XDG_RUNTIME_DIR is invalid" and picks nothing this
# package uses; the CLI turns it off for itself the same way. Set before the first GPU use.
os.environ.setdefault("NODEVICE_SELECT", "1")

from ._native import MAX_COORDINATE, MAX_SAMPLES, Tessellation, bezier, info, tessellate

__all__ = ["MAX_COORDINATE", "MAX_SAMPLES", "Tessellation", "bezier", "info", "tessellate"]
