//! Strokes: curves of any width as triangle meshes, with joins and caps, in lyon's style.
//!
//! [`StrokeOptions`] says how wide and how the corners and ends look; [`tessellate`] makes the
//! [`StrokeMesh`] of a 2D batch on the CPU: vertices ([`StrokeVertex`]: position, signed
//! distance across the stroke for antialiasing, segment and u along the curve) and a `u32`
//! triangle list, every curve in one mesh. [`Stroker`] is the lower-level builder that strokes
//! cubic Bézier segments directly (what `cardinal-tess render` uses after mapping the curves to
//! pixels, since Béziers stay exact under any affine map). The GPU makes the same mesh in the
//! caller's encoder: [`crate::gpu::Tessellator::prepare_stroke`] from the control points, or
//! [`crate::gpu::GpuStroker::prepare`] from Béziers.
//!
//! ## Geometry
//!
//! * **Outline within the tolerance.** Each segment is sampled where the centre's chord error is
//!   at most T / 2 (Wang's bound, n = ceil(sqrt(M / (4T))) with M the segment's largest |F''|),
//!   then every step is halved until the unit tangent turns by at most theta on it, measured at
//!   its ends and midpoint, with h (1 - cos(theta / 2)) = T / 2 for the half width h. A chord of
//!   the offset curve F + h N over a step errs by the centre's error plus h (1 - cos(turn / 2))
//!   to first order (exactly for circular arcs, where the offset is a circle of radius r + h),
//!   so both outlines stay within T: where the curve bends tightly the wide outer side gets more
//!   vertices than the centre alone would.
//! * **Tight bends.** Each step is the quad swept by the normal segment [F - hN, F + hN]. The
//!   points within h of a smooth curve are exactly the union of its normal segments (the foot
//!   of a point's nearest curve point is normal to the curve) with the end discs, so even where
//!   the radius of curvature is below h the inner side is covered by overlapping triangles with
//!   no spike past h and no gap: draw with an opaque colour (or MSAA), never additively.
//! * **Joins** go wherever the tangent direction jumps: between segments, and at every zero-speed
//!   point (tension 0 stops at each control point; so do back-and-forth control points), using
//!   the one-sided limit directions there. A join fills the outer side only (the inner side is
//!   covered by both strands). A tangent that turns through a cusp inside a segment gets a
//!   round join. Round joins and caps use fans whose chords stray at most T from the circle.
//! * **Closed curves** reuse their first vertices at the end: no seam. **Open curves** get
//!   their caps.
//!
//! With round joins and round caps the mesh covers exactly the points within w / 2 of the curve,
//! up to the tolerance (tests/stroke.rs measures it on a grid).

mod mesh;

pub(crate) use mesh::check_closed_flags;
pub use mesh::{RunDirections, RunEnd, RunStart, StrokeMesh, StrokeVertex, Stroker, stroke_beziers, tessellate};

use crate::error::{Error, Result};

/// How two pieces of a stroke meet where the tangent direction jumps.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum LineJoin {
    /// The outer edges extended until they meet, or [`LineJoin::Bevel`] past the miter limit.
    #[default]
    Miter,
    /// The outer corners joined by a straight edge.
    Bevel,
    /// A circular arc of radius w / 2 around the corner.
    Round,
}

/// How an open curve's ends look.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum LineCap {
    /// Cut square at the end point.
    #[default]
    Butt,
    /// Cut square w / 2 beyond the end point.
    Square,
    /// A half disc of radius w / 2 around the end point.
    Round,
}

macro_rules! named {
    ($ty:ty, $what:literal, [$($variant:ident = $name:literal),*]) => {
        impl std::str::FromStr for $ty {
            type Err = String;
            fn from_str(s: &str) -> std::result::Result<Self, String> {
                match s {
                    $($name => Ok(<$ty>::$variant),)*
                    _ => Err(format!(concat!("unknown ", $what, " `{}` (expected {})"), s,
                                     [$($name),*].join(", "))),
                }
            }
        }
    };
}
named!(LineJoin, "join", [Miter = "miter", Bevel = "bevel", Round = "round"]);
named!(LineCap, "cap", [Butt = "butt", Square = "square", Round = "round"]);

/// How to stroke: width, joins, caps and tolerance.
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StrokeOptions {
    /// The stroke's full width w, in the curve's units: the outline is w / 2 either side.
    ///
    /// Default value: 1.0.
    pub width: f32,
    /// How pieces meet where the tangent direction jumps.
    ///
    /// Default value: `LineJoin::Miter`.
    pub join: LineJoin,
    /// The longest miter, as a ratio of miter length to width (SVG's `stroke-miterlimit`): a
    /// corner turning by phi has ratio 1 / cos(phi / 2); past the limit it is bevelled. At least 1.
    ///
    /// Default value: 4.0.
    pub miter_limit: f32,
    /// The cap at an open curve's first point.
    ///
    /// Default value: `LineCap::Butt`.
    pub start_cap: LineCap,
    /// The cap at an open curve's last point.
    ///
    /// Default value: `LineCap::Butt`.
    pub end_cap: LineCap,
    /// The farthest the outlines (both sides), round joins and round caps may stray from the
    /// true ones, in the curve's units.
    ///
    /// Default value: 0.1.
    pub tolerance: f32,
}

impl StrokeOptions {
    /// Width 1, miter joins (limit 4), butt caps, tolerance 0.1.
    pub const DEFAULT: Self = StrokeOptions {
        width: 1.0,
        join: LineJoin::Miter,
        miter_limit: 4.0,
        start_cap: LineCap::Butt,
        end_cap: LineCap::Butt,
        tolerance: 0.1,
    };

    /// These options with width `w`.
    pub const fn with_width(mut self, w: f32) -> Self {
        self.width = w;
        self
    }
    /// These options with joins `join`.
    pub const fn with_join(mut self, join: LineJoin) -> Self {
        self.join = join;
        self
    }
    /// These options with miter limit `limit`.
    pub const fn with_miter_limit(mut self, limit: f32) -> Self {
        self.miter_limit = limit;
        self
    }
    /// These options with both caps `cap`.
    pub const fn with_caps(mut self, cap: LineCap) -> Self {
        self.start_cap = cap;
        self.end_cap = cap;
        self
    }
    /// These options with start cap `cap`.
    pub const fn with_start_cap(mut self, cap: LineCap) -> Self {
        self.start_cap = cap;
        self
    }
    /// These options with end cap `cap`.
    pub const fn with_end_cap(mut self, cap: LineCap) -> Self {
        self.end_cap = cap;
        self
    }
    /// These options with tolerance `t`.
    pub const fn with_tolerance(mut self, t: f32) -> Self {
        self.tolerance = t;
        self
    }

    /// The finest tolerance as a fraction of the width: below it the outline's angle step (about
    /// 2 sqrt(T / w) radians) leaves f32's resolution of a cosine near 1, and the walk would halve
    /// every step to its deepest (a 4-point hairpin of width 1 made 34 million triangles at
    /// T = 1e-9, where 1e-6 makes 28 000 vertices).
    pub const MIN_RELATIVE_TOLERANCE: f32 = 1e-6;

    /// Checks the width (finite, above 0), the tolerance (finite, above 0, at least
    /// [`StrokeOptions::MIN_RELATIVE_TOLERANCE`] of the width) and the miter limit (finite, at
    /// least 1).
    pub fn validate(&self) -> Result<()> {
        if !(self.width.is_finite() && self.width > 0.0) {
            return Err(Error::InvalidStrokeWidth(self.width));
        }
        if !(self.tolerance.is_finite() && self.tolerance > 0.0) {
            return Err(Error::InvalidStrokeTolerance(self.tolerance));
        }
        let min = self.width * Self::MIN_RELATIVE_TOLERANCE;
        if self.tolerance < min {
            return Err(Error::StrokeToleranceTooFine { tolerance: self.tolerance, width: self.width, min });
        }
        if !(self.miter_limit.is_finite() && self.miter_limit >= 1.0) {
            return Err(Error::InvalidMiterLimit(self.miter_limit));
        }
        Ok(())
    }
}

impl Default for StrokeOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}
