"""Types of cardinal_tess's native module (built from python/src with PyO3)."""

from collections.abc import Sequence
from typing import Any, Literal, Optional, Union

import numpy as np
import numpy.typing as npt

Points = Union[npt.NDArray[np.float32], npt.NDArray[np.float64], Sequence[npt.ArrayLike]]
Ends = Literal["reflect", "clamp", "phantom", "closed"]
Param = Literal["uniform", "centripetal", "chordal"]
Backend = Literal["auto", "gpu", "cpu"]

MAX_COORDINATE: float
"""The largest |coordinate| accepted (1e30); beyond it a ValueError."""
MAX_SAMPLES: int
"""The most samples per segment (65536)."""

class Tessellation:
    """A tessellated batch: the arrays of the CLI's NPZ output, with the same names and dtypes.

    ``curve``, ``segment`` and ``u`` are derived from the per-curve layout on first access
    (then kept), so a caller who needs only ``points`` does not pay for them.
    """

    points: npt.NDArray[np.float32]
    """(M, D): every output point, curve after curve."""
    offsets: npt.NDArray[np.int64]
    """(curves + 1,): curve c emits points offsets[c]:offsets[c + 1]."""
    tangents: Optional[npt.NDArray[np.float32]]
    """(M, D) dF/du at each point (along the segment's own u), or None unless tangents=True."""
    backend: Literal["gpu", "cpu"]
    """Where it ran."""
    @property
    def curve(self) -> npt.NDArray[np.int64]:
        """(M,): the input curve of each point."""
    @property
    def segment(self) -> npt.NDArray[np.int32]:
        """(M,): the segment of each point within its curve."""
    @property
    def u(self) -> npt.NDArray[np.float32]:
        """(M,): the segment's own parameter j / S (1.0 for an open curve's end point)."""
    def __len__(self) -> int:
        """M, the number of output points."""

def tessellate(
    points: Points,
    offsets: Optional[npt.ArrayLike] = None,
    *,
    tension: float = 0.5,
    samples: int = 16,
    ends: Ends = "reflect",
    alpha: float = 0.0,
    param: Optional[Param] = None,
    tangents: bool = False,
    backend: Backend = "auto",
    tolerance: Optional[float] = None,
    spacing: Optional[float] = None,
) -> Tessellation:
    """Tessellates Cardinal splines: S samples per segment, u = j / S for j = 0..S-1, and an
    open curve's end point; the endpoints equal the control points bit for bit.

    points: an (N, D) float32 or float64 array (D = 2, 3 or 4; any layout: float32
        C-contiguous is read as is, anything else converted once), or a list of (n_i, D)
        arrays, one per curve (then offsets must be None).
    offsets: integers, one per curve plus one, non-decreasing from 0 to N; None: one curve.
    tension: k in [0, 1]; the tangent at P_i is k (P_{i+1} - P_{i-1}); 0.5 is Catmull-Rom.
    samples: S in 1..=65536.
    ends: "reflect", "clamp", "phantom" or "closed" (at least 2, 2, 4 and 3 points a curve).
    alpha, param: the knot spacing, alpha in [0, 1] or "uniform" (0), "centripetal" (0.5),
        "chordal" (1).
    tangents: also output dF/du.
    backend: "gpu" (a RuntimeError when there is none), "cpu" (all cores), or "auto" (a
        hardware GPU for jobs from 50 000 control points, else the CPU: software adapters such
        as lavapipe never pay; info()["auto"] says which). The GPU device is created on first
        use and shared by the process.
    tolerance: instead of samples (giving both is a ValueError), each segment gets its own count
        n_i = ceil(sqrt(max|F''| / (8 T))), clamped to 65536, so that the polyline strays at most
        T from the curve; rows then have u = j / n_i. Runs on either backend.
    spacing: instead of samples or tolerance, a point every D of arc length along each curve from
        its first point (an open curve also ends with its end point, its last gap in (0, D]); u is
        each point's own inverted arc-length parameter. Runs on either backend.

    The GIL is released while computing. Raises ValueError with the library's message naming
    the curve and point (NaN, |coordinate| > 1e30, too few points, bad offsets, shape, tension
    or samples), TypeError for a wrong type or dtype, RuntimeError if the GPU fails.
    """

def bezier(
    points: Points,
    offsets: Optional[npt.ArrayLike] = None,
    *,
    tension: float = 0.5,
    ends: Ends = "reflect",
    alpha: float = 0.0,
    param: Optional[Param] = None,
    backend: Literal["auto", "cpu"] = "auto",
) -> tuple[npt.NDArray[np.float32], npt.NDArray[np.int64]]:
    """Every segment as its exact cubic Bézier: (controls, offsets), controls of shape
    (S, 4, D) float32 (B0 = P_i, B1 = P_i + T_i / 3, B2 = P_{i+1} - T_{i+1} / 3, B3 = P_{i+1})
    and offsets int64, curve c owning segments offsets[c]:offsets[c + 1]. Inputs and errors as
    for tessellate; computed on the CPU (there is no GPU path: backend="gpu" is a ValueError).
    """

def smooth_lines(
    points: npt.NDArray[np.float64],
    offsets: npt.NDArray[np.int64],
    *,
    closed: bool,
    tension: float = 0.5,
    samples: Optional[int] = None,
    alpha: float = 0.0,
    backend: Literal["auto", "gpu", "cpu"] = "auto",
    tolerance: Optional[float] = None,
    spacing: Optional[float] = None,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.int64]]:
    """cardinal_tess.geo's native call: (points float64 (M, D), offsets int64) of the lines
    of `points` (float64 (N, D), C order) cut by `offsets`, each tessellated relative to its
    first point, the input's own points where the output keeps them; closed lines (rings
    without their closing repeat) closed again.
    """

def info() -> dict[str, Any]:
    """The GPU this process uses and where backend="auto" runs, as a dict:

    backend: "gpu" or "cpu" (what "auto" picks for a big job); auto: that choice and why, a
    sentence; adapter: the device's adapter (name, backend,
    device_type, driver, driver_info, vendor, device) or None; error: why there is no GPU, or
    None; adapters: every usable adapter wgpu sees, best first; wgpu_backends; version.
    Creates the process's GPU device if no call has yet.
    """

def _library_seconds(
    points: npt.ArrayLike, offsets: npt.ArrayLike, samples: int, backend: str = "cpu", repeats: int = 5
) -> list[float]:
    """For benches/overhead.py: seconds of the Rust library alone (from_flat + tessellate)."""
