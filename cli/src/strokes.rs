//! What `render` and `mesh --width` share about strokes: the --join, --cap and --miter-limit
//! flags, and stroking streamed chunks curve piece by curve piece, with a curve cut across
//! chunks joined at the cuts (its pieces' end directions carried on).

use cardinal_tess::bezier::Beziers;
use cardinal_tess::stroke::{LineCap, LineJoin, RunEnd, RunStart, StrokeMesh, StrokeOptions, Stroker};
use cardinal_tess::{Dims, Ends};

use crate::formats::InputChunk;
use crate::formats::Source;

/// The stroke's joins, caps and miter limit.
#[derive(clap::Args, Clone, Copy, Debug)]
pub struct StrokeStyle {
    /// How a stroke's pieces meet where the tangent jumps: miter, bevel or round.
    #[arg(long, default_value = "round")]
    pub join: LineJoin,
    /// A stroke's ends on open curves: butt, square or round.
    #[arg(long, default_value = "round")]
    pub cap: LineCap,
    /// A stroke's longest miter as a ratio to its width (at least 1).
    #[arg(long, default_value_t = 4.0, value_parser = parse_miter_limit)]
    pub miter_limit: f32,
}

impl StrokeStyle {
    /// Stroke options of this style, `width` wide, within `tolerance`.
    pub fn options(&self, width: f32, tolerance: f32) -> StrokeOptions {
        StrokeOptions::DEFAULT
            .with_width(width)
            .with_join(self.join)
            .with_caps(self.cap)
            .with_miter_limit(self.miter_limit)
            .with_tolerance(tolerance)
    }
}

/// A miter limit: finite, at least 1.
pub fn parse_miter_limit(text: &str) -> Result<f32, String> {
    let v = crate::numbers::parse_f32(text)?;
    StrokeOptions::DEFAULT.with_miter_limit(v).validate().map_err(|e| e.to_string())?;
    Ok(v)
}

/// Refuses chunks of other than 2D points: `what` says which command and why.
pub fn check_2d(dims: Dims, source: &Source, what: &str) -> Result<(), String> {
    if dims != Dims::D2 {
        return Err(format!("{}: {what}, but the input has {}-component points", source.name, dims.count()));
    }
    Ok(())
}

/// Strokes streamed chunks' curves run by run: a curve whole in a chunk is one run with its caps
/// (or closed on itself); a cut curve's pieces go on from each other's end directions.
pub struct StrokeRuns {
    stroker: Stroker,
    segments: Vec<[[f32; 2]; 4]>,
    /// The cut curve going on: its last piece's end direction and its first piece's start.
    carried: Option<[f32; 2]>,
    first_dir: Option<[f32; 2]>,
}

impl StrokeRuns {
    pub fn new(stroke: &StrokeOptions) -> Result<Self, String> {
        let stroker = Stroker::new(stroke).map_err(|e| e.to_string())?;
        Ok(StrokeRuns { stroker, segments: Vec::new(), carried: None, first_dir: None })
    }

    /// Appends curve `c` of `chunk` (its Béziers `beziers`, 2D) to `mesh`, its vertices numbered
    /// curve `curve` and their segments counted from the curve's first; returns whether the
    /// curve ends in this chunk.
    pub fn add(&mut self, mesh: &mut StrokeMesh, chunk: &InputChunk, beziers: &Beziers, c: usize, curve: u32) -> bool {
        let offsets = beziers.curve_segments();
        self.segments.clear();
        for s in offsets[c]..offsets[c + 1] {
            let b = beziers.segment(s).expect("in range");
            self.segments.push(std::array::from_fn(|i| [b[i][0], b[i][1]]));
        }
        let (starts, ends_here, closed) = (chunk.starts(c), chunk.ends_here(c), chunk.ends == Ends::Closed);
        let carried = self.carried;
        let (start, end) = match (starts, ends_here, closed) {
            (true, true, true) => (RunStart::Closed, RunEnd::Closed),
            (true, true, false) => (RunStart::Cap, RunEnd::Cap),
            (true, false, true) => (RunStart::After(None), RunEnd::Open),
            (true, false, false) => (RunStart::Cap, RunEnd::Open),
            (false, false, _) => (RunStart::After(carried), RunEnd::Open),
            (false, true, true) => (RunStart::After(carried), RunEnd::Join(self.first_dir)),
            (false, true, false) => (RunStart::After(carried), RunEnd::Cap),
        };
        let first_segment = chunk.segment_base(c) as u32;
        let dirs = self.stroker.add_run(mesh, &self.segments, first_segment, curve, start, end);
        if starts {
            self.first_dir = dirs.first;
        }
        self.carried = dirs.last.or(carried);
        ends_here
    }
}
