//! Chunks of spacing mode's two GPU passes: each chunk's bindings (window points, records,
//! outputs) fit the cap, and each takes at least one segment (the arc-length pass) or one point.

use std::ops::Range;

use crate::gpu_types::SegmentRecord;

/// Bytes per segment of the arc-length pass's output: L_i and its panels' log2.
pub const LENGTH_BYTES: u64 = 8;
/// Bytes per segment record of the points pass (eight u32, see shaders/points/spacing.wgsl).
pub const RECORD_BYTES: u64 = 32;

/// Runs of whole segments for the arc-length pass: each run's window points, first points
/// (4 bytes a segment) and outputs take at most `cap` bytes. `first_points` holds each segment's
/// first window point (segment g reads `first_points[g]..first_points[g] + 4`).
pub fn segment_chunks(first_points: &[u32], dims: usize, cap: u64) -> Vec<Range<usize>> {
    let point_bytes = (dims * 4) as u64;
    let mut chunks = Vec::new();
    let mut start = 0;
    for g in 0..first_points.len() {
        let window = u64::from(first_points[g] + 4 - first_points[start]) * point_bytes;
        let segments = (g - start + 1) as u64;
        if g > start && (window > cap || segments * LENGTH_BYTES > cap) {
            chunks.push(start..g);
            start = g;
        }
    }
    if start < first_points.len() {
        chunks.push(start..first_points.len());
    }
    chunks
}

/// A chunk of the points pass: output points `out`, in segments `segments` (the first may begin
/// and the last end inside it: a segment's marks may not fit one binding), reading window points
/// `points`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PointChunk {
    pub segments: Range<usize>,
    pub out: Range<usize>,
    pub points: Range<usize>,
}

/// Greedy chunks of the points pass over the layout's `records`: each chunk's positions and u
/// ((dims + 1) * 4 bytes a point), window points and records take at most `cap` bytes (at least
/// one point and its segment). Segments with no points between chunks are in none.
pub fn point_chunks(records: &[SegmentRecord], dims: usize, cap: u64) -> Vec<PointChunk> {
    let point_bytes = (dims * 4) as u64;
    let max_out = (cap / (point_bytes + 4)).max(1);
    let end_of = |g: usize| (records[g].out_offset + records[g].count) as usize;
    let mut chunks = Vec::new();
    let (mut g, mut at) = (0, 0);
    loop {
        // The segment holding output point `at`.
        while g < records.len() && end_of(g) <= at {
            g += 1;
        }
        if g == records.len() {
            return chunks;
        }
        let first = g;
        let limit = at + max_out as usize;
        let mut end = at;
        let mut last = g;
        while last < records.len() {
            let window = u64::from(records[last].first_point + 4 - records[first].first_point) * point_bytes;
            let segments = (last - first + 1) as u64;
            if last > first && (window > cap || segments * RECORD_BYTES > cap) {
                break;
            }
            end = end_of(last).min(limit);
            last += 1;
            if end == limit {
                break;
            }
        }
        let points = records[first].first_point as usize..records[last - 1].first_point as usize + 4;
        chunks.push(PointChunk { segments: first..last, out: at..end, points });
        at = end;
        g = last - 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(first_point: u32, out_offset: u32, count: u32) -> SegmentRecord {
        SegmentRecord { first_point, out_offset, count }
    }

    #[test]
    fn point_chunks_cover_every_point_once_within_the_cap() {
        // Segments of 0, 5, 0, 0, 3 and 40 points (the last an open curve's, with its end point).
        let counts = [0u32, 5, 0, 0, 3, 40];
        let mut records = Vec::new();
        let mut out = 0;
        for (i, &n) in counts.iter().enumerate() {
            records.push(record(i as u32, out, n));
            out += n;
        }
        for cap in [1u64, 12, 100, 400, 10_000] {
            let chunks = point_chunks(&records, 2, cap);
            let mut at = 0;
            for c in &chunks {
                assert_eq!(c.out.start, at, "cap {cap}: contiguous");
                assert!(!c.out.is_empty());
                at = c.out.end;
                let owners = records[c.segments.clone()].iter().filter(|r| r.count > 0);
                assert!(owners.clone().all(|r| r.out_offset < c.out.end as u32));
                let points = (c.out.len() * 12) as u64;
                assert!(points <= cap.max(12), "cap {cap}: {points} bytes");
                // Every point's segment is in the chunk.
                for p in c.out.clone() {
                    let g = records.iter().rposition(|r| r.out_offset as usize <= p).unwrap();
                    assert!(c.segments.contains(&g), "cap {cap}: point {p}");
                }
            }
            assert_eq!(at, out as usize, "cap {cap}: every point");
        }
        assert_eq!(point_chunks(&records, 2, 10_000).len(), 1);
    }

    #[test]
    fn segment_chunks_split_by_window_and_outputs() {
        let first_points: Vec<u32> = (0..100).map(|g| g + 3 * (g / 10)).collect();
        for cap in [1u64, 64, 200, 1 << 20] {
            let chunks = segment_chunks(&first_points, 3, cap);
            assert_eq!(chunks.first().unwrap().start, 0);
            assert_eq!(chunks.last().unwrap().end, 100);
            for w in chunks.windows(2) {
                assert_eq!(w[0].end, w[1].start);
            }
            for c in &chunks {
                let window = u64::from(first_points[c.end - 1] + 4 - first_points[c.start]) * 12;
                assert!(c.len() == 1 || (window <= cap && c.len() as u64 * LENGTH_BYTES <= cap), "cap {cap}");
            }
        }
    }
}
