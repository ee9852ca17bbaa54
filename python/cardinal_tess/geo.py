"""Smooth shapely geometries, GeoSeries and GeoDataFrames through every vertex.

``smooth`` maps geometries to curves as ``cardinal-tess tessellate`` maps GeoJSON: a LineString
is an open curve (reflect ends), each part of a MultiLineString one, each Polygon ring (and a
LinearRing) a closed curve, its closing vertex restored; MultiPolygon likewise; a
GeometryCollection part by part. Points, MultiPoints, empty geometries and None pass through.

It is vectorized: shapely 2's coordinate arrays in, a native call per kind of line (open or
closed, 2D or 3D), shapely's array constructors out; no Python loop per geometry (a
GeometryCollection, which shapely cannot take apart in one call, goes one at a time).

Precision: coordinates are float64. Each line is tessellated relative to its first vertex
(the library's f64 entry points, as the CLI's GeoJSON), so the error follows the line's extent,
not where it lies; input vertices that the output keeps (the u = 0 samples and the end points)
are the input's own, exactly.
"""

import numpy as np

from ._native import MAX_COORDINATE
from ._native import smooth_lines as _smooth_lines

__all__ = ["smooth"]

# shapely's geometry type ids.
_LINESTRING, _LINEARRING, _POLYGON, _MULTILINESTRING, _MULTIPOLYGON, _COLLECTION = 1, 2, 3, 5, 6, 7


def smooth(geometries, *, tolerance=None, spacing=None, samples=None, tension=0.5, alpha=0.0, backend="auto"):
    """Smooths every line and polygon ring of ``geometries`` with a Cardinal spline.

    geometries: a shapely geometry, a list or NumPy array of them (None allowed), a GeoSeries,
        or a GeoDataFrame (its active geometry column).
    samples, tolerance, spacing: how to sample each segment, as ``cardinal_tess.tessellate``
        takes them (in the coordinates' units: degrees for longitude/latitude; project first,
        e.g. with GeoSeries.to_crs, when metres matter). Default: 16 samples a segment.
    tension, alpha: the spline's tension (0.5 is Catmull-Rom) and parameterization.
    backend: "auto", "gpu" or "cpu".

    Returns the same kind: a geometry, a list, an array, or a GeoSeries / GeoDataFrame with its
    index, CRS, name and other columns kept. Raises ValueError naming the geometry for a line
    with fewer than 2 positions (after merging repeats), a ring with fewer than 3, or a
    coordinate past the library's range.
    """
    options = dict(tolerance=tolerance, spacing=spacing, samples=samples, tension=tension, alpha=alpha, backend=backend)
    array, rebuild = _as_array(geometries)
    # In slices: each one's arrays stay in memory the allocator reuses (a single pass over a
    # hundred thousand lines spends more on fresh pages than on the curves).
    out = np.empty(len(array), dtype=object)
    for start in range(0, len(array), _SLICE):
        out[start : start + _SLICE] = _smooth_array(array[start : start + _SLICE], options)
    return rebuild(out)


# Geometries smoothed at a time.
_SLICE = 4096


def _as_array(geometries):
    """An object array of the geometries, and how to give the result back as their kind."""
    import shapely

    module = type(geometries).__module__ or ""
    if module.startswith("geopandas"):
        import geopandas

        if isinstance(geometries, geopandas.GeoDataFrame):
            frame = geometries
            column = frame.geometry.name

            def to_frame(out):
                result = frame.copy()
                result[column] = geopandas.GeoSeries(out, index=frame.index, crs=frame.crs)
                return result

            return np.asarray(frame.geometry.array, dtype=object), to_frame
        if isinstance(geometries, geopandas.GeoSeries):
            series = geometries
            return np.asarray(series.array, dtype=object), lambda out: geopandas.GeoSeries(
                out, index=series.index, crs=series.crs, name=series.name
            )
    if isinstance(geometries, shapely.Geometry):
        return np.array([geometries], dtype=object), lambda out: out[0]
    if isinstance(geometries, (list, tuple)):
        array = np.empty(len(geometries), dtype=object)
        array[:] = list(geometries)
        return array, lambda out: type(geometries)(out)
    if isinstance(geometries, np.ndarray):
        return geometries.astype(object, copy=False).ravel(), lambda out: out.reshape(geometries.shape)
    raise TypeError(
        "smooth takes a shapely geometry, a list or array of them, a GeoSeries or a GeoDataFrame, "
        f"not {type(geometries).__name__}"
    )


def _smooth_array(geoms, options):
    """The geometries of a 1-D object array, smoothed."""
    import shapely
    from shapely import GeometryType as G

    out = geoms.copy()
    types = shapely.get_type_id(geoms)
    types[shapely.is_empty(geoms) & (types >= 0)] = -1  # empty: passed through
    z = shapely.has_z(geoms)
    for has_z in (False, True):
        pick = lambda kind: np.flatnonzero((types == kind) & (z == has_z))  # noqa: E731
        run = lambda parts, closed, owners: _lines(parts, closed, has_z, options, owners)  # noqa: E731
        at = pick(_LINESTRING)
        if len(at):
            out[at] = shapely.from_ragged_array(G.LINESTRING, *run(geoms[at], False, at))
        at = pick(_LINEARRING)
        if len(at):
            points, (offsets,) = run(geoms[at], True, at)
            out[at] = shapely.linearrings(points, indices=np.repeat(np.arange(len(at)), np.diff(offsets)))
        at = pick(_MULTILINESTRING)
        if len(at):
            parts, owner = shapely.get_parts(geoms[at], return_index=True)
            points, offsets = run(parts, False, at[owner])
            out[at] = shapely.from_ragged_array(G.MULTILINESTRING, points, offsets + (_offsets(owner, len(at)),))
        at = pick(_POLYGON)
        if len(at):
            rings, owner = shapely.get_rings(geoms[at], return_index=True)
            points, offsets = run(rings, True, at[owner])
            out[at] = shapely.from_ragged_array(G.POLYGON, points, offsets + (_offsets(owner, len(at)),))
        at = pick(_MULTIPOLYGON)
        if len(at):
            polygons, polygon_owner = shapely.get_parts(geoms[at], return_index=True)
            rings, ring_owner = shapely.get_rings(polygons, return_index=True)
            points, offsets = run(rings, True, at[polygon_owner[ring_owner]])
            nested = (_offsets(ring_owner, len(polygons)), _offsets(polygon_owner, len(at)))
            out[at] = shapely.from_ragged_array(G.MULTIPOLYGON, points, offsets + nested)
    for i in np.flatnonzero(types == _COLLECTION):
        out[i] = shapely.geometrycollections(list(_smooth_array(shapely.get_parts(geoms[i]), options)))
    return out


def _offsets(owner, count):
    """Offsets (count + 1) of parts grouped in order by their `owner` index."""
    return np.concatenate([[0], np.cumsum(np.bincount(owner, minlength=count))]).astype(np.int64)


def _lines(parts, closed, has_z, options, owners):
    """The smoothed curves of `parts` (LineStrings or LinearRings; closed: rings, their closing
    vertex dropped here and restored by the native call): (points, (offsets,)), ragged."""
    import shapely

    coords, part = shapely.get_coordinates(parts, include_z=has_z, return_index=True)
    counts = np.bincount(part, minlength=len(parts))
    if closed:
        keep = np.ones(len(coords), bool)
        keep[np.cumsum(counts) - 1] = False
        coords, part, counts = coords[keep], part[keep], counts - 1
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
    _check(coords, part, counts, starts, closed, owners)
    offsets = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
    points, out_offsets = _smooth_lines(np.ascontiguousarray(coords), offsets, closed=closed, **options)
    return points, (out_offsets,)


def _check(coords, part, counts, starts, closed, owners):
    """Refuses a coordinate past the library's range, and a line with fewer than 2 distinct
    positions (3 for a ring), in O(N)."""
    if len(coords) and np.abs(coords).max() > MAX_COORDINATE:
        row = int(np.flatnonzero(~(np.abs(coords) <= MAX_COORDINATE).all(axis=1))[0])
        value = coords[row][~(np.abs(coords[row]) <= MAX_COORDINATE)][0]
        raise ValueError(
            f"geometry {int(owners[part[row]])}: coordinate {value:g} is outside the accepted range ±{MAX_COORDINATE:g}"
        )
    ok = counts > 0
    if len(coords) and ok.any():
        at = starts[ok]
        if closed:
            # A position other than the first, then one other than both.
            differs = np.any(coords != coords[starts[part]], axis=1)
            found = np.logical_or.reduceat(differs, at)
            second = np.minimum.reduceat(np.where(differs, np.arange(len(coords)), len(coords)), at)
            other = np.full(len(counts), len(coords) - 1)
            other[ok] = np.minimum(second, len(coords) - 1)
            third = differs & np.any(coords != coords[other[part]], axis=1)
            found &= np.logical_or.reduceat(third, at)
        else:
            # A position other than the one before it, within the line.
            changes = np.concatenate([[False], np.any(coords[1:] != coords[:-1], axis=1)])
            changes[at] = False
            found = np.logical_or.reduceat(changes, at)
        ok[ok] = found
    if not ok.all():
        k = int(np.flatnonzero(~ok)[0])
        what = "a ring needs 3 distinct positions" if closed else "a line needs 2 distinct positions"
        raise ValueError(f"geometry {int(owners[k])}: {what}")
