"""The Dask example on a two-worker LocalCluster (threads, no processes: fast): every partition
written, in order, with curve ids and results equal to one direct call."""

import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest

import cardinal_tess
from conftest import random_batch

distributed = pytest.importorskip("distributed")
pytest.importorskip("dask.bag")

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "dask_tessellate.py"


@pytest.fixture(scope="module")
def example():
    spec = importlib.util.spec_from_file_location("dask_tessellate", EXAMPLE)
    module = importlib.util.module_from_spec(spec)
    sys.modules["dask_tessellate"] = module  # the workers unpickle its functions by name
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None)
    with distributed.Client(cluster) as client:
        yield client
    cluster.close()


def test_directory_on_two_workers(example, client, tmp_path, rng, backend):
    inputs = {}
    for name, curves, dims in [("a", 23, 2), ("b", 5, 3), ("c", 0, 2)]:
        points, offsets = random_batch(rng, curves=curves, dims=dims, dtype=np.float64)
        np.savez(tmp_path / f"{name}.npz", points=points, offsets=offsets)
        inputs[name] = (points, offsets)
    out = tmp_path / "out"
    outputs = example.run(tmp_path, out, client, curves_per_partition=4, samples=5, ends="reflect", tangents=True, backend=backend)
    assert [Path(p).name for p in outputs] == sorted(Path(p).name for p in outputs)
    assert len(outputs) == 6 + 2 + 1  # 23 curves in 4s, 5 in 4s, and an empty file's one
    for name, (points, offsets) in inputs.items():
        parts = [np.load(p) for p in outputs if Path(p).name.startswith(f"{name}-")]
        want = cardinal_tess.tessellate(points, offsets, samples=5, tangents=True, backend=backend)
        for array in ["points", "tangents", "segment", "u", "curve"]:
            got = np.concatenate([p[array] for p in parts])
            np.testing.assert_array_equal(got, getattr(want, array), err_msg=f"{name}: {array}")
        sizes = np.concatenate([[0]] + [np.diff(p["offsets"]) for p in parts]).cumsum()
        np.testing.assert_array_equal(sizes, want.offsets)
        assert all(p["points"].dtype == np.float32 and p["curve"].dtype == np.int64 for p in parts)


def test_an_input_that_matches_nothing_is_an_error(example, client, tmp_path):
    for missing in [tmp_path / "no-such-dir", tmp_path]:  # absent, and present with no .npz
        with pytest.raises(FileNotFoundError):
            example.run(missing, tmp_path / "out", client)
    assert not (tmp_path / "out").exists(), "nothing written"


def test_the_script_run_as_written_without_inputs_exits_1(tmp_path):
    import subprocess

    o = subprocess.run([sys.executable, str(EXAMPLE), str(tmp_path / "curves"), str(tmp_path / "out")], capture_output=True, text=True)
    assert o.returncode == 1 and "no such directory" in o.stderr, (o.returncode, o.stdout, o.stderr)


GEO_EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "dask_geopandas_smooth.py"


def test_dask_geopandas_smooths_every_partition_as_one_call_does(client, tmp_path):
    import geopandas
    import shapely

    from cardinal_tess.geo import smooth

    spec = importlib.util.spec_from_file_location("dask_geopandas_smooth", GEO_EXAMPLE)
    module = importlib.util.module_from_spec(spec)
    sys.modules["dask_geopandas_smooth"] = module
    spec.loader.exec_module(module)
    rng = np.random.default_rng(5)
    walks = np.cumsum(rng.normal(size=(200, 12, 2)), axis=1) + [500000.0, 4500000.0]
    rings = [shapely.Point(x, y).buffer(3, quad_segs=2) for x, y in rng.uniform(0, 100, size=(50, 2))]
    frame = geopandas.GeoDataFrame(
        {"name": [f"f{i}" for i in range(250)]},
        geometry=list(shapely.linestrings(walks)) + rings,
        crs="EPSG:32633",
    )
    result = module.smooth_frame(frame, npartitions=7, tolerance=0.01, backend="cpu")
    assert list(result.index) == list(frame.index) and result.crs == frame.crs
    assert list(result["name"]) == list(frame["name"])
    direct = smooth(frame, tolerance=0.01, backend="cpu")
    assert all(a.equals_exact(b, 0) for a, b in zip(result.geometry, direct.geometry))
    # The command line: a file in, a file out, on the client's cluster.
    source, out = tmp_path / "in.geojson", tmp_path / "out.geojson"
    frame.iloc[:20].to_file(source)
    module.main([str(source), str(out), "--scheduler", client.scheduler.address, "--samples", "4", "--backend", "cpu"])
    written = geopandas.read_file(out)
    assert len(written) == 20 and len(written.geometry.iloc[0].coords) == 11 * 4 + 1
