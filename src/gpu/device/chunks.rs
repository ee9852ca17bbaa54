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

/// Parameter slots per chunk: one per kind of dispatch (see [`Slot`]).
pub const SLOTS: usize = 4;

/// The kinds of dispatch over a chunk, each with its parameter slot.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Slot {
    /// Every record and block, point by point (no whole blocks beside it).
    AllPointByPoint = 0,
    /// The chunk's first and last records' whole blocks, point by point beside whole blocks.
    EdgeRecords = 1,
    /// The other records' whole blocks, as whole vectors.
    WholeBlocks = 2,
    /// Every record's last, partial block (S not a multiple of the block), point by point.
    PartialBlocks = 3,
}

impl Slot {
    /// Every slot, in the order of their parameter slots.
    pub const ALL: [Slot; SLOTS] = [Slot::AllPointByPoint, Slot::EdgeRecords, Slot::WholeBlocks, Slot::PartialBlocks];
}

/// One dispatch of a chunk: its slot, whole-block kernel or not, and its workgroups.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Dispatch {
    /// Its parameter slot.
    pub slot: Slot,
    /// The whole-block kernel (else point by point).
    pub whole: bool,
    /// Workgroups: records in x and z, blocks in y.
    pub groups: [u32; 3],
}

/// The records and blocks a slot covers: (record base, stride, count, block base, blocks).
fn slot_shape(slot: Slot, records: u32, samples: u32) -> (u32, u32, u32, u32, u32) {
    let whole = samples / BLOCK_POINTS;
    match slot {
        Slot::AllPointByPoint => (0, 1, records, 0, samples.div_ceil(BLOCK_POINTS).max(1)),
        Slot::EdgeRecords => (0, records.saturating_sub(1).max(1), records.min(2), 0, whole),
        Slot::WholeBlocks => (1, 1, records.saturating_sub(2), 0, whole),
        Slot::PartialBlocks => (0, 1, records, whole, u32::from(samples % BLOCK_POINTS != 0)),
    }
}

impl Chunk {
    /// The uniform parameters of `slot` for this chunk under `options`.
    pub fn params(&self, options: &TessellateOptions, slot: Slot) -> Params {
        let records = self.segments.len() as u32;
        let (record_base, record_stride, record_count, block_base, _) = slot_shape(slot, records, options.samples);
        Params {
            tension: options.tension,
            samples: options.samples,
            alpha: options.alpha,
            flags: if options.tangents { FLAG_TANGENTS } else { 0 },
            point_base: self.points.start as u32,
            out_base: self.out.start as u32,
            chunk_records: records,
            groups_x: dispatch_size(u64::from(record_count), 1)[0],
            record_base,
            record_stride,
            record_count,
            block_base,
            owned: u32::from(slot != Slot::AllPointByPoint),
            _pad: [0; 3],
        }
    }

    /// The dispatches that tessellate the chunk: whole blocks of 16-byte vectors where the output
    /// allows (`whole_allowed`) and S holds a whole block, the rest point by point; empty ones left
    /// out (`None`).
    pub fn dispatches(&self, samples: u32, whole_allowed: bool) -> [Option<Dispatch>; 3] {
        let records = self.segments.len() as u32;
        let dispatch = |slot: Slot, whole: bool| {
            let (_, _, count, _, blocks) = slot_shape(slot, records, samples);
            let [x, _, z] = dispatch_size(u64::from(count), 1);
            (count > 0 && blocks > 0).then_some(Dispatch { slot, whole, groups: [x, blocks, z] })
        };
        if whole_allowed && samples >= BLOCK_POINTS {
            [
                dispatch(Slot::EdgeRecords, false),
                dispatch(Slot::WholeBlocks, true),
                dispatch(Slot::PartialBlocks, false),
            ]
        } else {
            [dispatch(Slot::AllPointByPoint, false), None, None]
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
