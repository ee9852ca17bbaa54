//! `mesh --width W`: 2D curves as flat strokes in the plane z = 0, the mesh of
//! [`cardinal_tess::stroke`] (as `render` strokes, but in the curves' own units), through the
//! same writers as tubes.
//!
//! Each vertex is the stroke vertex at (x, y, 0) with normal (0, 0, 1); TEXCOORD_0 is
//! (distance / W + 1/2, segment + u): across the stroke from 0 on its right edge to 1 on its
//! left (seen along the curve; 1/2 on the centre line and at join and cap centres), and along
//! it the segment index within the curve plus u. Every triangle is wound counter-clockwise
//! seen from +z, so front faces look along the normal (the stroker's own winding varies).
//! The input streams chunk by chunk and each curve piece's stroke is appended as it comes, so
//! a part may end inside a long curve: memory is bounded by a chunk and a part.

use cardinal_tess::TessellateOptions;
use cardinal_tess::bezier::to_bezier;
use cardinal_tess::stroke::{StrokeMesh, StrokeOptions};
use cardinal_tess::tube::TubeMesh;

use super::Parts;
use crate::formats::{InputChunk, Source};
use crate::output_file::Failed;
use crate::strokes::{StrokeRuns, check_2d};

pub struct Flat {
    runs: StrokeRuns,
    /// One curve piece's stroke, before it joins the part.
    piece: StrokeMesh,
    width: f32,
}

impl Flat {
    pub fn new(stroke: &StrokeOptions) -> Result<Self, String> {
        Ok(Flat { runs: StrokeRuns::new(stroke)?, piece: StrokeMesh::new(), width: stroke.width })
    }

    /// Strokes every curve piece of `chunk` (shaped by `options`) into `parts`.
    pub fn stroke_chunk(
        &mut self,
        options: &TessellateOptions,
        chunk: &InputChunk,
        source: &Source,
        parts: &mut Parts,
    ) -> Result<(), Failed> {
        let why = "mesh --width strokes 2D curves flat in the plane z = 0 (--radius sweeps tubes around 3D ones)";
        check_2d(chunk.batch.dims(), source, why).map_err(Failed::Other)?;
        let beziers = to_bezier(&chunk.batch, options).map_err(|e| Failed::Other(format!("{}: {e}", source.name)))?;
        for c in 0..chunk.batch.len() {
            self.piece.clear();
            let curve = parts.curves() as u32;
            let ended = self.runs.add(&mut self.piece, chunk, &beziers, c, curve);
            append(&self.piece, self.width, &mut parts.mesh);
            parts.piece_done(ended)?;
        }
        Ok(())
    }
}

/// Appends `stroke` (of width `width`) to `mesh` in z = 0 with +z normals, wound
/// counter-clockwise seen from +z.
fn append(stroke: &StrokeMesh, width: f32, mesh: &mut TubeMesh) {
    let base = mesh.vertex_count() as u32;
    for v in &stroke.vertices {
        mesh.positions.push([v.position[0], v.position[1], 0.0]);
        mesh.normals.push([0.0, 0.0, 1.0]);
        mesh.texcoords.push([v.distance / width + 0.5, v.segment as f32 + v.u]);
    }
    for t in stroke.indices.chunks_exact(3) {
        let p = |i: u32| stroke.vertices[i as usize].position.map(f64::from);
        let (a, b, c) = (p(t[0]), p(t[1]), p(t[2]));
        let area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
        let tri = if area < 0.0 { [t[0], t[2], t[1]] } else { [t[0], t[1], t[2]] };
        mesh.indices.extend(tri.map(|i| base + i));
    }
}
