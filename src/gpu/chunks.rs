//! Splitting a batch's segments into chunks that fit one storage binding and one dispatch.

use std::ops::Range;

use crate::gpu_types::{FLAG_TANGENTS, Params, SAMPLES_PER_INVOCATION, SegmentRecord, WORKGROUP_SIZE};
use crate::spline::TessellateOptions;

/// The most workgroups one dispatch covers: 65535 in x times 65535 in y.
const MAX_WORKGROUPS: u64 = 65535 * 65535;

/// A run of whole segments whose points, records and output each fit one binding.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Chunk {
    /// Segment records of the chunk.
    pub segments: Range<usize>,
    /// Window points the chunk reads.
    pub points: Range<usize>,
    /// Output points the chunk writes.
    pub out: Range<usize>,
}

impl Chunk {
    /// The uniform parameters of this chunk's dispatch and its workgroups in x and y.
    pub fn dispatch(&self, options: &TessellateOptions) -> (Params, [u32; 2]) {
        let blocks_per_segment = options.samples.div_ceil(SAMPLES_PER_INVOCATION);
        let groups = dispatch_size(self.segments.len() as u64 * blocks_per_segment as u64);
        let params = Params {
            tension: options.tension,
            samples: options.samples,
            segment_count: self.segments.len() as u32,
            blocks_per_segment,
            point_base: self.points.start as u32,
            out_base: self.out.start as u32,
            row_width: groups[0] * WORKGROUP_SIZE,
            alpha: options.alpha,
            flags: if options.tangents { FLAG_TANGENTS } else { 0 },
            _pad: [0; 3],
        };
        (params, groups)
    }

    fn of(records: &[SegmentRecord], segments: Range<usize>) -> Chunk {
        let (first, last) = (&records[segments.start], &records[segments.end - 1]);
        Chunk {
            points: first.first_point as usize..last.first_point as usize + 4,
            out: first.out_offset as usize..(last.out_offset + last.count) as usize,
            segments,
        }
    }
}

/// Greedy split of `records` into chunks whose window points, records and output points each
/// take at most `max_binding_bytes` (a chunk always takes at least one segment).
pub fn plan_chunks(records: &[SegmentRecord], dims: usize, samples: u32, max_binding_bytes: u64) -> Vec<Chunk> {
    let point_bytes = (dims * 4) as u64;
    let record_bytes = size_of::<SegmentRecord>() as u64;
    let blocks = samples.div_ceil(SAMPLES_PER_INVOCATION).max(1) as u64;
    let max_segments = MAX_WORKGROUPS * WORKGROUP_SIZE as u64 / blocks;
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
            chunks.push(Chunk::of(records, start..i));
            start = i;
        }
    }
    if start < records.len() {
        chunks.push(Chunk::of(records, start..records.len()));
    }
    chunks
}

/// Workgroups in x and y for `invocations` (x at most 65535; the shader bounds-checks the rest).
pub fn dispatch_size(invocations: u64) -> [u32; 2] {
    let groups = invocations.div_ceil(WORKGROUP_SIZE as u64).max(1);
    let x = groups.min(65535);
    [x as u32, groups.div_ceil(x) as u32]
}
