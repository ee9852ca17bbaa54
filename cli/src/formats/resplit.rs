//! Chunks cut again by their output: readers size chunks by their input and, in tolerance and
//! spacing modes, cannot know how many points a segment emits (up to 65536 samples a segment in
//! tolerance mode). [`OutputBounded`] counts a bound of each chunk's points on the reader's
//! thread and cuts one past its budget into smaller chunks, long curves into pieces at segment
//! boundaries (as the readers cut long curves), so memory stays bounded whatever the tolerance.

use std::collections::VecDeque;

use cardinal_tess::{Ends, TessellateOptions, cpu};

use crate::formats::{ChunkReader, InputChunk};

/// A reader whose chunks each emit at most about `max_points` points (a single segment past it
/// stays one chunk).
pub struct OutputBounded {
    inner: Box<dyn ChunkReader>,
    options: TessellateOptions,
    max_points: u64,
    queue: VecDeque<InputChunk>,
}

impl OutputBounded {
    /// `inner`'s chunks, cut to `max_points` when `options` make the counts follow the points.
    pub fn new(inner: Box<dyn ChunkReader>, options: TessellateOptions, max_points: u64) -> Self {
        OutputBounded { inner, options, max_points: max_points.max(1), queue: VecDeque::new() }
    }
}

impl ChunkReader for OutputBounded {
    fn next_chunk(&mut self) -> Result<Option<InputChunk>, String> {
        if let Some(chunk) = self.queue.pop_front() {
            return Ok(Some(chunk));
        }
        let Some(chunk) = self.inner.next_chunk()? else { return Ok(None) };
        if self.options.tolerance.is_none() && self.options.spacing.is_none() {
            return Ok(Some(chunk));
        }
        let bounds = cpu::segment_point_bounds(&chunk.batch, &self.options).map_err(|e| e.to_string())?;
        let total = bounds.iter().sum::<u64>() + chunk.ids.len() as u64;
        if total <= self.max_points {
            return Ok(Some(chunk));
        }
        self.queue = split(chunk, &bounds, self.max_points).map_err(|e| e.to_string())?.into();
        Ok(self.queue.pop_front())
    }
}

/// `chunk` as chunks of at most `max` points by `bounds` (per segment of its batch): whole curves
/// while they fit, a curve past `max` cut into pieces of its window points, each in a chunk of
/// its own, with the continuation marks the writers join pieces by.
fn split(chunk: InputChunk, bounds: &[u64], max: u64) -> cardinal_tess::Result<Vec<InputChunk>> {
    let batch = &chunk.batch;
    let (dims, d) = (batch.dims(), batch.dims().count());
    let last = chunk.ids.len().saturating_sub(1);
    let (mut out, mut current, mut current_points) = (Vec::new(), InputChunk::empty(dims, chunk.ends), 0u64);
    let mut segment = 0usize;
    for (c, (coords, ends)) in batch.curves().enumerate() {
        let points = coords.len() / d;
        let k = ends.segments(points);
        let own = &bounds[segment..segment + k];
        let cost = own.iter().sum::<u64>() + 1;
        let ends_chunk = c == last;
        if cost <= max {
            if current_points + cost > max && !current.ids.is_empty() {
                out.push(std::mem::replace(&mut current, InputChunk::empty(dims, chunk.ends)));
                current_points = 0;
            }
            // Pieces are phantom curves of window points, which may lie past the coordinate range.
            if ends == Ends::Phantom {
                current.batch.push_window_piece(coords)?
            } else {
                current.batch.push_curve_flat(coords, ends)?
            };
            current.ids.push(chunk.ids[c]);
            if c == 0 {
                current.continues = chunk.continues;
            }
            if ends_chunk {
                (current.continued, current.drop_last_point) = (chunk.continued, chunk.drop_last_point);
            }
            current_points += cost;
        } else {
            if !current.ids.is_empty() {
                out.push(std::mem::replace(&mut current, InputChunk::empty(dims, chunk.ends)));
                current_points = 0;
            }
            let window = batch.window_points(c).expect("a curve of the batch");
            let before = chunk.segment_base(c);
            let mut a = 0;
            while a < k {
                let (mut b, mut piece_points) = (a + 1, own[a] + 1);
                while b < k && piece_points + own[b] <= max {
                    piece_points += own[b];
                    b += 1;
                }
                let mut piece = InputChunk::empty(dims, chunk.ends);
                piece.batch.push_window_piece(&window[a * d..(b + 3) * d])?;
                piece.ids.push(chunk.ids[c]);
                let (first, whole_end) = (a == 0, b == k);
                piece.continues = match first {
                    true if c == 0 => chunk.continues,
                    true => None,
                    false => Some(before + a as u64),
                };
                piece.continued = !whole_end || (ends_chunk && chunk.continued);
                // A piece's end point is the next one's first; a closed curve's last repeats P0.
                piece.drop_last_point = !whole_end || ends == Ends::Closed || (ends_chunk && chunk.drop_last_point);
                out.push(piece);
                a = b;
            }
        }
        segment += k;
    }
    if !current.ids.is_empty() || out.is_empty() {
        out.push(current);
    }
    Ok(out)
}
