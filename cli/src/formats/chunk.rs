//! Chunks of curves: how big they grow, how they are built (long curves cut into pieces at
//! segment boundaries), and how far the input is read.

use std::collections::VecDeque;
use std::fs::File;
use std::io::{self, Read, Seek, Write};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};

use cardinal_tess::{CurveBatch, Dims, Ends, Error, Tessellation};

use crate::output_file::TempFile;

/// Curves read from the input, in input order, with each curve's id.
///
/// A curve too long for one chunk is cut at segment boundaries into pieces, each a `phantom`
/// curve of the window points its segments read (the phantom or wrapped points spelled out), so
/// every backend evaluates exactly the segments of the whole curve. A piece that goes on in the
/// next chunk is the last curve of its chunk; the rest of a cut curve is the first curve of its
/// chunk.
pub struct InputChunk {
    pub batch: CurveBatch,
    /// The input's own id of each curve (CSV's `curve` column, JSON's `curve` key, else its index).
    pub ids: Vec<i64>,
    /// The run's end mode: what the curves are, whatever their pieces are in `batch`.
    pub ends: Ends,
    /// When the first curve goes on from the previous chunk: the number of its segments before.
    pub continues: Option<u64>,
    /// Whether the last curve goes on in the next chunk.
    pub continued: bool,
    /// Whether the tessellation's last point is not output: a cut piece's end point is the next
    /// piece's first, and the end point of a closed curve's last piece repeats its first point.
    pub drop_last_point: bool,
}

impl InputChunk {
    /// A chunk of the whole curves of `batch`, whose end mode is `ends`.
    #[cfg(test)]
    pub fn whole(batch: CurveBatch, ends: Ends) -> Self {
        InputChunk { batch, ids: Vec::new(), ends, continues: None, continued: false, drop_last_point: false }
    }

    pub fn empty(dims: Dims, ends: Ends) -> Self {
        InputChunk {
            batch: CurveBatch::new(dims),
            ids: Vec::new(),
            ends,
            continues: None,
            continued: false,
            drop_last_point: false,
        }
    }

    /// Trims the tessellation of this chunk's batch to the points it outputs.
    pub fn trim(&self, t: &mut Tessellation) {
        if self.drop_last_point {
            t.drop_last_point();
        }
    }

    /// The number of segments of curve `c` before this chunk (0 unless it is a continued piece).
    pub fn segment_base(&self, c: usize) -> u64 {
        if c == 0 { self.continues.unwrap_or(0) } else { 0 }
    }

    /// Whether curve `c` starts in this chunk.
    pub fn starts(&self, c: usize) -> bool {
        c > 0 || self.continues.is_none()
    }

    /// Whether curve `c` ends in this chunk.
    pub fn ends_here(&self, c: usize) -> bool {
        !(self.continued && c + 1 == self.ids.len())
    }
}

/// How much one chunk may hold: a reader closes a chunk once its estimated memory (its output
/// plus what its curves and points cost on the way) reaches `output_bytes`.
#[derive(Clone, Copy, Debug)]
pub struct ChunkBudget {
    pub output_bytes: u64,
    pub samples: u32,
    pub tangents: bool,
}

impl ChunkBudget {
    /// About 16 MiB per chunk: big enough to keep a GPU busy, small enough that the few chunks in
    /// flight stay far below the 512 MiB the tool aims for. (Measured on lavapipe for a 2.3 GB
    /// job: 16 MiB chunks peaked at 231 MB and ran as fast as 32 MiB chunks at 363 MB.)
    pub const DEFAULT_OUTPUT_BYTES: u64 = 16 << 20;

    /// No limit: the whole input is one chunk, and no curve is cut.
    #[cfg(test)]
    pub const UNLIMITED: ChunkBudget = ChunkBudget { output_bytes: u64::MAX, samples: 1, tangents: false };

    /// Bytes a curve costs beside its points and output, in the batch, the layout and the
    /// tessellation (offsets, ids, per-segment records; about 100 for a one-segment curve): ten
    /// million tiny curves must not make chunks of a million curves.
    const PER_CURVE: u64 = 128;
    /// Bytes an input point costs: its coordinates, its window copy and its segment's record.
    const PER_POINT: u64 = 48;

    /// Bytes of output (positions and tangents) that `points` control points produce at most.
    fn output_of(&self, points: u64, dims: Dims) -> u64 {
        points.saturating_add(1).saturating_mul(self.samples as u64).saturating_mul(self.out_point(dims))
    }

    fn out_point(&self, dims: Dims) -> u64 {
        dims.count() as u64 * 4 * if self.tangents { 2 } else { 1 }
    }

    /// The estimated memory of a chunk of `curves` curves and `points` points.
    fn cost(&self, curves: usize, points: usize, dims: Dims) -> u64 {
        let (curves, points) = (curves as u64, points as u64);
        self.output_of(points, dims)
            .saturating_add(curves.saturating_mul(Self::PER_CURVE))
            .saturating_add(points.saturating_mul(Self::PER_POINT))
    }

    /// Window points in a piece of a cut curve: as many as make about one chunk.
    fn piece_points(&self, dims: Dims) -> u64 {
        let per_point = (self.samples as u64).saturating_mul(self.out_point(dims)).saturating_add(Self::PER_POINT);
        (self.output_bytes / per_point).max(64)
    }
}

/// Why a curve could not be added: the library refused it, or the scratch file that holds a long
/// closed curve failed.
#[derive(Debug)]
pub enum PushError {
    Curve(Error),
    Scratch(io::Error),
}

impl std::fmt::Display for PushError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PushError::Curve(e) => e.fmt(f),
            PushError::Scratch(e) => write!(f, "cannot keep a long closed curve in a scratch file: {e}"),
        }
    }
}

impl From<Error> for PushError {
    fn from(e: Error) -> Self {
        PushError::Curve(e)
    }
}

impl From<io::Error> for PushError {
    fn from(e: io::Error) -> Self {
        PushError::Scratch(e)
    }
}

/// Builds chunks, curve by curve and point by point: [`ChunkBuilder::begin`], then
/// [`ChunkBuilder::extend`] with the points, then [`ChunkBuilder::end`]; finished chunks come out
/// of [`ChunkBuilder::take_ready`]. A curve of any length streams: it is cut into pieces as its
/// points arrive (a closed curve, whose first segment needs its last point, waits in a scratch
/// file until its end).
pub struct ChunkBuilder {
    budget: ChunkBudget,
    dims: Dims,
    ends: Ends,
    chunk: InputChunk,
    ready: VecDeque<InputChunk>,
    curve: Option<OpenCurve>,
    replay: Option<Replay>,
    /// Whether a chunk has been handed out: the first one always is, even empty, so that writers
    /// learn the dimension of an input without curves.
    handed_out: bool,
    finished: bool,
}

/// The curve being read.
struct OpenCurve {
    id: i64,
    /// Its points so far (the raw points), or, once it has been cut, its window points from the
    /// first segment not handed out yet.
    coords: Vec<f32>,
    /// Segments handed out in pieces; `None` while the curve is whole.
    cut_at: Option<u64>,
    /// A closed curve past one piece: its first two points, and the points after them.
    spool: Option<Spool>,
    points: u64,
}

/// The points of a long closed curve, in an unlinked scratch file the system reclaims whatever
/// happens to the process.
struct Spool {
    first_two: Vec<f32>,
    file: TempFile,
}

/// A long closed curve handed out piece by piece from its spool, once its last point is known.
struct Replay {
    id: i64,
    file: io::BufReader<File>,
    /// Raw points still in the file.
    left: u64,
    /// Window points of the next piece so far.
    window: Vec<f32>,
    /// P0 and P1, the wrapped points after the last.
    tail: Vec<f32>,
    segments_before: u64,
}

impl ChunkBuilder {
    pub fn new(dims: Dims, ends: Ends, budget: ChunkBudget) -> Self {
        ChunkBuilder {
            budget,
            dims,
            ends,
            chunk: InputChunk::empty(dims, ends),
            ready: VecDeque::new(),
            curve: None,
            replay: None,
            handed_out: false,
            finished: false,
        }
    }

    pub fn dims(&self) -> Dims {
        self.dims
    }

    /// Starts a curve (ending one still open is the caller's job).
    pub fn begin(&mut self, id: i64) {
        debug_assert!(self.curve.is_none(), "a curve is still open");
        self.curve = Some(OpenCurve { id, coords: Vec::new(), cut_at: None, spool: None, points: 0 });
    }

    /// The open curve's id may change until a piece of it has been handed out (JSON may name a
    /// curve after its points); false once it is too late.
    pub fn set_id(&mut self, id: i64) -> bool {
        match &mut self.curve {
            Some(curve) if curve.cut_at.is_none() && curve.spool.is_none() => {
                curve.id = id;
                true
            }
            Some(curve) => curve.id == id,
            None => false,
        }
    }

    /// Points read so far of the open curve.
    pub fn open_points(&self) -> u64 {
        self.curve.as_ref().map_or(0, |c| c.points)
    }

    /// Appends points (`dims` components each, checked finite by the reader) to the open curve,
    /// cutting a piece off whenever it holds more than one.
    pub fn extend(&mut self, mut coords: &[f32]) -> Result<(), PushError> {
        let d = self.dims.count();
        let limit = (self.budget.piece_points(self.dims) as usize + 3) * d;
        self.curve.as_mut().expect("begin opens a curve").points += (coords.len() / d) as u64;
        while !coords.is_empty() {
            let curve = self.curve.as_mut().expect("open");
            if let Some(spool) = &mut curve.spool {
                spool.file.writer().write_all(bytemuck::cast_slice(coords))?;
                return Ok(());
            }
            let room = limit.saturating_sub(curve.coords.len()).max(d).min(coords.len());
            curve.coords.extend_from_slice(&coords[..room]);
            coords = &coords[room..];
            if curve.coords.len() >= limit {
                if self.ends == Ends::Closed { self.start_spool()? } else { self.cut_piece()? }
            }
        }
        Ok(())
    }

    /// Hands out the open (not closed) curve's segments whose windows are known but the last,
    /// keeping its four window points to start the next piece, so that the curve's last piece
    /// always has a segment (and its end point).
    fn cut_piece(&mut self) -> Result<(), PushError> {
        let d = self.dims.count();
        let ends = self.ends;
        let curve = self.curve.as_mut().expect("open");
        if curve.cut_at.is_none() {
            // The first cut turns the raw points into window points: the phantom point before P0.
            let prefix: Vec<f32> = match ends {
                Ends::Reflect => (0..d).map(|c| 2.0 * curve.coords[c] - curve.coords[d + c]).collect(),
                Ends::Clamp => curve.coords[..d].to_vec(),
                Ends::Phantom | Ends::Closed => Vec::new(),
            };
            curve.coords.splice(0..0, prefix);
            curve.cut_at = Some(0);
        }
        let before = curve.cut_at.expect("set above");
        let window_points = curve.coords.len() / d;
        let segments = window_points - 4;
        let piece = curve.coords[..(segments + 3) * d].to_vec();
        curve.coords.drain(..segments * d);
        curve.cut_at = Some(before + segments as u64);
        let id = curve.id;
        self.add_piece(&piece, id, before, true)
    }

    /// Adds a piece (window points of whole segments) and closes its chunk when it goes on.
    fn add_piece(&mut self, window: &[f32], id: i64, before: u64, goes_on: bool) -> Result<(), PushError> {
        if before > 0 {
            // The rest of a cut curve starts a chunk of its own.
            self.close_chunk();
            self.chunk.continues = Some(before);
        }
        self.chunk.batch.push_window_piece(window)?;
        self.chunk.ids.push(id);
        if goes_on {
            self.chunk.continued = true;
            self.chunk.drop_last_point = true;
            self.close_chunk();
        }
        Ok(())
    }

    /// Moves a closed curve's points to a scratch file: its first segment needs its last point.
    fn start_spool(&mut self) -> Result<(), PushError> {
        let d = self.dims.count();
        let curve = self.curve.as_mut().expect("open");
        let mut file = TempFile::new(&std::env::temp_dir())?;
        file.writer().write_all(bytemuck::cast_slice(&curve.coords[2 * d..]))?;
        let first_two = curve.coords[..2 * d].to_vec();
        curve.coords = Vec::new();
        curve.spool = Some(Spool { first_two, file });
        Ok(())
    }

    /// Ends the open curve: adds it whole, or its last piece.
    pub fn end(&mut self) -> Result<(), PushError> {
        let d = self.dims.count();
        let curve = self.curve.take().expect("begin opens a curve");
        if let Some(spool) = curve.spool {
            return self.replay_spool(curve.id, curve.points, spool);
        }
        match curve.cut_at {
            None => {
                self.chunk.batch.push_curve_flat(&curve.coords, self.ends)?;
                self.chunk.ids.push(curve.id);
            }
            Some(before) => {
                let mut window = curve.coords;
                let n = window.len() / d;
                // The phantom point after the last.
                let last: Vec<f32> = match self.ends {
                    Ends::Reflect => (0..d).map(|c| 2.0 * window[(n - 1) * d + c] - window[(n - 2) * d + c]).collect(),
                    Ends::Clamp => window[(n - 1) * d..].to_vec(),
                    Ends::Phantom | Ends::Closed => Vec::new(),
                };
                window.extend_from_slice(&last);
                self.add_piece(&window, curve.id, before, false)?;
            }
        }
        if self.budget.cost(self.chunk.ids.len(), self.chunk.batch.point_count(), self.dims) >= self.budget.output_bytes
        {
            self.close_chunk();
        }
        Ok(())
    }

    /// Starts handing out a spooled closed curve: the window is [P_{n-1}, P0, .., P_{n-1}, P0, P1].
    fn replay_spool(&mut self, id: i64, points: u64, spool: Spool) -> Result<(), PushError> {
        let d = self.dims.count();
        let file = spool.file.into_file()?;
        let mut file = io::BufReader::with_capacity(1 << 16, file);
        file.seek(io::SeekFrom::End(-(4 * d as i64)))?;
        let mut last = vec![0f32; d];
        file.read_exact(bytemuck::cast_slice_mut(&mut last))?;
        file.seek(io::SeekFrom::Start(0))?;
        let mut window = last;
        window.extend_from_slice(&spool.first_two);
        self.close_chunk();
        self.replay = Some(Replay { id, file, left: points - 2, window, tail: spool.first_two, segments_before: 0 });
        Ok(())
    }

    /// The next piece of the spooled curve, as a chunk of its own.
    fn next_replayed(&mut self) -> Result<Option<InputChunk>, PushError> {
        let d = self.dims.count();
        let piece_points = self.budget.piece_points(self.dims) as usize + 3;
        let Some(replay) = &mut self.replay else { return Ok(None) };
        let take = (piece_points.saturating_sub(replay.window.len() / d) as u64).min(replay.left) as usize;
        let start = replay.window.len();
        replay.window.resize(start + take * d, 0.0);
        replay.file.read_exact(bytemuck::cast_slice_mut(&mut replay.window[start..]))?;
        replay.left -= take as u64;
        let last = replay.left == 0;
        if last {
            replay.window.extend_from_slice(&replay.tail);
        }
        let mut chunk = InputChunk::empty(self.dims, self.ends);
        chunk.batch.push_window_piece(&replay.window)?;
        chunk.ids.push(replay.id);
        chunk.continues = (replay.segments_before > 0).then_some(replay.segments_before);
        chunk.continued = !last;
        // Every piece's end point is the next one's first; the last one's is P0 again.
        chunk.drop_last_point = true;
        replay.segments_before += (replay.window.len() / d - 3) as u64;
        let keep = replay.window.split_off(replay.window.len() - 3 * d);
        replay.window = keep;
        if last {
            self.replay = None;
        }
        Ok(Some(chunk))
    }

    /// Queues the chunk being built, if it holds anything, and starts the next.
    fn close_chunk(&mut self) {
        if !self.chunk.ids.is_empty() {
            let next = InputChunk::empty(self.dims, self.ends);
            self.ready.push_back(std::mem::replace(&mut self.chunk, next));
        }
    }

    /// The input has ended: what is left goes out (the first chunk always does, even empty).
    pub fn finish(&mut self) {
        self.finished = true;
    }

    /// The next finished chunk, in input order; at the end of the input (after
    /// [`ChunkBuilder::finish`]) the last one, then `None`.
    pub fn take_ready(&mut self) -> Result<Option<InputChunk>, PushError> {
        let next = match self.ready.pop_front() {
            Some(chunk) => Some(chunk),
            None if self.replay.is_some() => self.next_replayed()?,
            None if self.finished && (!self.chunk.ids.is_empty() || !self.handed_out) => {
                Some(std::mem::replace(&mut self.chunk, InputChunk::empty(self.dims, self.ends)))
            }
            None => None,
        };
        self.handed_out |= next.is_some();
        Ok(next)
    }
}

/// Bytes of input consumed so far, shared with the progress bar.
#[derive(Clone, Default)]
pub struct BytesRead(Arc<AtomicU64>);

impl BytesRead {
    pub fn get(&self) -> u64 {
        self.0.load(Ordering::Relaxed)
    }
    fn add(&self, n: usize) {
        self.0.fetch_add(n as u64, Ordering::Relaxed);
    }
}

/// A reader that counts what passes through it.
pub struct Counting<R> {
    pub inner: R,
    pub count: BytesRead,
}

/// Seeking passes through (zip archives seek); only reads count.
impl<R: Seek> Seek for Counting<R> {
    fn seek(&mut self, pos: io::SeekFrom) -> io::Result<u64> {
        self.inner.seek(pos)
    }
}

impl<R: Read> Read for Counting<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let n = self.inner.read(buf)?;
        self.count.add(n);
        Ok(n)
    }
}

/// A chunk, the end (`None`), or the error that ended the input.
type Message = Result<Option<InputChunk>, String>;

/// A reader whose parser runs on its own thread and pushes chunks as it goes (for parsers that
/// drive themselves: serde's visitors, an archive that borrows its file).
pub struct Threaded {
    chunks: Receiver<Message>,
    finished: bool,
}

/// The parser's side: hands chunks to the reader, one in flight at a time.
pub struct Emit(SyncSender<Message>);

/// The reader is gone: stop parsing.
#[derive(Debug)]
pub struct Disconnected;

impl Emit {
    pub fn send(&self, chunk: InputChunk) -> Result<(), Disconnected> {
        self.0.send(Ok(Some(chunk))).map_err(|_| Disconnected)
    }
}

impl Threaded {
    /// Runs `parse` on a new thread. It sends every chunk through `Emit`, the last one included,
    /// and returns `Ok` at the end of the input or the sentence that describes what is wrong.
    pub fn spawn(parse: impl FnOnce(&Emit) -> Result<(), String> + Send + 'static) -> Threaded {
        let (sender, chunks) = sync_channel(1);
        std::thread::spawn(move || {
            let emit = Emit(sender);
            let end = parse(&emit).map(|()| None);
            let _ = emit.0.send(end);
        });
        Threaded { chunks, finished: false }
    }
}

impl crate::formats::ChunkReader for Threaded {
    fn next_chunk(&mut self) -> Result<Option<InputChunk>, String> {
        if self.finished {
            return Ok(None);
        }
        let message = self.chunks.recv().unwrap_or_else(|_| Err("the input's parser stopped unexpectedly".to_string()));
        self.finished = !matches!(message, Ok(Some(_)));
        message
    }
}
