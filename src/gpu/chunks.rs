//! Splitting a batch's segments into chunks that each fit one storage binding and one dispatch.

use std::ops::Range;

use crate::gpu_types::{BLOCK_POINTS, FLAG_TANGENTS, Params, SegmentRecord, WORKGROUP_SIZE};
use crate::spline::TessellateOptions;

/// The most workgroups of a dispatch in x (and in z).
const MAX_GROUPS: u64 = 65535;

/// A run of whole segments whose window points, records and output each fit one binding.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Chunk {
    /// Segment records of the chunk.
    pub segments: Range<usize>,
    /// Window points the chunk reads.
    pub points: Range<usize>,
    /// Output points the chunk writes.
    pub out: Range<usize>,
    /// Workgroups of its dispatch: segments in x and z, blocks of samples in y.
    pub groups: [u32; 3],
}

/// How a chunk's samples are dispatched: whole blocks with whole-vector stores where the output
/// allows, then (when S is not a multiple of the block) the last blocks point by point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Blocks {
    /// Blocks of BLOCK_POINTS samples per segment for the whole-block kernel (0 where the output
    /// does not allow it or S < BLOCK_POINTS).
    pub whole: u32,
    /// Blocks after those for the point-by-point kernel.
    pub rest: u32,
}

impl Blocks {
    /// The split for `samples` per segment, when the output allows whole-vector blocks.
    pub fn of(samples: u32, whole_allowed: bool) -> Blocks {
        let all = samples.div_ceil(BLOCK_POINTS).max(1);
        let whole = if whole_allowed { samples / BLOCK_POINTS } else { 0 };
        Blocks { whole, rest: all - whole }
    }
}

impl Chunk {
    /// The chunk's uniform parameters under `options`, for a dispatch from block `block_base` on.
    pub fn params(&self, options: &TessellateOptions, block_base: u32) -> Params {
        Params {
            tension: options.tension,
            samples: options.samples,
            alpha: options.alpha,
            flags: if options.tangents { FLAG_TANGENTS } else { 0 },
            point_base: self.points.start as u32,
            out_base: self.out.start as u32,
            segment_count: self.segments.len() as u32,
            groups_x: self.groups[0],
            block_base,
            _pad: [0; 3],
        }
    }

    fn of(records: &[SegmentRecord], segments: Range<usize>, samples: u32) -> Chunk {
        let (first, last) = (&records[segments.start], &records[segments.end - 1]);
        Chunk {
            points: first.first_point as usize..last.first_point as usize + 4,
            out: first.out_offset as usize..(last.out_offset + last.count) as usize,
            groups: dispatch_size(segments.len() as u64, samples),
            segments,
        }
    }
}

/// Greedy split of `records` into chunks whose window points, records and output points each
/// take at most `max_binding_bytes` (a chunk always takes at least one segment).
pub fn plan_chunks(records: &[SegmentRecord], dims: usize, samples: u32, max_binding_bytes: u64) -> Vec<Chunk> {
    let point_bytes = (dims * 4) as u64;
    let record_bytes = size_of::<SegmentRecord>() as u64;
    let max_segments = MAX_GROUPS * MAX_GROUPS * u64::from(WORKGROUP_SIZE);
    let fits = |start: &SegmentRecord, end: &SegmentRecord, segments: u64| {
        let out = (end.out_offset + end.count - start.out_offset) as u64 * point_bytes;
        let points = (end.first_point + 4 - start.first_point) as u64 * point_bytes;
        out <= max_binding_bytes
            && points <= max_binding_bytes
            && segments * record_bytes <= max_binding_bytes
            && segments <= max_segments
    };
    let mut chunks = Vec::new();
    let mut start = 0;
    for (i, record) in records.iter().enumerate() {
        if i > start && !fits(&records[start], record, (i - start + 1) as u64) {
            chunks.push(Chunk::of(records, start..i, samples));
            start = i;
        }
    }
    if start < records.len() {
        chunks.push(Chunk::of(records, start..records.len(), samples));
    }
    chunks
}

/// Workgroups for `segments` segments of `samples` samples: x and z over the segments (x at
/// most 65535; the shader bounds-checks the rest), y over the blocks of BLOCK_POINTS samples.
pub fn dispatch_size(segments: u64, samples: u32) -> [u32; 3] {
    let groups = segments.div_ceil(u64::from(WORKGROUP_SIZE)).max(1);
    let x = groups.min(MAX_GROUPS);
    [x as u32, samples.div_ceil(BLOCK_POINTS).max(1), groups.div_ceil(x) as u32]
}
