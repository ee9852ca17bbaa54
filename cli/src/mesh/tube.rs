//! `mesh`'s tubes, swept as the curves arrive: each curve piece's samples go through the
//! library's [`CurveSweep`] in slices of about a part's size, so one curve of any length is
//! swept in bounded memory (a part is written inside a curve once it holds twice its size;
//! shorter curves stay whole in their part). A closed curve cut into pieces needs its seam
//! (the whole curve's twist) before its first ring: its pieces' control points wait in a
//! scratch file until it ends, and are read again to sweep it (and, when its first tangent is
//! zero, once more to finish measuring).

use std::fs::File;
use std::io::{self, BufReader, Read, Seek, Write};

use cardinal_tess::tube::{CurveSweep, Sample, SeamMeasure, Sweeper};
use cardinal_tess::{CurveBatch, Dims, Ends, Error, TessellateOptions, Tessellation, cpu};

use super::Parts;
use crate::formats::{InputChunk, Source};
use crate::output_file::{Failed, TempFile};

pub struct Tubes<'s> {
    sweeper: &'s Sweeper,
    line: TessellateOptions,
    /// One curve piece's samples.
    samples: Vec<Sample>,
    /// The open curve being swept, while it goes on in the next chunk.
    open: Option<CurveSweep<'s>>,
    /// The closed curve being read, while it goes on in the next chunk.
    closed: Option<ClosedPieces>,
}

/// A closed curve's pieces so far, and its seam measured from their samples.
struct ClosedPieces {
    dims: Dims,
    measure: SeamMeasure,
    /// Per piece: its segments before it (u64), its window's coordinate count (u64), and the
    /// window (f32s).
    spool: TempFile,
}

impl<'s> Tubes<'s> {
    /// Tubes by `sweeper` around centre lines tessellated with `line`.
    pub fn new(sweeper: &'s Sweeper, line: TessellateOptions) -> Self {
        Tubes { sweeper, line, samples: Vec::new(), open: None, closed: None }
    }

    /// Vertices per ring (before the seam's repeat).
    pub fn radial_count(&self) -> u32 {
        self.sweeper.radial_count()
    }

    /// Sweeps the curve pieces of `chunk` into `parts`.
    pub fn sweep_chunk(&mut self, chunk: &InputChunk, source: &Source, parts: &mut Parts) -> Result<(), Failed> {
        let dims = chunk.batch.dims();
        if dims == Dims::D4 {
            return Err(Failed::Other(format!("{}: {}", source.name, Error::TubeNeeds3d(4))));
        }
        let mut t = self.centre_line(&chunk.batch)?;
        chunk.trim(&mut t);
        for c in 0..chunk.batch.len() {
            let curve = parts.curves() as usize;
            let id = chunk.ids.get(c).copied().unwrap_or(curve as i64);
            let failed = |e| curve_error(source, id, e);
            gather(&t, c, chunk.segment_base(c), &mut self.samples);
            let (starts, ends) = (chunk.starts(c), chunk.ends_here(c));
            if chunk.ends != Ends::Closed {
                let mut sweep = match self.open.take() {
                    Some(sweep) if !starts => sweep,
                    _ => self.sweeper.start_curve(curve, None),
                };
                sweep_slices(self.sweeper, &mut sweep, &self.samples, parts).map_err(failed)?;
                if !ends {
                    self.open = Some(sweep);
                    continue;
                }
                finish(self.sweeper, sweep, false, parts).map_err(failed)?;
            } else if starts && ends {
                let seam = SeamMeasure::of(&self.samples, curve).map_err(|e| failed(e.into()))?;
                let mut sweep = self.sweeper.start_curve(curve, Some(seam));
                sweep_slices(self.sweeper, &mut sweep, &self.samples, parts).map_err(failed)?;
                finish(self.sweeper, sweep, true, parts).map_err(failed)?;
            } else {
                if starts || self.closed.is_none() {
                    let spool = TempFile::new(&std::env::temp_dir())?;
                    self.closed = Some(ClosedPieces { dims, measure: SeamMeasure::new(), spool });
                }
                let pieces = self.closed.as_mut().expect("made above");
                pieces.keep(&chunk.batch, c, chunk.segment_base(c))?;
                pieces.measure.push(&self.samples);
                if !ends {
                    continue;
                }
                let pieces = self.closed.take().expect("kept above");
                self.sweep_closed(pieces, curve, parts).map_err(failed)?;
            }
            parts.piece_done(true)?;
        }
        Ok(())
    }

    /// Sweeps a closed curve from its pieces, read again from the spool.
    fn sweep_closed(&mut self, mut pieces: ClosedPieces, curve: usize, parts: &mut Parts) -> Result<(), SweepError> {
        let dims = pieces.dims;
        let mut file = pieces.spool.into_file()?;
        while pieces.measure.end_pass() {
            self.replay(&mut file, dims, |samples| {
                pieces.measure.push(samples);
                Ok(())
            })?;
        }
        let seam = pieces.measure.into_seam(curve)?;
        let mut sweep = self.sweeper.start_curve(curve, Some(seam));
        let sweeper = self.sweeper;
        self.replay(&mut file, dims, |samples| sweep_slices(sweeper, &mut sweep, samples, parts))?;
        finish(sweeper, sweep, true, parts)
    }

    /// Tessellates every piece in the spool again, in order, handing each one's samples to `f`.
    fn replay(
        &mut self,
        file: &mut File,
        dims: Dims,
        mut f: impl FnMut(&[Sample]) -> Result<(), SweepError>,
    ) -> Result<(), SweepError> {
        file.seek(io::SeekFrom::Start(0))?;
        let mut read = BufReader::with_capacity(1 << 16, &*file);
        let mut window = Vec::new();
        let mut header = [0u64; 2];
        loop {
            match read.read_exact(bytemuck::cast_slice_mut(&mut header)) {
                Err(e) if e.kind() == io::ErrorKind::UnexpectedEof => return Ok(()),
                r => r?,
            }
            let [before, len] = header;
            window.resize(len as usize, 0.0f32);
            read.read_exact(bytemuck::cast_slice_mut(&mut window))?;
            let mut batch = CurveBatch::new(dims);
            batch.push_window_piece(&window)?;
            let mut t = self.centre_line(&batch)?;
            // Every piece's end point is the next one's first; the last one's is P0 again.
            t.drop_last_point();
            gather(&t, 0, before, &mut self.samples);
            f(&self.samples)?;
        }
    }

    fn centre_line(&self, batch: &CurveBatch) -> Result<Tessellation, Failed> {
        cpu::tessellate_parallel(batch, &self.line).map_err(|e| Failed::Other(e.to_string()))
    }
}

impl ClosedPieces {
    /// Keeps curve `c` of `batch`, a piece with `before` segments of its curve before it.
    fn keep(&mut self, batch: &CurveBatch, c: usize, before: u64) -> io::Result<()> {
        let window = batch.curve(c).expect("the chunk holds curve c");
        let out = self.spool.writer();
        out.write_all(bytemuck::cast_slice(&[before, window.len() as u64]))?;
        out.write_all(bytemuck::cast_slice(window))
    }
}

/// Sweeps `samples` into the part in slices of about a part's size, each checked against the
/// file's limit before it is made; a part is written inside the curve once it holds twice its
/// size.
fn sweep_slices(
    sweeper: &Sweeper,
    sweep: &mut CurveSweep,
    samples: &[Sample],
    parts: &mut Parts,
) -> Result<(), SweepError> {
    let ring = sweeper.radial_count() as usize + 1;
    for slice in samples.chunks((parts.part_vertices() / ring).max(1)) {
        parts.make_room((slice.len() * ring) as u64, (slice.len() * 6 * (ring - 1)) as u64)?;
        sweep.push(&mut parts.mesh, slice)?;
        parts.inside_curve()?;
    }
    Ok(())
}

/// Ends a curve's tube: its last ring again (if its part was written), seam or caps.
fn finish(sweeper: &Sweeper, sweep: CurveSweep, closed: bool, parts: &mut Parts) -> Result<(), SweepError> {
    let (vertices, indices) = sweeper.counts(2, closed);
    parts.make_room(vertices as u64, indices as u64)?;
    Ok(sweep.finish(&mut parts.mesh)?)
}

/// The samples of curve `c` of `t` (with `before` segments of its curve before it) into `out`.
fn gather(t: &Tessellation, c: usize, before: u64, out: &mut Vec<Sample>) {
    out.clear();
    let d = t.dims().count();
    let lift = |v: &[f32]| [f64::from(v[0]), f64::from(v[1]), if d == 3 { f64::from(v[2]) } else { 0.0 }];
    let tangents = t.tangents().expect("tangents were asked for");
    let first = t.curve_offsets()[c];
    for (k, (segment, u, p)) in t.curve_points(c).enumerate() {
        let i = first + k;
        let param = before as f64 + segment as f64 + f64::from(u);
        out.push(Sample { position: lift(p), tangent: lift(&tangents[i * d..(i + 1) * d]), param });
    }
}

/// Why a curve's tube failed: the library's reason, or the file's.
enum SweepError {
    Sweep(Error),
    File(Failed),
}

impl From<Error> for SweepError {
    fn from(e: Error) -> Self {
        SweepError::Sweep(e)
    }
}
impl From<Failed> for SweepError {
    fn from(e: Failed) -> Self {
        SweepError::File(e)
    }
}
impl From<io::Error> for SweepError {
    fn from(e: io::Error) -> Self {
        SweepError::File(e.into())
    }
}

/// The message of a curve's failed tube, naming the input and the curve.
fn curve_error(source: &Source, id: i64, e: SweepError) -> Failed {
    match e {
        SweepError::File(f) => f,
        SweepError::Sweep(Error::DegenerateTubeCurve { .. }) => Failed::Other(format!(
            "{}: curve {id} has no direction (all its points are equal): a tube needs a curve that moves",
            source.name
        )),
        SweepError::Sweep(e) => Failed::Other(format!("{}: curve {id}: {e}", source.name)),
    }
}
