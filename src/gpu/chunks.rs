//! Splitting a batch's output into chunks that each fit one storage binding and one dispatch,
//! and the tables each chunk's kernel reads: its segment records and its tile table.

use std::ops::Range;

use crate::gpu_types::{FLAG_TANGENTS, Params, SegmentRecord, TILE_POINTS, WORKGROUP_SIZE};
use crate::spline::TessellateOptions;

/// The most workgroups one dispatch covers: 65535 in x times 65535 in y.
const MAX_WORKGROUPS: u64 = 65535 * 65535;
/// u32 words of one segment record in a tables binding.
const RECORD_WORDS: usize = size_of::<SegmentRecord>() / 4;

/// A run of output points (starting on a tile boundary) with the segments and window points it
/// needs; its output, window points and tables each fit one binding.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Chunk {
    /// Segment records the chunk reads; a segment cut by a chunk boundary is in both chunks.
    pub segments: Range<usize>,
    /// Window points the chunk reads.
    pub points: Range<usize>,
    /// Output points the chunk writes.
    pub out: Range<usize>,
    /// Workgroups in x and y of its dispatch.
    pub groups: [u32; 2],
}

impl Chunk {
    /// Tiles (invocations) of the chunk.
    pub fn tiles(&self) -> usize {
        self.out.len().div_ceil(TILE_POINTS as usize)
    }

    /// u32 words of the chunk's tables binding: its records, then its tile table.
    pub fn table_words(&self) -> usize {
        self.segments.len() * RECORD_WORDS + self.tiles()
    }

    /// The chunk's uniform parameters under `options`.
    pub fn params(&self, options: &TessellateOptions) -> Params {
        Params {
            tension: options.tension,
            samples: options.samples,
            alpha: options.alpha,
            flags: if options.tangents { FLAG_TANGENTS } else { 0 },
            point_base: self.points.start as u32,
            out_base: self.out.start as u32,
            out_count: self.out.len() as u32,
            tile_count: self.tiles() as u32,
            row_width: self.groups[0] * WORKGROUP_SIZE,
            tile_table: (self.segments.len() * RECORD_WORDS) as u32,
            segment_count: self.segments.len() as u32,
            _pad: 0,
        }
    }

    /// Appends the chunk's tables to `out`: its records, then for each tile the index (among
    /// the chunk's records) of the segment holding the tile's first point.
    pub fn write_tables(&self, records: &[SegmentRecord], out: &mut Vec<u32>) {
        let own = &records[self.segments.clone()];
        out.extend(own.iter().flat_map(|r| [r.first_point, r.out_offset, r.count]));
        let mut segment = 0;
        for tile in 0..self.tiles() {
            let first = (self.out.start + tile * TILE_POINTS as usize) as u32;
            while own[segment].out_offset + own[segment].count <= first {
                segment += 1;
            }
            out.push(segment as u32);
        }
    }
}

/// The index of the segment holding output point `p`.
fn segment_of(records: &[SegmentRecord], p: usize) -> usize {
    records.partition_point(|r| (r.out_offset + r.count) as usize <= p)
}

/// The chunk of output points `out` (within the batch's total).
fn chunk_of(records: &[SegmentRecord], out: Range<usize>) -> Chunk {
    let segments = segment_of(records, out.start)..segment_of(records, out.end - 1) + 1;
    let (first, last) = (&records[segments.start], &records[segments.end - 1]);
    let tiles = out.len().div_ceil(TILE_POINTS as usize) as u64;
    Chunk {
        points: first.first_point as usize..last.first_point as usize + 4,
        groups: dispatch_size(tiles),
        segments,
        out,
    }
}

/// Splits the output of `records` into chunks whose output (`dims` floats a point), window
/// points and tables each take at most `max_binding_bytes`; each chunk but the last holds a
/// whole number of tiles, and every chunk takes at least one tile.
pub fn plan_chunks(records: &[SegmentRecord], dims: usize, max_binding_bytes: u64) -> Vec<Chunk> {
    let Some(last) = records.last() else { return Vec::new() };
    let total = (last.out_offset + last.count) as usize;
    let tile = TILE_POINTS as usize;
    let point_bytes = (dims * 4) as u64;
    let fits = |c: &Chunk| {
        c.out.len() as u64 * point_bytes <= max_binding_bytes
            && c.points.len() as u64 * point_bytes <= max_binding_bytes
            && c.table_words() as u64 * 4 <= max_binding_bytes
            && c.tiles() as u64 <= MAX_WORKGROUPS * u64::from(WORKGROUP_SIZE)
    };
    // Tiles the output binding alone allows.
    let most_tiles = (max_binding_bytes / (point_bytes * tile as u64)).max(1) as usize;
    let mut chunks = Vec::new();
    let mut start = 0;
    while start < total {
        let end_after = |tiles: usize| (start + tiles * tile).min(total);
        let mut tiles = most_tiles.min((total - start).div_ceil(tile));
        let mut chunk = chunk_of(records, start..end_after(tiles));
        // Short segments make the records and windows outgrow the output: halve until they fit.
        while tiles > 1 && !fits(&chunk) {
            tiles /= 2;
            chunk = chunk_of(records, start..end_after(tiles));
        }
        start = chunk.out.end;
        chunks.push(chunk);
    }
    chunks
}

/// Workgroups in x and y for `tiles` invocations (x at most 65535; the shader bounds-checks the rest).
pub fn dispatch_size(tiles: u64) -> [u32; 2] {
    let groups = tiles.div_ceil(WORKGROUP_SIZE as u64).max(1);
    let x = groups.min(65535);
    [x as u32, groups.div_ceil(x) as u32]
}
