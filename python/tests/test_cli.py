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



def test_geopandas_reads_the_clis_geojson_as_smooth_does(backend, tmp_path):
    """GeoPandas reads `tessellate --to geojson` output: with --samples 1 the input geometries
    exactly, and at 6 samples what cardinal_tess.geo.smooth makes from the same frame."""
    import geopandas
    import shapely

    from cardinal_tess.geo import smooth

    rng = np.random.default_rng(3)
    lines = shapely.linestrings(np.cumsum(rng.normal(size=(40, 9, 2)), axis=1) + [100.0, 13.0])
    rings = [shapely.Point(x, y).buffer(0.01, quad_segs=3) for x, y in rng.uniform(100, 101, size=(10, 2))]
    frame = geopandas.GeoDataFrame({"n": np.arange(50)}, geometry=list(lines) + rings, crs="EPSG:4326")
    source = tmp_path / "in.geojson"
    frame.to_file(source)
    frame = geopandas.read_file(source)  # the values the file holds (GDAL writes 15 digits or more)
    for samples in (1, 6):
        out = tmp_path / f"out{samples}.geojson"
        run = [TOOL, "tessellate", source, "-o", out, "--samples", str(samples), "--backend", backend, "-q"]
        subprocess.run(run, check=True)
        read = geopandas.read_file(out)
        assert list(read["n"]) == list(frame["n"])
        want = frame.geometry if samples == 1 else smooth(frame, samples=6, backend=backend).geometry
        for a, b in zip(read.geometry, want):
            assert a.equals_exact(b, tolerance=0), (a, b)
