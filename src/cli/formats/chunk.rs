//! Chunks of whole curves: how big they grow, how they are built, and how far the input is read.

use std::io::{self, Read, Seek};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};

use cardinal_tess::{CurveBatch, Dims, Ends, Error};

/// Curves read from the input, in input order, with each curve's id.
pub struct InputChunk {
    pub batch: CurveBatch,
    /// The input's own id of each curve (CSV's `curve` column, JSON's `curve` key, else its index).
    pub ids: Vec<i64>,
}

/// How much output one chunk may produce: a reader closes a chunk after the curve that takes
/// its estimated output past `output_bytes`.
#[derive(Clone, Copy, Debug)]
pub struct ChunkBudget {
    pub output_bytes: u64,
    pub samples: u32,
    pub tangents: bool,
}

impl ChunkBudget {
    /// About 16 MiB of output per chunk: big enough to keep a GPU busy, small enough that the few
    /// chunks in flight stay far below the 512 MiB the tool aims for. (Measured on lavapipe for a
    /// 2.3 GB job: 16 MiB chunks peaked at 231 MB and ran as fast as 32 MiB chunks at 363 MB.)
    pub const DEFAULT_OUTPUT_BYTES: u64 = 16 << 20;

    /// No limit: the whole input is one chunk.
    pub const UNLIMITED: ChunkBudget = ChunkBudget { output_bytes: u64::MAX, samples: 1, tangents: false };

    /// The most output one curve may make: a curve is read, tessellated and held whole.
    pub const MAX_CURVE_OUTPUT: u64 = 1 << 30;

    /// Whether a curve of `points` control points would make more than [`Self::MAX_CURVE_OUTPUT`].
    pub fn curve_too_long(&self, points: u64, dims: Dims) -> bool {
        self.output_of(points.min(usize::MAX as u64) as usize, dims) > Self::MAX_CURVE_OUTPUT
    }

    /// The rest of the sentence for a curve that is too long.
    pub fn too_long_sentence(&self, points: u64) -> String {
        format!(
            "has {points} points, which at {} samples per segment make over 1 GiB of output; one curve is held whole in memory, so split it into shorter curves",
            self.samples
        )
    }

    /// Bytes of output (positions and tangents) that `points` control points produce at most.
    fn output_of(&self, points: usize, dims: Dims) -> u64 {
        let per_point = dims.count() as u64 * 4 * if self.tangents { 2 } else { 1 };
        (points as u64).saturating_add(1).saturating_mul(self.samples as u64).saturating_mul(per_point)
    }
}

/// Builds one chunk, curve by curve.
pub struct ChunkBuilder {
    budget: ChunkBudget,
    chunk: InputChunk,
    /// Whether a chunk has been handed out: the first one always is, even empty, so that writers
    /// learn the dimension of an input without curves.
    handed_out: bool,
}

impl ChunkBuilder {
    pub fn new(dims: Dims, budget: ChunkBudget) -> Self {
        ChunkBuilder { budget, chunk: empty(dims), handed_out: false }
    }

    pub fn dims(&self) -> Dims {
        self.chunk.batch.dims()
    }

    /// Adds one curve; the library's error (too short) is returned for the caller to place.
    pub fn push(&mut self, coords: &[f32], id: i64, ends: Ends) -> Result<(), Error> {
        self.chunk.batch.push_curve_flat(coords, ends)?;
        self.chunk.ids.push(id);
        Ok(())
    }

    /// The chunk, when its budget is spent.
    pub fn take_if_full(&mut self) -> Option<InputChunk> {
        let full = self.budget.output_of(self.chunk.batch.point_count(), self.dims()) >= self.budget.output_bytes;
        if full { Some(self.take()) } else { None }
    }

    /// The last chunk at the end of the input: what is left, if anything (or the first, empty).
    pub fn take_last(&mut self) -> Option<InputChunk> {
        if self.chunk.ids.is_empty() && self.handed_out { None } else { Some(self.take()) }
    }

    fn take(&mut self) -> InputChunk {
        self.handed_out = true;
        let dims = self.dims();
        std::mem::replace(&mut self.chunk, empty(dims))
    }
}

fn empty(dims: Dims) -> InputChunk {
    InputChunk { batch: CurveBatch::new(dims), ids: Vec::new() }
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

impl crate::cli::formats::ChunkReader for Threaded {
    fn next_chunk(&mut self) -> Result<Option<InputChunk>, String> {
        if self.finished {
            return Ok(None);
        }
        let message = self.chunks.recv().unwrap_or_else(|_| Err("the input's parser stopped unexpectedly".to_string()));
        self.finished = !matches!(message, Ok(Some(_)));
        message
    }
}
