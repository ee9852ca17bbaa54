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
    /// Where strokes can show (render's image, in its pixels): segments whose control points lie
    /// farther outside than `margin` are not stroked.
    clip: Option<Clip>,
}

/// A rectangle x0, y0, x1, y1 and how far outside it a segment's stroke can still reach.
#[derive(Clone, Copy, Debug)]
struct Clip {
    rect: [f32; 4],
    margin: f32,
}

impl Clip {
    /// Whether a segment's stroke can meet the rectangle: its control points' box (which holds
    /// the curve), widened by the margin, overlaps it.
    fn meets(&self, segment: &[[f32; 2]; 4]) -> bool {
        let [x0, y0, x1, y1] = self.rect;
        let m = self.margin;
        let xs = segment.map(|p| p[0]);
        let ys = segment.map(|p| p[1]);
        let span = |v: [f32; 4]| {
            (v.into_iter().fold(f32::INFINITY, f32::min), v.into_iter().fold(f32::NEG_INFINITY, f32::max))
        };
        let ((ax, bx), (ay, by)) = (span(xs), span(ys));
        bx >= x0 - m && ax <= x1 + m && by >= y0 - m && ay <= y1 + m
    }
}

impl StrokeRuns {
    pub fn new(stroke: &StrokeOptions) -> Result<Self, String> {
        let stroker = Stroker::new(stroke).map_err(|e| e.to_string())?;
        Ok(StrokeRuns { stroker, segments: Vec::new(), carried: None, first_dir: None, clip: None })
    }

    /// These runs stroking only the segments that can show in `rect` (x0, y0, x1, y1) for
    /// `stroke`: a segment wholly outside it, by more than its stroke's joins and caps reach, is
    /// skipped, so a view far smaller than the data strokes what it shows, not the whole curves
    /// at its scale.
    pub fn clipped_to(mut self, rect: [f32; 4], stroke: &StrokeOptions) -> Self {
        // A miter reaches miter_limit widths from its corner, a square cap's corner 0.71.
        let margin = stroke.width * stroke.miter_limit.max(1.5) + stroke.tolerance + 2.0;
        self.clip = Some(Clip { rect, margin });
        self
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
        if let Some(clip) = self.clip.filter(|clip| !self.segments.iter().all(|s| clip.meets(s))) {
            self.add_clipped(mesh, clip, first_segment, curve, (start, end), starts);
            return ends_here;
        }
        let dirs = self.stroker.add_run(mesh, &self.segments, first_segment, curve, start, end);
        if starts {
            self.first_dir = dirs.first;
        }
        self.carried = dirs.last.or(carried);
        ends_here
    }

    /// Strokes the runs of `self.segments` that can show through `clip`, each on its own: the
    /// curve's caps and closing join where its ends show, nothing at the cuts (they lie outside,
    /// beyond what a join or cap reaches).
    fn add_clipped(
        &mut self,
        mesh: &mut StrokeMesh,
        clip: Clip,
        first_segment: u32,
        curve: u32,
        (start, end): (RunStart, RunEnd),
        starts: bool,
    ) {
        let n = self.segments.len();
        let (mut first_dir, mut last_dir) = (None, None);
        let mut i = 0;
        while i < n {
            if !clip.meets(&self.segments[i]) {
                i += 1;
                continue;
            }
            let mut j = i + 1;
            while j < n && clip.meets(&self.segments[j]) {
                j += 1;
            }
            let run_start = match start {
                _ if i > 0 => RunStart::After(None),
                // A closed curve cut open: its closing join is made by its last run.
                RunStart::Closed => RunStart::After(None),
                other => other,
            };
            let run_end = match end {
                _ if j < n => RunEnd::Open,
                RunEnd::Closed => RunEnd::Join(first_dir),
                RunEnd::Join(to) => RunEnd::Join(to),
                other => other,
            };
            let run = &self.segments[i..j];
            let dirs = self.stroker.add_run(mesh, run, first_segment + i as u32, curve, run_start, run_end);
            if i == 0 {
                first_dir = dirs.first;
            }
            last_dir = if j == n { dirs.last } else { None };
            i = j;
        }
        if starts {
            self.first_dir = if clip.meets(&self.segments[0]) { first_dir } else { None };
        }
        self.carried = last_dir;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cardinal_tess::{CurveBatch, TessellateOptions, bezier::to_bezier};

    /// The stroke of `batch`'s curves through runs clipped to `rect` (or not).
    fn stroke(batch: &CurveBatch, ends: Ends, rect: Option<[f32; 4]>) -> StrokeMesh {
        let options = StrokeOptions::DEFAULT.with_width(2.0).with_tolerance(0.1);
        let mut runs = StrokeRuns::new(&options).unwrap();
        if let Some(rect) = rect {
            runs = runs.clipped_to(rect, &options);
        }
        let chunk = InputChunk::whole(batch.clone(), ends);
        let beziers = to_bezier(batch, &TessellateOptions::DEFAULT).unwrap();
        let mut mesh = StrokeMesh::new();
        for c in 0..batch.len() {
            assert!(runs.add(&mut mesh, &chunk, &beziers, c, c as u32));
        }
        mesh
    }

    #[test]
    fn clipped_runs_stroke_what_the_rectangle_can_show() {
        let rect = [0.0, 0.0, 100.0, 100.0];
        for ends in [Ends::Clamp, Ends::Closed] {
            // Wholly inside: the same mesh as unclipped.
            let inside =
                CurveBatch::from_curves([[[10.0f32, 10.0], [50.0, 80.0], [90.0, 20.0], [60.0, 60.0]]], ends).unwrap();
            let (clipped, whole) = (stroke(&inside, ends, Some(rect)), stroke(&inside, ends, None));
            assert_eq!(clipped.indices, whole.indices, "{ends}");
            assert_eq!(clipped.vertices, whole.vertices, "{ends}");
            // Wholly outside, past any join or cap: nothing.
            let outside = CurveBatch::from_curves([[[1e6f32, 0.0], [2e6, 5e5], [3e6, 0.0], [4e6, 5e5]]], ends).unwrap();
            assert!(stroke(&outside, ends, Some(rect)).vertices.is_empty(), "{ends}");
            // Crossing: a huge open curve through the rectangle strokes its segments that meet it
            // only (a closed one's closing segment crosses it too).
            if ends == Ends::Closed {
                continue;
            }
            let points: Vec<[f32; 2]> =
                (0..40).map(|i| [(i as f32 - 20.0) * 1e5 + 50.0, 50.0 + (i % 2) as f32]).collect();
            let crossing = CurveBatch::from_curves([&points], ends).unwrap();
            let (clipped, whole) = (stroke(&crossing, ends, Some(rect)), stroke(&crossing, ends, None));
            assert!(!clipped.vertices.is_empty() && clipped.vertices.len() * 4 < whole.vertices.len(), "{ends}");
            let segments: std::collections::BTreeSet<u32> = clipped.vertices.iter().map(|v| v.segment).collect();
            assert!(segments.iter().all(|&s| (18..=20).contains(&s)), "{ends}: segments {segments:?}");
        }
    }
}
