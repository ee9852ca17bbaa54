//! What a record made, for every product: one [`Status`], read back by the prepared product's
//! `read_status`.

use crate::error::{Error, Result};

/// What the last record of a prepared product (points, stroke or tube) made: what the whole
/// batch needs, what was drawn, and what was left out. The same type for every product; a field
/// a product has no use for is zero (or `None`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Status {
    /// Vertices (points) the whole batch needs, saturating at `u32::MAX`. For a stroke, `u32::MAX`
    /// also says a segment's walk was cut short: lavapipe ends an invocation after 65535 loop
    /// iterations in all (a segment of some 30 000 vertices); its curve and the ones after it are
    /// then not drawn.
    pub vertices_needed: u32,
    /// Indices the whole batch needs (points: line-strip indices, one restart per curve and
    /// a closed curve's first point again).
    pub indices_needed: u32,
    /// Vertices of the whole curves that fit, the ones drawn.
    pub vertices_drawn: u32,
    /// Indices drawn (the indirect draw's index count).
    pub indices_drawn: u32,
    /// Curves drawn: the first this many, whole. They stop at the output's capacity and (tubes)
    /// before the first degenerate curve.
    pub curves_drawn: u32,
    /// Tubes: the first curve with no direction (all its points equal), which the CPU refuses
    /// with [`Error::DegenerateTubeCurve`]; it and the curves after it are not drawn. Strokes
    /// have none (the CPU strokes such a curve as a dot or nothing, and so does the GPU).
    pub first_degenerate: Option<u32>,
    /// Tubes: how many curves are degenerate.
    pub degenerate_curves: u32,
    /// Points: in tolerance mode the segments whose count was clamped to
    /// [`TessellateOptions::MAX_SAMPLES`](crate::TessellateOptions::MAX_SAMPLES); in spacing
    /// mode the curves written with no points, as they would pass
    /// [`MAX_SPACING_POINTS`](crate::cpu::MAX_SPACING_POINTS) (which the CPU refuses with
    /// [`Error::TooManySpacingPoints`]).
    pub clamped: u32,
}

impl Status {
    /// A mesh's status from the draw buffer's eight status words (`STATUS_*` in
    /// shaders/shared/mesh_draw.wgsl).
    pub(crate) fn from_mesh_words(s: [u32; 8]) -> Self {
        Status {
            vertices_needed: s[0],
            indices_needed: s[1],
            vertices_drawn: s[2],
            indices_drawn: s[3],
            curves_drawn: s[4],
            // A count of none: also the zeroed words of an output not yet recorded into.
            first_degenerate: (s[5] != u32::MAX && s[6] > 0).then_some(s[5]),
            degenerate_curves: s[6],
            clamped: 0,
        }
    }

    /// [`Error::DegenerateTubeCurve`] for the first degenerate curve, as the CPU reports it.
    pub fn check(&self) -> Result<()> {
        match self.first_degenerate {
            Some(curve) => Err(Error::DegenerateTubeCurve { curve: curve as usize }),
            None => Ok(()),
        }
    }

    /// Whether the whole batch was drawn: nothing degenerate or clamped, and every vertex and
    /// index fit the output (else grow the output to `vertices_needed` and `indices_needed`
    /// and update the product with it).
    pub fn is_complete(&self) -> bool {
        self.first_degenerate.is_none()
            && self.clamped == 0
            && self.vertices_needed != u32::MAX
            && self.vertices_drawn == self.vertices_needed
            && self.indices_drawn == self.indices_needed
    }
}
