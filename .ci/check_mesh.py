"""trimesh (PyPI) loads `cardinal-tess mesh` output: a capped tube is watertight, consistently
wound and encloses positive volume; an uncapped one is not watertight (so the check can fail).
Usage: python .ci/check_mesh.py TOOL (run by .ci/run in its own venv)."""
import math
import subprocess
import sys
import tempfile
from pathlib import Path

import trimesh

tool = sys.argv[1]
radius, length = 0.1, 4.0
# A straight open curve of length 4 along x (its volume is known), and a bent one.
straight = "curve,x,y,z\n0,0,0,0\n0,1,0,0\n0,2,0,0\n0,3,0,0\n0,4,0,0\n"
csv = straight + "1,0,2,0\n1,1,3,1\n1,2,2,2\n1,3,3,2\n"


def mesh(out, *flags, curves=csv):
    subprocess.run([tool, "mesh", "-", "-o", str(out), "--radius", str(radius), "-q", *flags],
                   input=curves.encode(), check=True)
    # Seam and cap-rim vertices repeat positions with other normals or texture coordinates:
    # welded by position, as watertightness is meant.
    m = trimesh.load(out, force="mesh")
    m.merge_vertices(merge_tex=True, merge_norm=True)
    return m


with tempfile.TemporaryDirectory() as d:
    for ext in ("glb", "ply", "obj"):
        for caps in ("flat", "round"):
            m = mesh(Path(d) / f"t.{ext}", "--caps", caps, "--radial", "32")
            assert m.is_watertight, f"{ext} {caps}: not watertight"
            assert m.is_winding_consistent, f"{ext} {caps}: winding not consistent"
            assert m.volume > 0, f"{ext} {caps}: volume {m.volume} (inward normals)"
            print(f"trimesh {trimesh.__version__}: {ext} caps={caps}: {len(m.vertices)} welded vertices, "
                  f"{len(m.faces)} faces, watertight, volume {m.volume:.5f}")
    # The straight curve alone: a cylinder (prism on a 64-gon) of known volume.
    m = mesh(Path(d) / "straight.glb", "--caps", "flat", "--radial", "64", curves=straight)
    expected = math.pi * radius**2 * length * (64 / (2 * math.pi)) * math.sin(2 * math.pi / 64)
    assert abs(m.volume / expected - 1) < 1e-4, (m.volume, expected)
    open_tube = mesh(Path(d) / "open.glb", "--caps", "none")
    assert not open_tube.is_watertight, "an uncapped tube reads as watertight"
print("check_mesh: trimesh agrees")
