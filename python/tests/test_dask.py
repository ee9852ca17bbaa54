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
