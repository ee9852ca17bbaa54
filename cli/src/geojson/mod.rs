//! `tessellate` on GeoJSON (RFC 7946) and GeoJSON Text Sequences (RFC 8142): the same features
//! out, in order, with smoothed geometries ([`geometry`] says how geometries map to curves) and
//! every other member (`id`, `properties`, foreign members) as its input text.
//!
//! Precision: positions are f64, which f32 would lose (a longitude near 100 has an f32 step of
//! 7.6e-6 degrees): each line is tessellated relative to its first position, taken in f64
//! (the library's `CurveBatch::push_curve_f64` and `Tessellation::curve_points_f64`), so the
//! error follows the line's extent, not where it lies, and the output's u = 0 samples and end
//! points are the input's positions themselves.
//!
//! Features stream in chunks of about `--chunk-bytes` of output: a FeatureCollection of
//! millions of features runs in bounded memory (one feature is held whole).

mod chunks;
mod geometry;
mod read;

pub use chunks::reader;

use std::io::Write;

use cardinal_tess::gpu::JobSize;
use cardinal_tess::{CurveBatch, Dims, Ends, Tessellation, cpu};

use crate::backend::Runner;
use crate::formats::chunk::BytesRead;
use crate::formats::{Format, Source};
use crate::output_file::{self, Failed};
use crate::progress::Progress;
use crate::tessellate::Args;
use geometry::{Geometry, Line, member, write_object};
use read::{Item, Items, Object};

/// Why GeoJSON is not written from other input.
pub const ONLY_FROM_GEOJSON: &str =
    "GeoJSON output keeps the features of GeoJSON input: tessellate writes it from .geojson or .geojsons input";

/// Whether `format` is one of GeoJSON's.
pub fn is_geojson(format: Format) -> bool {
    matches!(format, Format::Geojson | Format::Geojsonseq)
}

/// Runs `tessellate` from GeoJSON `from` to GeoJSON `to`.
pub fn run(args: &Args, from: Format, to: Format, precision: Option<u32>, keep_degenerate: bool) -> Result<(), String> {
    let source = Source::new(args.input.as_deref());
    let read = BytesRead::default();
    let mut items = Items::spawn(source.open(&read)?, &source.name, from == Format::Geojsonseq);
    let file = source.path.as_ref().and_then(|p| std::fs::metadata(p).ok()).filter(|m| m.is_file());
    let size = file.map_or(JobSize::Unknown, |m| JobSize::InputBytes(m.len()));
    let runner = Runner::open(args.backend, args.quiet, size)?;
    let backend = runner.describe();
    let mut progress = Progress::new(args.quiet, source.len());
    let rs = to == Format::Geojsonseq
        && args.output.as_ref().and_then(|p| p.extension()).is_some_and(|e| e.eq_ignore_ascii_case("geojsons"));
    let mut counts = (0u64, 0u64, 0u64);
    output_file::stream_to(args.output.as_deref(), |out, _| {
        let mut job = Job {
            args,
            source: &source,
            runner,
            precision: precision.map(|n| 10f64.powi(n as i32)),
            keep_degenerate,
            pending: Vec::new(),
            batches: [CurveBatch::new(Dims::D2), CurveBatch::new(Dims::D3)],
            pending_values: 0,
            features: 0,
            curves: 0,
            points: 0,
            out: Out {
                out,
                sequence: to == Format::Geojsonseq,
                rs,
                opened: false,
                listing: false,
                listed: false,
                whole: false,
            },
            numbers: zmij::Buffer::new(),
        };
        while let Some(item) = items.next().map_err(Failed::Other)? {
            match item {
                Item::Member { name, value, before } => {
                    if !before {
                        job.flush()?;
                    }
                    job.out.member(&name, &value, before)?;
                }
                Item::Feature(object) => job.add(object, false)?,
                Item::Whole(object) => job.add(object, true)?,
            }
            progress.update(read.get(), job.points);
        }
        job.flush()?;
        job.out.finish()?;
        counts = (job.features, job.curves, job.points);
        Ok(())
    })?;
    progress.finish();
    if !args.quiet {
        let (features, curves, points) = counts;
        eprintln!(
            "cardinal-tess: {} ({}) -> {} on the {backend}",
            crate::count(features, "feature"),
            crate::count(curves, "curve"),
            crate::count(points, "point")
        );
    }
    Ok(())
}

/// A feature (or a lone geometry) read, waiting for its chunk's tessellation.
struct Pending {
    members: Object,
    /// The geometry (a Feature's `geometry` member, or the object itself).
    geometry: Geometry,
    /// Whether the object is the geometry (not a Feature).
    bare: bool,
    /// Per line: its batch (0 for 2D, 1 for 3D) and curve there, or `None` when it passes
    /// through.
    curves: Vec<Option<(usize, usize)>>,
}

struct Job<'a> {
    args: &'a Args,
    source: &'a Source,
    runner: Runner,
    /// 10^N for --precision N.
    precision: Option<f64>,
    keep_degenerate: bool,
    pending: Vec<Pending>,
    /// The chunk's curves, 2D and 3D, relative to each line's first position.
    batches: [CurveBatch; 2],
    /// A bound of the chunk's output coordinates (points times dims).
    pending_values: u64,
    features: u64,
    curves: u64,
    points: u64,
    out: Out<'a>,
    numbers: zmij::Buffer,
}

impl Job<'_> {
    /// Reads an object (a feature, a sequence's line, or the whole input) into the chunk.
    fn add(&mut self, members: Object, whole: bool) -> Result<(), Failed> {
        let index = self.features;
        self.features += 1;
        let named = |message: String| Failed::Other(feature_error(&self.source.name, index, &members, &message));
        let (geometry, bare) = geometry_of(&members, whole).map_err(named)?;
        self.out.whole |= whole;
        let mut curves = Vec::new();
        for (k, line) in geometry.lines().into_iter().enumerate() {
            curves.push(self.queue(line).map_err(|e| named(format!("line {k}: {e}")))?);
        }
        self.pending.push(Pending { members, geometry, bare, curves });
        if self.pending_values * 24 >= self.args.chunk_bytes {
            self.flush()?;
        }
        Ok(())
    }

    /// Adds `line`'s curve to the chunk: its batch and index there, or `None` for a degenerate
    /// line passed through.
    fn queue(&mut self, line: &Line) -> Result<Option<(usize, usize)>, String> {
        let (ends, coords) = curve_of(line, self.args.ends);
        if let Err(what) = check_distinct(line, ends == Ends::Closed) {
            return if self.keep_degenerate {
                Ok(None)
            } else {
                Err(format!("{what} (--keep-degenerate passes it through)"))
            };
        }
        let b = line.dims - 2;
        let options = &self.args.options;
        self.pending_values += if options.tolerance.is_some() || options.spacing.is_some() {
            // The counts follow the points: bound this line's.
            let mut one = CurveBatch::new(self.batches[b].dims());
            one.push_curve_f64(coords, ends).map_err(|e| e.to_string())?;
            cpu::segment_point_bounds(&one, options).map_err(|e| e.to_string())?.iter().sum::<u64>() + 1
        } else {
            let segments = ends.segments(coords.len() / line.dims) as u64;
            segments * u64::from(options.samples) + 1
        } * line.dims as u64;
        let c = self.batches[b].push_curve_f64(coords, ends).map_err(|e| e.to_string())?;
        Ok(Some((b, c)))
    }

    /// Tessellates the chunk's lines and writes its features.
    fn flush(&mut self) -> Result<(), Failed> {
        if self.pending.is_empty() {
            return Ok(());
        }
        let batches = std::mem::replace(&mut self.batches, [CurveBatch::new(Dims::D2), CurveBatch::new(Dims::D3)]);
        let mut results: [Option<Tessellation>; 2] = [None, None];
        for (b, batch) in batches.iter().enumerate() {
            if !batch.is_empty() {
                let t = self.runner.run(batch, &self.args.options).map_err(|e| Failed::Other(e.to_string()))?;
                self.points += t.len() as u64;
                results[b] = Some(t);
            }
        }
        let mut text = Vec::new();
        for p in std::mem::take(&mut self.pending) {
            let lines = p.geometry.lines();
            let mut smoothed = Vec::with_capacity(lines.len());
            for (line, curve) in lines.iter().zip(&p.curves) {
                smoothed.push(match curve {
                    Some((b, c)) => {
                        self.curves += 1;
                        let t = results[*b].as_ref().expect("tessellated above");
                        self.smoothed(line, t, *c)
                    }
                    None => line.coords.clone(),
                });
            }
            text.clear();
            let mut smoothed = smoothed.into_iter();
            let (precision, numbers) = (self.precision, &mut self.numbers);
            let mut number = |out: &mut Vec<u8>, v: f64| {
                let v = precision.map_or(v, |p| (v * p).round() / p);
                out.extend_from_slice(numbers.format_finite(v).as_bytes());
            };
            if p.bare {
                p.geometry.write(&mut text, &mut smoothed, &mut number)?;
            } else {
                write_object(&mut text, &p.members, |out, name| {
                    if name != "geometry" {
                        return Ok(false);
                    }
                    p.geometry.write(out, &mut smoothed, &mut number)?;
                    Ok(true)
                })?;
            }
            self.out.feature(&text)?;
        }
        self.pending_values = 0;
        Ok(())
    }

    /// Line `line`'s smoothed positions from curve `c` of `t` (f64, the input's own positions
    /// where the output keeps them), a closed one closed again.
    fn smoothed(&self, line: &Line, t: &Tessellation, c: usize) -> Vec<f64> {
        let (ends, coords) = curve_of(line, self.args.ends);
        let mut out = Vec::with_capacity(t.curve_offsets()[c + 1] - t.curve_offsets()[c] + line.dims);
        t.curve_points_f64(c, coords, ends, &mut out);
        if ends == Ends::Closed {
            out.extend_from_slice(&coords[..line.dims]);
        }
        out
    }
}

/// The geometry of an object (a Feature's `geometry`, or a geometry itself), and whether the
/// object is the geometry; `whole`: the object is the input's only one.
fn geometry_of(members: &Object, whole: bool) -> Result<(Geometry, bool), String> {
    let ty = member(members, "type").and_then(|t| serde_json::from_str::<String>(t.get()).ok());
    match ty.as_deref() {
        Some("Feature") => match member(members, "geometry") {
            Some(g) => Ok((Geometry::parse(g)?, false)),
            None => Err("a Feature has no `geometry`".to_string()),
        },
        Some("FeatureCollection") if !whole => Err("a FeatureCollection inside a sequence or collection".to_string()),
        Some("FeatureCollection") => Err("a FeatureCollection needs `features`".to_string()),
        Some(_) => Ok((Geometry::from_members(members.clone())?, true)),
        None => Err("an object without a `type`: expected a Feature or geometry".to_string()),
    }
}

/// "SOURCE: feature N (id ID): MESSAGE".
fn feature_error(source: &str, index: u64, members: &Object, message: &str) -> String {
    let id = member(members, "id").map_or(String::new(), |id| format!(" (id {})", crate::formats::quote(id.get())));
    format!("{source}: feature {index}{id}: {message}")
}

/// The end mode and positions of `line`'s curve: a ring (or a line with `ends` closed) is
/// closed, its closing repeat (its last position its first) dropped; else open with `ends`.
fn curve_of(line: &Line, ends: Ends) -> (Ends, &[f64]) {
    let (d, coords) = (line.dims, &line.coords[..]);
    if !(line.ring || ends == Ends::Closed) {
        return (ends, coords);
    }
    let repeated = coords.len() > d && coords[..d] == coords[coords.len() - d..];
    (Ends::Closed, if repeated { &coords[..coords.len() - d] } else { coords })
}

/// Refuses a line with fewer than 2 distinct positions (3 when closed).
fn check_distinct(line: &Line, closed: bool) -> Result<(), String> {
    if distinct_points(&line.coords, line.dims, if closed { 3 } else { 2 }) {
        return Ok(());
    }
    Err(if closed { "a ring needs 3 distinct positions" } else { "a line needs 2 distinct positions" }.to_string())
}

/// Whether `coords` (`dims` per position) hold at least `needed` distinct positions.
fn distinct_points(coords: &[f64], dims: usize, needed: usize) -> bool {
    let mut seen: Vec<&[f64]> = Vec::with_capacity(needed);
    for p in coords.chunks_exact(dims) {
        if !seen.contains(&p) {
            seen.push(p);
            if seen.len() >= needed {
                return true;
            }
        }
    }
    false
}

/// The output: a FeatureCollection (or the lone object the input was), or a sequence.
struct Out<'a> {
    out: &'a mut dyn Write,
    sequence: bool,
    /// A sequence's lines each after an RS (.geojsons).
    rs: bool,
    /// Whether the collection's `{` is written, its `features` array opened, and closed.
    opened: bool,
    listing: bool,
    listed: bool,
    /// Whether the input was one lone object (written as it is).
    whole: bool,
}

impl Out<'_> {
    /// A member of the input's collection; a sequence has none.
    fn member(&mut self, name: &str, value: &serde_json::value::RawValue, before: bool) -> std::io::Result<()> {
        if self.sequence {
            return Ok(());
        }
        if !before {
            self.close_features()?;
        }
        self.out.write_all(if self.opened { b"," } else { b"{" })?;
        self.opened = true;
        serde_json::to_writer(&mut *self.out, name)?;
        self.out.write_all(b":")?;
        self.out.write_all(value.get().as_bytes())
    }

    fn feature(&mut self, text: &[u8]) -> std::io::Result<()> {
        if self.sequence {
            if self.rs {
                self.out.write_all(b"\x1e")?;
            }
            self.out.write_all(text)?;
            return self.out.write_all(b"\n");
        }
        if self.whole {
            return self.out.write_all(text);
        }
        if !self.opened {
            self.out.write_all(br#"{"type":"FeatureCollection""#)?;
            self.opened = true;
        }
        self.out.write_all(if self.listing { b"," } else { br#","features":["# })?;
        self.listing = true;
        self.out.write_all(text)
    }

    fn close_features(&mut self) -> std::io::Result<()> {
        if self.listed {
            return Ok(());
        }
        if !self.opened {
            self.out.write_all(br#"{"type":"FeatureCollection""#)?;
            self.opened = true;
        }
        self.out.write_all(if self.listing { b"]" } else { br#","features":[]"# })?;
        self.listed = true;
        Ok(())
    }

    fn finish(&mut self) -> std::io::Result<()> {
        if self.sequence || self.whole {
            return if self.whole && !self.sequence { self.out.write_all(b"\n") } else { Ok(()) };
        }
        self.close_features()?;
        self.out.write_all(b"}\n")
    }
}
