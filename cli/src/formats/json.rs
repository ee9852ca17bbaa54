//! JSON: an array of curves. A curve is an array of points, or an object
//! `{"curve": id, "points": [...]}` (other keys are ignored, so tessellate's own JSON output reads
//! back in); a point is an array of 2, 3 or 4 numbers, the same count throughout the file:
//!
//! ```json
//! [[[0, 1], [1, 3], [2, 1]], {"curve": 7, "points": [[0, 0], [1, 1]]}]
//! ```
//!
//! Output is the same array with, per curve, its id, points, and each point's segment and u
//! (and tangents when asked): `[{"curve":7,"points":[[x,y],..],"segment":[0,..],"u":[0,..]}]`.
//! Reading streams: a parser thread hands out chunks of curves as it goes (long ones in pieces).

use std::fmt;
use std::io::{self, BufReader, Read, Write};
use std::path::{Path, PathBuf};

use cardinal_tess::{Dims, Ends, Error, MAX_COORDINATE, Tessellation, sample_u};
use serde::de::{self, DeserializeSeed, Deserializer, IgnoredAny, MapAccess, SeqAccess, Visitor};

use crate::formats::chunk::{ChunkBudget, ChunkBuilder, Emit, InputChunk, PushError, Threaded};
use crate::formats::{ChunkWriter, out_of_range};
use crate::output_file::{TempFile, bad_data};

/// Streams curves out of a JSON file, parsed on its own thread.
pub fn reader(input: Box<dyn Read + Send>, source: &str, ends: Ends, budget: ChunkBudget) -> Threaded {
    let source = source.to_string();
    Threaded::spawn(move |emit| parse(input, &source, ends, budget, emit))
}

/// Parses the whole input, sending chunks as they fill and then the last one.
fn parse(
    input: Box<dyn Read + Send>,
    source: &str,
    ends: Ends,
    budget: ChunkBudget,
    emit: &Emit,
) -> Result<(), String> {
    let mut reader = BufReader::with_capacity(1 << 16, input);
    let mut first = [0u8; 1];
    let mut at_start = true;
    loop {
        let read = reader.read(&mut first);
        // A UTF-8 byte-order mark, as editors on Windows write (the CSV reader skips it too).
        if at_start && matches!(read, Ok(1)) && first[0] == 0xEF {
            let mut rest = [0u8; 2];
            if reader.read_exact(&mut rest).is_err() || rest != [0xBB, 0xBF] {
                return Err(format!("{source}: expected a JSON array of curves"));
            }
            at_start = false;
            continue;
        }
        at_start = false;
        match read {
            Ok(0) => return Err(format!("{source} is empty: expected a JSON array of curves")),
            Ok(_) if first[0].is_ascii_whitespace() => continue,
            Ok(_) => break,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(format!("cannot read {source}: {e}")),
        }
    }
    let mut context = Context { ends, budget, builder: None, open: false, curves: 0, emit, stopped: false };
    let input = ShortStrings { inner: (&first[..]).chain(reader), in_string: false, escaped: false, run: 0, depth: 0 };
    let mut de = serde_json::Deserializer::from_reader(input);
    let result = Curves(&mut context).deserialize(&mut de).and_then(|()| de.end());
    match result {
        Ok(()) => {
            let mut builder = context.builder.unwrap_or_else(|| ChunkBuilder::new(Dims::D2, ends, budget));
            builder.finish();
            while let Some(chunk) = builder.take_ready().map_err(|e| format!("{source}: {e}"))? {
                emit.send(chunk).map_err(|_| "the reader was closed".to_string())?;
            }
            Ok(())
        }
        // The consumer went away: nobody to tell.
        Err(_) if context.stopped => Err("the reader was closed".to_string()),
        Err(e) if e.is_io() && e.io_error_kind() == Some(io::ErrorKind::InvalidData) => Err(format!("{source}: {e}")),
        Err(e) if e.is_io() => Err(format!("cannot read {source}: {e}")),
        Err(e) => Err(format!("{source}: {e}")),
    }
}

/// The longest string read: curves hold numbers and a few short keys, and serde_json would
/// hold a string whole (and echo it in its message) before rejecting it.
const MAX_STRING: usize = 1024;

/// The deepest nesting read: curves need 4 levels (`[{"points": [[x, y]]}]`), and serde_json
/// skips an ignored value with a byte of memory per level, however deep.
const MAX_DEPTH: usize = 64;

/// Passes JSON through, refusing any string longer than [`MAX_STRING`] bytes and any nesting
/// deeper than [`MAX_DEPTH`], so that memory stays bounded whatever the input.
struct ShortStrings<R> {
    inner: R,
    in_string: bool,
    escaped: bool,
    run: usize,
    depth: usize,
}

impl<R: Read> Read for ShortStrings<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let n = self.inner.read(buf)?;
        for &b in &buf[..n] {
            if self.in_string {
                self.run += 1;
                match (self.escaped, b) {
                    (true, _) => self.escaped = false,
                    (false, b'\\') => self.escaped = true,
                    (false, b'"') => self.in_string = false,
                    _ => {}
                }
                if self.run > MAX_STRING {
                    return Err(io::Error::new(
                        io::ErrorKind::InvalidData,
                        format!("a string is longer than {MAX_STRING} bytes (curves hold numbers and short keys)"),
                    ));
                }
            } else {
                match b {
                    b'"' => (self.in_string, self.run) = (true, 0),
                    b'[' | b'{' => self.depth += 1,
                    b']' | b'}' => self.depth = self.depth.saturating_sub(1),
                    _ => {}
                }
                if self.depth > MAX_DEPTH {
                    return Err(io::Error::new(
                        io::ErrorKind::InvalidData,
                        format!("arrays or objects nest more than {MAX_DEPTH} deep (curves need 4 levels)"),
                    ));
                }
            }
        }
        Ok(n)
    }
}

/// The parser's state, shared by the visitors.
struct Context<'e> {
    ends: Ends,
    budget: ChunkBudget,
    /// Made at the first point, which fixes the dimension.
    builder: Option<ChunkBuilder>,
    /// Whether the builder has the curve being read open.
    open: bool,
    /// Curves read so far: the next curve's index.
    curves: usize,
    emit: &'e Emit,
    /// Set when the reader went away, to stop quietly.
    stopped: bool,
}

impl Context<'_> {
    /// Ends the curve being read (named `id` when the file names it), and sends the chunks that
    /// are full.
    fn finish_curve<E: de::Error>(&mut self, id: Option<i64>) -> Result<(), E> {
        let index = self.curves;
        let name = id.unwrap_or(index as i64);
        let Some(builder) = &mut self.builder else {
            return Err(E::custom(format!("curve {name} (number {}) has no points", index + 1)));
        };
        if !std::mem::take(&mut self.open) {
            builder.begin(name);
        }
        if id.is_some() && !builder.set_id(name) {
            return Err(E::custom(format!(
                "curve number {}: its `curve` key comes after {} points, too many to hold; put `curve` before `points`",
                index + 1,
                builder.open_points()
            )));
        }
        builder.end().map_err(|e| match e {
            PushError::Curve(Error::CurveTooShort { points, ends, needed, .. }) => E::custom(format!(
                "curve {name} (number {}) has {points} point{} but ends `{ends}` need at least {needed}",
                index + 1,
                if points == 1 { "" } else { "s" }
            )),
            other => E::custom(format!("curve {name} (number {}): {other}", index + 1)),
        })?;
        self.curves += 1;
        self.send_ready()
    }

    /// Adds one point to the curve being read (opened as curve `id` at its first point).
    fn add_point<E: de::Error>(&mut self, coords: &[f32], id: Option<i64>) -> Result<(), E> {
        let index = self.curves;
        let builder = self.builder.as_mut().expect("check_point makes the builder");
        if !std::mem::replace(&mut self.open, true) {
            builder.begin(id.unwrap_or(index as i64));
        }
        builder.extend(coords).map_err(|e| E::custom(format!("curve number {}: {e}", index + 1)))?;
        self.send_ready()
    }

    /// Sends the chunks that are full.
    fn send_ready<E: de::Error>(&mut self) -> Result<(), E> {
        let builder = self.builder.as_mut().expect("a curve was read");
        while let Some(chunk) = builder.take_ready().map_err(|e| E::custom(e.to_string()))? {
            if self.emit.send(chunk).is_err() {
                self.stopped = true;
                return Err(E::custom("the reader was closed"));
            }
        }
        Ok(())
    }

    /// Checks a point's dimension against the file's.
    fn check_point<E: de::Error>(&mut self, count: usize) -> Result<(), E> {
        let curve = self.curves + 1;
        match &self.builder {
            Some(b) if b.dims().count() == count => Ok(()),
            Some(b) => Err(E::custom(format!(
                "curve number {curve} has a point of {count} coordinates, but the file's points have {} (mixed dimensions)",
                b.dims().count()
            ))),
            None => {
                let dims = Dims::from_count(count).map_err(|_| {
                    E::custom(format!("curve number {curve}: a point has {count} coordinates; expected 2, 3 or 4"))
                })?;
                self.builder = Some(ChunkBuilder::new(dims, self.ends, self.budget));
                Ok(())
            }
        }
    }
}

/// The top-level array of curves.
struct Curves<'c, 'e>(&'c mut Context<'e>);

impl<'de> DeserializeSeed<'de> for Curves<'_, '_> {
    type Value = ();
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        // Any, not seq: a lone curve object gets its own message rather than "invalid type: map".
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Curves<'_, '_> {
    type Value = ();
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("an array of curves")
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        while seq.next_element_seed(Curve(&mut *self.0))?.is_some() {}
        Ok(())
    }
    fn visit_map<A: MapAccess<'de>>(self, _: A) -> Result<(), A::Error> {
        Err(de::Error::custom("expected an array of curves, not an object (wrap a single curve in [ ])"))
    }
}

/// One curve: an array of points, or an object with `points` and an optional integer `curve`.
struct Curve<'c, 'e>(&'c mut Context<'e>);

impl<'de> DeserializeSeed<'de> for Curve<'_, '_> {
    type Value = ();
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Curve<'_, '_> {
    type Value = ();
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "curve number {}: an array of points or an object with `points`", self.0.curves + 1)
    }
    fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<(), A::Error> {
        Points(&mut *self.0, None).visit_seq(seq)?;
        self.0.finish_curve(None)
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        let (mut id, mut has_points) = (None, false);
        while let Some(key) = map.next_key::<String>()? {
            match key.as_str() {
                "curve" => id = Some(map.next_value::<i64>()?),
                "points" if !has_points => {
                    has_points = true;
                    map.next_value_seed(Points(&mut *self.0, id))?;
                }
                "points" => return Err(de::Error::duplicate_field("points")),
                _ => {
                    map.next_value::<IgnoredAny>()?;
                }
            }
        }
        if !has_points {
            return Err(de::Error::custom(format!("curve number {} has no `points`", self.0.curves + 1)));
        }
        self.0.finish_curve(id)
    }
}

/// A curve's array of points, added to the curve being read (named by its id when the file gave
/// it before the points).
struct Points<'c, 'e>(&'c mut Context<'e>, Option<i64>);

impl<'de> DeserializeSeed<'de> for Points<'_, '_> {
    type Value = ();
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_seq(self)
    }
}

impl<'de> Visitor<'de> for Points<'_, '_> {
    type Value = ();
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "curve number {}: an array of points", self.0.curves + 1)
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        loop {
            // A number where the file's first point should be: the file is one bare curve.
            let seed = PointSeed { curve: self.0.curves + 1, bare_curve: self.0.curves == 0 && !self.0.open };
            let Some(point) = seq.next_element_seed(seed)? else { break };
            self.0.check_point(point.len)?;
            self.0.add_point(&point.coords[..point.len], self.1)?;
        }
        Ok(())
    }
}

/// One point: 2 to 4 finite numbers (more are reported by the dimension check).
struct Point {
    coords: [f32; 4],
    len: usize,
}

/// Reads a [`Point`] of curve number `curve`; `bare_curve` when it would be the file's first point.
struct PointSeed {
    curve: usize,
    bare_curve: bool,
}

impl<'de> DeserializeSeed<'de> for PointSeed {
    type Value = Point;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Point, D::Error> {
        d.deserialize_any(self)
    }
}

impl PointSeed {
    fn not_a_point<E: de::Error>(self) -> Result<Point, E> {
        Err(E::custom(if self.bare_curve {
            "expected an array of curves, each an array of points: this is one curve (wrap it in [ ])".to_string()
        } else {
            format!("curve number {}: a point must be an array of 2, 3 or 4 numbers, not a number", self.curve)
        }))
    }
}

impl<'de> Visitor<'de> for PointSeed {
    type Value = Point;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a point: an array of 2, 3 or 4 numbers")
    }
    fn visit_f64<E: de::Error>(self, _: f64) -> Result<Point, E> {
        self.not_a_point()
    }
    fn visit_i64<E: de::Error>(self, _: i64) -> Result<Point, E> {
        self.not_a_point()
    }
    fn visit_u64<E: de::Error>(self, _: u64) -> Result<Point, E> {
        self.not_a_point()
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Point, A::Error> {
        let mut point = Point { coords: [0.0; 4], len: 0 };
        while let Some(v) = seq.next_element::<f64>()? {
            let value = v as f32;
            if !value.is_finite() {
                return Err(de::Error::custom(format!("the coordinate {v} is not a finite f32")));
            }
            if value.abs() > MAX_COORDINATE {
                return Err(de::Error::custom(format!("the coordinate {value:e} {}", out_of_range())));
            }
            if point.len == 4 {
                return Err(de::Error::custom("a point has more than 4 coordinates"));
            }
            point.coords[point.len] = value;
            point.len += 1;
        }
        Ok(point)
    }
}

/// Streams the tessellation out as the JSON array described above. A curve cut into pieces is
/// still one object: its points are written as they come, its `segment` and `u` made from its
/// counts at its end, and its tangents (which follow the points) kept in a scratch file until then.
pub struct Writer<'a> {
    out: &'a mut dyn Write,
    scratch: PathBuf,
    curves: usize,
    /// The curve being written, when it goes on in the next chunk.
    open: Option<OpenCurve>,
}

/// What a curve written over several chunks needs at its end.
#[derive(Default)]
struct OpenCurve {
    points: u64,
    segments: u64,
    tangents: Option<TempFile>,
    /// Tolerance mode: every segment's samples so far (4 bytes a segment; empty in uniform
    /// mode); spacing mode: every segment's marks.
    segment_samples: Vec<u32>,
    /// Spacing mode: every point's u so far (4 bytes a point; a curve has at most
    /// `MAX_SPACING_POINTS`).
    u: Option<Vec<f32>>,
}

impl OpenCurve {
    /// The segment and u of each of the curve's points: S samples a segment (`uniform`), else
    /// each segment's own; an open curve's end point is its last segment's u = 1.
    fn samples(&self, uniform: Option<u32>) -> Box<dyn Iterator<Item = (u64, f32)> + '_> {
        let last = self.segments.saturating_sub(1);
        if let Some(u) = &self.u {
            // Spacing mode: each segment's marks, then the end point; the u are the points' own.
            let inner = self.segment_samples.iter().enumerate();
            let segments = inner.flat_map(|(g, &n)| std::iter::repeat_n(g as u64, n as usize));
            return Box::new(segments.chain(std::iter::repeat(last)).zip(u.iter().copied()));
        }
        match uniform {
            Some(s) => Box::new((0..self.points).map(move |p| {
                let segment = (p / u64::from(s)).min(last);
                (segment, sample_u((p - segment * u64::from(s)) as u32, s))
            })),
            None => {
                let inner = self.segment_samples.iter().enumerate();
                let inner = inner.flat_map(|(g, &n)| (0..n).map(move |j| (g as u64, sample_u(j, n))));
                let end = (last, 1.0);
                Box::new(inner.chain(std::iter::repeat(end)).take(self.points as usize))
            }
        }
    }
}

impl<'a> Writer<'a> {
    pub fn new(out: &'a mut dyn Write, scratch: &Path) -> Self {
        Writer { out, scratch: scratch.to_path_buf(), curves: 0, open: None }
    }
}

impl ChunkWriter for Writer<'_> {
    fn write_chunk(&mut self, input: &InputChunk, t: &Tessellation) -> io::Result<()> {
        let d = t.dims().count();
        for (c, id) in input.ids.iter().enumerate() {
            let range = t.curve_offsets()[c]..t.curve_offsets()[c + 1];
            let (positions, tangents) = (&t.positions()[range.start * d..range.end * d], t.tangents());
            let tangents = tangents.map(|all| &all[range.start * d..range.end * d]);
            let out = &mut *self.out;
            let mut curve = match self.open.take() {
                Some(curve) if !input.starts(c) => curve,
                _ => {
                    out.write_all(if self.curves == 0 { b"[\n" } else { b",\n" })?;
                    self.curves += 1;
                    write!(out, "{{\"curve\":{id},\"points\":[")?;
                    let spool = tangents.is_some() && !input.ends_here(c);
                    OpenCurve {
                        tangents: if spool { Some(TempFile::new(&self.scratch)?) } else { None },
                        ..Default::default()
                    }
                }
            };
            write_vector_items(out, positions, d, curve.points == 0)?;
            if let (Some(spool), Some(tangents)) = (&mut curve.tangents, tangents) {
                write_vector_items(spool.writer(), tangents, d, curve.points == 0)?;
            }
            curve.points += (range.end - range.start) as u64;
            curve.segments += t.segment_count(c).expect("in range") as u64;
            if let Some(n) = t.curve_segment_samples(c) {
                curve.segment_samples.extend_from_slice(n);
            }
            if let Some(u) = t.point_u() {
                curve.u.get_or_insert_with(Vec::new).extend_from_slice(&u[range.clone()]);
            }
            if !input.ends_here(c) {
                self.open = Some(curve);
                continue;
            }
            out.write_all(b"],\"segment\":[")?;
            let uniform = t.segment_samples().is_none().then(|| t.samples());
            for (p, (segment, _)) in curve.samples(uniform).enumerate() {
                write!(out, "{}{}", if p == 0 { "" } else { "," }, segment)?;
            }
            out.write_all(b"],\"u\":[")?;
            for (p, (_, u)) in curve.samples(uniform).enumerate() {
                write!(out, "{}{}", if p == 0 { "" } else { "," }, u)?;
            }
            out.write_all(b"]")?;
            match (curve.tangents, tangents) {
                (Some(mut spool), _) => {
                    out.write_all(b",\"tangents\":[")?;
                    spool.copy_to(out)?;
                    out.write_all(b"]")?;
                }
                (None, Some(tangents)) => {
                    out.write_all(b",\"tangents\":[")?;
                    write_vector_items(out, tangents, d, true)?;
                    out.write_all(b"]")?;
                }
                (None, None) => {}
            }
            out.write_all(b"}")?;
        }
        Ok(())
    }

    fn finish(self: Box<Self>) -> io::Result<()> {
        self.out.write_all(if self.curves == 0 { b"[]\n" } else { b"\n]\n" })
    }
}

/// `[a,b],[c,d],..` of `d`-component vectors, after a comma unless `first`. JSON has no
/// infinity: a value that is not finite (which in-range inputs never give; the pipeline refuses
/// it first) is an error, not a file that no parser reads.
fn write_vector_items(out: &mut dyn Write, values: &[f32], d: usize, first: bool) -> io::Result<()> {
    if values.iter().any(|v| !v.is_finite()) {
        return Err(bad_data(
            "internal error: a tessellated value is not finite, and JSON cannot hold it; please report this",
        ));
    }
    for (k, v) in values.chunks_exact(d).enumerate() {
        out.write_all(if first && k == 0 { b"[" } else { b",[" })?;
        for (j, x) in v.iter().enumerate() {
            write!(out, "{}{x}", if j == 0 { "" } else { "," })?;
        }
        out.write_all(b"]")?;
    }
    Ok(())
}
