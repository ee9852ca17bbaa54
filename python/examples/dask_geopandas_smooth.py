"""Smooths the lines and polygons of a geographic file on a Dask cluster, partition by partition.

    python examples/dask_geopandas_smooth.py IN OUT [--scheduler tcp://host:8786]
           [--npartitions 8] [--tolerance T | --spacing D | --samples S] [--tension 0.5]
           [--alpha 0] [--backend auto]

IN is any file GeoPandas reads (GeoJSON, GeoPackage, Shapefile, ...); OUT is written by
GeoPandas after its extension (.geojson, .gpkg, ...), with every column, the index order and
the CRS kept. The frame is split into --npartitions partitions with dask-geopandas and each is
smoothed by `cardinal_tess.geo.smooth` through `map_partitions`, on the workers.

Without --scheduler it starts a distributed.LocalCluster on this machine; with it, the same code
runs on a real cluster (each worker process uses its own GPU device, or its CPUs). Tolerance and
spacing are in the data's units: project first (GeoDataFrame.to_crs) when metres matter.
"""

from __future__ import annotations

import argparse


def smooth_frame(frame, npartitions=8, **options):
    """`frame` (a GeoDataFrame) smoothed on the current Dask client, in npartitions partitions."""
    import dask_geopandas

    from cardinal_tess.geo import smooth

    parts = dask_geopandas.from_geopandas(frame, npartitions=npartitions)
    return parts.map_partitions(smooth, meta=parts._meta, **options).compute()


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("input")
    parser.add_argument("output")
    parser.add_argument("--scheduler", help="a running scheduler's address (default: a LocalCluster)")
    parser.add_argument("--npartitions", type=int, default=8)
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--tolerance", type=float)
    group.add_argument("--spacing", type=float)
    group.add_argument("--samples", type=int)
    parser.add_argument("--tension", type=float, default=0.5)
    parser.add_argument("--alpha", type=float, default=0.0)
    parser.add_argument("--backend", default="auto", choices=["auto", "gpu", "cpu"])
    args = parser.parse_args(argv)

    import distributed
    import geopandas

    frame = geopandas.read_file(args.input)
    options = dict(tolerance=args.tolerance, spacing=args.spacing, samples=args.samples, tension=args.tension)
    options.update(alpha=args.alpha, backend=args.backend)
    if args.scheduler:
        with distributed.Client(args.scheduler):
            result = smooth_frame(frame, args.npartitions, **options)
    else:
        with distributed.LocalCluster(dashboard_address=None) as cluster, distributed.Client(cluster):
            result = smooth_frame(frame, args.npartitions, **options)
    result.to_file(args.output)
    print(f"{len(result)} features -> {args.output}")


if __name__ == "__main__":
    main()
