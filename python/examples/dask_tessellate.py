"""Tessellates a directory of curve files on a Dask cluster, one NPZ out per partition.

    python examples/dask_tessellate.py IN_DIR OUT_DIR [--scheduler tcp://host:8786]
           [--curves-per-partition 10000] [--samples 16] [--tension 0.5] [--ends reflect]
           [--backend auto]

IN_DIR holds `.npz` files as the CLI reads them (`points` float32/float64 (N, D) and `offsets`,
one per curve plus one). Each file is split by curves into partitions of at most
--curves-per-partition curves; each partition becomes OUT_DIR/<file>-<partition>.npz with the
CLI's output arrays (`points`, `offsets`, `curve`, `segment`, `u`, and `tangents` with
--tangents), where `curve` is the curve's index in its input file. Partitions are numbered in
input order, so reading the outputs in name order gives every file's curves in order.

Without --scheduler it starts a distributed.LocalCluster on this machine; with it, the same code
runs on a real cluster (each worker process creates its own GPU device once, or uses its CPUs).
Workers need cardinal_tess installed and IN_DIR/OUT_DIR on a shared file system.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path
from typing import NamedTuple

import numpy as np


class Partition(NamedTuple):
    """Curves first..last (exclusive) of one input file, written to `out`."""

    source: str
    first: int
    last: int
    out: str


def plan(in_dir: Path, out_dir: Path, curves_per_partition: int) -> list[Partition]:
    """The partitions of every `.npz` in IN_DIR, in file-name order and curve order. Only the
    small `offsets` array is read here; workers read their own points."""
    parts = []
    for path in sorted(in_dir.glob("*.npz")):
        with np.load(path) as archive:
            curves = len(archive["offsets"]) - 1
        for k, first in enumerate(range(0, max(curves, 1), curves_per_partition)):
            last = min(first + curves_per_partition, curves)
            parts.append(Partition(str(path), first, last, str(out_dir / f"{path.stem}-{k:05d}.npz")))
    return parts


def tessellate_partition(part: Partition, options: dict) -> str:
    """Runs on a worker: tessellates one partition and writes its NPZ (atomically, so a task
    that Dask retries never leaves half a file)."""
    import cardinal_tess

    with np.load(part.source) as archive:
        offsets = archive["offsets"].astype(np.int64)
        start, end = offsets[part.first], offsets[part.last]
        # An NPZ entry is read whole; a .npy opened with mmap_mode="r" would read only this slice.
        points = archive["points"][start:end]
    t = cardinal_tess.tessellate(points, offsets[part.first : part.last + 1] - start, **options)
    arrays = {"points": t.points, "offsets": t.offsets, "curve": t.curve + part.first, "segment": t.segment, "u": t.u}
    if t.tangents is not None:
        arrays["tangents"] = t.tangents
    temporary = f"{part.out}.{os.getpid()}.tmp.npz"
    np.savez(temporary, **arrays)
    os.replace(temporary, part.out)
    return part.out


def run(in_dir: Path, out_dir: Path, client, curves_per_partition: int = 10_000, **options) -> list[str]:
    """Tessellates IN_DIR into OUT_DIR on `client`'s cluster; returns the outputs in order.
    Raises FileNotFoundError when IN_DIR is missing or holds no `.npz` file."""
    import dask.bag as db

    if not in_dir.is_dir():
        raise FileNotFoundError(f"{in_dir}: no such directory")
    parts = plan(in_dir, out_dir, curves_per_partition)
    if not parts:
        # An input that matches nothing is a mistake (a wrong path), not an empty success.
        raise FileNotFoundError(f"{in_dir} holds no .npz files")
    out_dir.mkdir(parents=True, exist_ok=True)
    bag = db.from_sequence(parts, npartitions=len(parts))
    return bag.map(tessellate_partition, options).compute(scheduler=client.get)


def main() -> None:
    from distributed import Client, LocalCluster

    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("in_dir", type=Path)
    parser.add_argument("out_dir", type=Path)
    parser.add_argument("--scheduler", help="a running scheduler's address; default: a LocalCluster here")
    parser.add_argument("--workers", type=int, default=2, help="LocalCluster workers")
    parser.add_argument("--curves-per-partition", type=int, default=10_000)
    parser.add_argument("--samples", type=int, default=16)
    parser.add_argument("--tension", type=float, default=0.5)
    parser.add_argument("--ends", default="reflect")
    parser.add_argument("--tangents", action="store_true")
    parser.add_argument("--backend", default="auto")
    args = parser.parse_args()
    options = dict(samples=args.samples, tension=args.tension, ends=args.ends, tangents=args.tangents, backend=args.backend)
    if not args.in_dir.is_dir():
        raise SystemExit(f"dask_tessellate: {args.in_dir}: no such directory")
    if args.scheduler:
        client = Client(args.scheduler)
    else:
        client = Client(LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=False))
    with client:
        try:
            outputs = run(args.in_dir, args.out_dir, client, args.curves_per_partition, **options)
        except FileNotFoundError as e:
            raise SystemExit(f"dask_tessellate: {e}") from None
    print(f"{len(outputs)} partitions written to {args.out_dir}")


if __name__ == "__main__":
    main()
