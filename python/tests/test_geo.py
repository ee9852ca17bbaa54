"""cardinal_tess.geo.smooth on shapely geometries, arrays, GeoSeries and GeoDataFrames: every
geometry type, the kinds given back, f64 precision far from the origin, and errors."""

import geopandas
import numpy as np
import pytest
import shapely

from cardinal_tess.geo import smooth

from reference import curve

LINE = shapely.LineString([(0, 0), (1, 2), (3, 1), (4, 3)])
POLYGON = shapely.Polygon([(0, 0), (4, 0), (4, 4), (0, 4)], holes=[[(1, 1), (1, 2), (2, 2), (2, 1)]])
EVERY = [
    LINE,
    shapely.LinearRing([(0, 0), (2, 0), (1, 2)]),
    shapely.MultiLineString([[(0, 0), (1, 1), (2, 0)], [(5, 5), (6, 5)]]),
    POLYGON,
    shapely.MultiPolygon([POLYGON, shapely.Polygon([(10, 10), (12, 10), (11, 12)])]),
    shapely.GeometryCollection([LINE, shapely.Point(1, 2)]),
    shapely.Point(1, 2),
    shapely.MultiPoint([(1, 2), (3, 4)]),
    shapely.LineString(),
    None,
    shapely.LineString([(0, 0, 1), (1, 1, 2), (2, 0, 3)]),
]


def test_one_sample_a_segment_gives_every_geometry_back(backend):
    out = smooth(EVERY, samples=1, backend=backend)
    assert isinstance(out, list) and len(out) == len(EVERY)
    for before, after in zip(EVERY, out):
        if before is None:
            assert after is None
            continue
        assert after.geom_type == before.geom_type
        assert shapely.equals_exact(after, before, tolerance=0), (before, after)
        assert shapely.has_z(after) == shapely.has_z(before)


def test_lines_and_rings_get_their_samples_and_rings_stay_closed(backend):
    out = smooth(np.array(EVERY, dtype=object), samples=4, backend=backend)
    assert isinstance(out, np.ndarray)
    assert len(out[0].coords) == 3 * 4 + 1
    ring = out[1]
    assert ring.geom_type == "LinearRing" and len(ring.coords) == 3 * 4 + 1 and ring.is_closed
    exterior, hole = out[3].exterior, out[3].interiors[0]
    assert len(exterior.coords) == 4 * 4 + 1 and len(hole.coords) == 4 * 4 + 1
    # Orientation kept: the input's exterior and hole wind as they did.
    assert exterior.is_ccw == POLYGON.exterior.is_ccw and hole.is_ccw == POLYGON.interiors[0].is_ccw
    assert [len(g.coords) for g in out[2].geoms] == [2 * 4 + 1, 4 + 1]
    assert [len(p.exterior.coords) for p in out[4].geoms] == [4 * 4 + 1, 3 * 4 + 1]
    assert out[5].geoms[1] == shapely.Point(1, 2)
    # The smoothed line is the reference curve (float32 offsets from the first vertex).
    want, *_ = curve(np.array(LINE.coords), samples=4)
    assert np.allclose(np.array(out[0].coords), want, atol=1e-6)
    assert np.array(out[10].coords).shape == (2 * 4 + 1, 3)


def test_positions_keep_their_precision_far_from_the_origin(backend):
    # Extent 2e-4 degrees near longitude 100, where float32's step is 7.6e-6.
    p = np.array([[100.0000001, 40.0000002], [100.0000501, 40.0000902], [100.0001301, 40.0000402], [100.0002001, 40.0001202]])
    out = np.array(smooth(shapely.LineString(p), samples=10, backend=backend).coords)
    want, *_ = curve(p, samples=10)
    assert np.max(np.abs(out - want)) <= 1e-6 * 2e-4
    assert np.array_equal(out[::10], p), "the input vertices come out exactly"


def test_geoseries_and_geodataframes_keep_index_crs_and_columns():
    frame = geopandas.GeoDataFrame(
        {"name": ["a", "b", "c"], "n": [1, 2, 3]},
        geometry=geopandas.GeoSeries([LINE, POLYGON, None], crs="EPSG:4326", index=[10, 20, 30]),
        index=[10, 20, 30],
    ).rename_geometry("geom")
    out = smooth(frame, samples=3, backend="cpu")
    assert isinstance(out, geopandas.GeoDataFrame)
    assert list(out.index) == [10, 20, 30] and list(out.columns) == list(frame.columns)
    assert out.geometry.name == "geom" and out.crs == frame.crs
    assert list(out["name"]) == ["a", "b", "c"]
    assert len(out.geometry.iloc[0].coords) == 3 * 3 + 1 and out.geometry.iloc[2] is None
    assert frame.geometry.iloc[0] == LINE, "the input is left as it was"
    series = frame.geometry.rename("roads")
    smoothed = smooth(series, samples=3, backend="cpu")
    assert isinstance(smoothed, geopandas.GeoSeries)
    assert smoothed.name == "roads" and smoothed.crs == series.crs and list(smoothed.index) == [10, 20, 30]
    assert smoothed.iloc[1].equals(out.geometry.iloc[1])


def test_tolerance_and_spacing_apply():
    loose, tight = (smooth(LINE, tolerance=t, backend="cpu") for t in (0.1, 0.001))
    assert len(tight.coords) > len(loose.coords) > 4
    spaced = np.array(smooth(LINE, spacing=0.25, backend="cpu").coords)
    steps = np.linalg.norm(np.diff(spaced[:-1], axis=0), axis=1)
    assert np.all(steps <= 0.25 + 1e-6)


def test_bad_geometries_are_refused_naming_them():
    with pytest.raises(ValueError, match="geometry 1: a line needs 2 distinct positions"):
        smooth([LINE, shapely.LineString([(1, 1), (1, 1)])], backend="cpu")
    with pytest.raises(ValueError, match="geometry 0: a ring needs 3 distinct positions"):
        smooth([shapely.Polygon([(0, 0), (1, 1), (0, 0), (1, 1)])], backend="cpu")
    with pytest.raises(ValueError, match="geometry 2: coordinate 1e.31 is outside"):
        smooth([LINE, LINE, shapely.LineString([(1, 1), (2, 1e31)])], backend="cpu")
    with pytest.raises(TypeError, match="not str"):
        smooth("LINESTRING (0 0, 1 1)")
