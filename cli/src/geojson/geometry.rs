//! GeoJSON geometries as curves and back: a LineString is an open curve, each part of a
//! MultiLineString one, each Polygon ring a closed curve (its repeated closing vertex dropped,
//! then restored), MultiPolygon likewise, a GeometryCollection recursively; Points, MultiPoints
//! and null pass through. Positions are 2D or 3D, in f64.

use std::io::{self, Write};

use serde_json::value::RawValue;

use super::read::Object;

/// A line of a geometry: its positions as given (`dims` f64 each; a ring's closing repeat
/// too) and whether it is a ring.
pub struct Line {
    pub coords: Vec<f64>,
    pub dims: usize,
    pub ring: bool,
}

/// A geometry, parsed as far as its lines.
pub enum Geometry {
    /// Positions to smooth: the geometry's members (`coordinates` among them, replaced on
    /// output) and its lines, grouped as its type nests them.
    Lines {
        members: Object,
        kind: Kind,
        lines: Vec<Line>,
        rings_per_polygon: Vec<usize>,
    },
    /// A GeometryCollection: its members (`geometries` replaced on output) and geometries.
    Collection {
        members: Object,
        geometries: Vec<Geometry>,
    },
    /// Written back as it came (Point, MultiPoint).
    Verbatim(Object),
    Null,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    LineString,
    MultiLineString,
    Polygon,
    MultiPolygon,
}

impl Geometry {
    /// Parses a geometry: a JSON object or null.
    pub fn parse(value: &RawValue) -> Result<Geometry, String> {
        if value.get() == "null" {
            return Ok(Geometry::Null);
        }
        let members = serde_json::from_str::<super::read::ObjectText>(value.get())
            .map_err(|_| "a geometry must be a JSON object or null".to_string())?;
        Geometry::from_members(members.0)
    }

    /// Parses a geometry object's members.
    pub fn from_members(members: Object) -> Result<Geometry, String> {
        let ty = member(&members, "type").ok_or("a geometry has no `type`")?;
        let ty: String = serde_json::from_str(ty.get()).map_err(|_| "a geometry's `type` must be a string")?;
        let kind = match ty.as_str() {
            "Point" | "MultiPoint" => return Ok(Geometry::Verbatim(members)),
            "GeometryCollection" => {
                let list = member(&members, "geometries").ok_or("a GeometryCollection has no `geometries`")?;
                let list: Vec<Box<RawValue>> =
                    serde_json::from_str(list.get()).map_err(|_| "`geometries` must be an array")?;
                let geometries = list.iter().map(|g| Geometry::parse(g)).collect::<Result<_, _>>()?;
                return Ok(Geometry::Collection { members, geometries });
            }
            "LineString" => Kind::LineString,
            "MultiLineString" => Kind::MultiLineString,
            "Polygon" => Kind::Polygon,
            "MultiPolygon" => Kind::MultiPolygon,
            other => return Err(format!("unknown geometry type `{}`", crate::formats::quote(other))),
        };
        let coordinates = member(&members, "coordinates").ok_or(format!("a {ty} has no `coordinates`"))?;
        let bad = |e: serde_json::Error| {
            format!("a {ty}'s coordinates: {}", e.to_string().split(" at line").next().unwrap_or(""))
        };
        let (mut lines, mut rings_per_polygon) = (Vec::new(), Vec::new());
        match kind {
            Kind::LineString => {
                let line: Vec<Vec<f64>> = serde_json::from_str(coordinates.get()).map_err(bad)?;
                lines.push(to_line(&line, false)?);
            }
            Kind::MultiLineString | Kind::Polygon => {
                let parts: Vec<Vec<Vec<f64>>> = serde_json::from_str(coordinates.get()).map_err(bad)?;
                for part in &parts {
                    lines.push(to_line(part, kind == Kind::Polygon)?);
                }
            }
            Kind::MultiPolygon => {
                let polygons: Vec<Vec<Vec<Vec<f64>>>> = serde_json::from_str(coordinates.get()).map_err(bad)?;
                for polygon in &polygons {
                    rings_per_polygon.push(polygon.len());
                    for ring in polygon {
                        lines.push(to_line(ring, true)?);
                    }
                }
            }
        }
        Ok(Geometry::Lines { members, kind, lines, rings_per_polygon })
    }

    /// Every line, in order (collections' members' lines in turn).
    pub fn lines(&self) -> Vec<&Line> {
        match self {
            Geometry::Lines { lines, .. } => lines.iter().collect(),
            Geometry::Collection { geometries, .. } => geometries.iter().flat_map(Geometry::lines).collect(),
            Geometry::Verbatim(_) | Geometry::Null => Vec::new(),
        }
    }

    /// Writes the geometry with its lines' positions replaced by `smoothed`, one per line in
    /// [`Geometry::lines`]'s order (each `dims` f64 per position, a ring's closing position
    /// included), each number through `number`.
    pub fn write(
        &self,
        out: &mut Vec<u8>,
        smoothed: &mut impl Iterator<Item = Vec<f64>>,
        number: &mut impl FnMut(&mut Vec<u8>, f64),
    ) -> io::Result<()> {
        match self {
            Geometry::Verbatim(members) => write_object(out, members, |_, _| Ok(false))?,
            Geometry::Null => out.extend_from_slice(b"null"),
            Geometry::Collection { members, geometries } => {
                write_object(out, members, |out, name| {
                    if name != "geometries" {
                        return Ok(false);
                    }
                    out.push(b'[');
                    for (k, g) in geometries.iter().enumerate() {
                        if k > 0 {
                            out.push(b',');
                        }
                        g.write(out, smoothed, number)?;
                    }
                    out.push(b']');
                    Ok(true)
                })?;
            }
            Geometry::Lines { members, kind, lines, rings_per_polygon } => {
                write_object(out, members, |out, name| {
                    if name != "coordinates" {
                        return Ok(false);
                    }
                    let mut line = |out: &mut Vec<u8>, dims: usize| {
                        let coords = smoothed.next().expect("a smoothed line per line");
                        write_positions(out, &coords, dims, number);
                    };
                    match kind {
                        Kind::LineString => line(out, lines[0].dims),
                        Kind::MultiLineString | Kind::Polygon => {
                            out.push(b'[');
                            for (k, l) in lines.iter().enumerate() {
                                if k > 0 {
                                    out.push(b',');
                                }
                                line(out, l.dims);
                            }
                            out.push(b']');
                        }
                        Kind::MultiPolygon => {
                            out.push(b'[');
                            let mut next = lines.iter();
                            for (p, &rings) in rings_per_polygon.iter().enumerate() {
                                out.extend_from_slice(if p > 0 { b",[" } else { b"[" });
                                for k in 0..rings {
                                    if k > 0 {
                                        out.push(b',');
                                    }
                                    line(out, next.next().expect("counted").dims);
                                }
                                out.push(b']');
                            }
                            out.push(b']');
                        }
                    }
                    Ok(true)
                })?;
            }
        }
        Ok(())
    }
}

/// The raw value of member `name`.
pub fn member<'o>(members: &'o Object, name: &str) -> Option<&'o RawValue> {
    members.iter().find(|(n, _)| n == name).map(|(_, v)| &**v)
}

/// Writes `{"name":value,..}` in order, `replace` writing a member's value itself when it
/// returns true.
pub fn write_object(
    out: &mut Vec<u8>,
    members: &Object,
    mut replace: impl FnMut(&mut Vec<u8>, &str) -> io::Result<bool>,
) -> io::Result<()> {
    out.push(b'{');
    for (k, (name, value)) in members.iter().enumerate() {
        if k > 0 {
            out.push(b',');
        }
        serde_json::to_writer(&mut *out, name)?;
        out.push(b':');
        if !replace(out, name)? {
            out.write_all(value.get().as_bytes())?;
        }
    }
    out.push(b'}');
    Ok(())
}

/// `[[x,y],..]` of `dims` per position.
fn write_positions(out: &mut Vec<u8>, coords: &[f64], dims: usize, number: &mut impl FnMut(&mut Vec<u8>, f64)) {
    out.push(b'[');
    for (k, p) in coords.chunks_exact(dims).enumerate() {
        out.extend_from_slice(if k > 0 { b",[" } else { b"[" });
        for (c, &v) in p.iter().enumerate() {
            if c > 0 {
                out.push(b',');
            }
            number(out, v);
        }
        out.push(b']');
    }
    out.push(b']');
}

/// A line of positions as given, all 2D or all 3D and within the library's range.
fn to_line(positions: &[Vec<f64>], ring: bool) -> Result<Line, String> {
    let dims = positions.first().map_or(2, Vec::len);
    if !(2..=3).contains(&dims) {
        return Err(format!("a position has {dims} numbers: expected 2 or 3"));
    }
    let mut coords: Vec<f64> = Vec::with_capacity(positions.len() * dims);
    for (i, p) in positions.iter().enumerate() {
        if p.len() != dims {
            return Err(format!("position {i} has {} numbers where the first has {dims}", p.len()));
        }
        if let Some(v) = p.iter().find(|v| v.abs() > f64::from(cardinal_tess::MAX_COORDINATE)) {
            return Err(format!("position {i}: {v:e} {}", crate::formats::out_of_range()));
        }
        coords.extend_from_slice(p);
    }
    Ok(Line { coords, dims, ring })
}
