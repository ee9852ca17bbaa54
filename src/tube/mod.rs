//! Tubes: 3D curves swept by a circle into lit, indexed triangle meshes (on the CPU).
//!
//! [`TubeOptions`] says how thick and how fine; [`tessellate`] samples every curve of a batch
//! (positions and tangents from [`crate::cpu::tessellate`]), runs rotation-minimizing frames
//! along it (double reflection) and puts a ring of N vertices at distance R around each sample
//! ([`TubeMesh`]: positions, unit normals, texture coordinates, `u32` triangles wound so their
//! front faces look outward). [`Sweeper`] is the lower-level builder that sweeps one curve's
//! samples, whole ([`Sweeper::add_curve`]) or piece by piece in bounded memory
//! ([`Sweeper::start_curve`], a closed curve's [`Seam`] measured first): what
//! `cardinal-tess mesh` uses on curves of any length.
//!
//! ## Geometry
//!
//! * **Frames** are rotation-minimizing, by the double-reflection method of Wang, Jüttler,
//!   Zheng and Liu (ACM TOG 2008): no twist and no flip on straight runs or at inflections,
//!   where Frenet frames are undefined or turn over.
//! * **Closed curves** are seamless: the frame's leftover rotation at the seam is spread along
//!   the curve in proportion to arc length, and the last ring is the first ring's copy (the
//!   same positions and normals bit for bit; only the texture coordinate along differs).
//! * **Rings** have N + 1 vertices: the last repeats the first (same position and normal) so
//!   the texture coordinate around runs from 0 to 1 without wrapping back. The mesh is thus
//!   watertight by position (every edge, with coincident vertices welded, is shared by two
//!   triangles), not by index, as any mesh with texture seams or sharp edges is.
//! * **Caps** close open curves: [`TubeCap::Flat`] a disc (a centre vertex fan, its own
//!   vertices with the end tangent as normal), [`TubeCap::Round`] a hemisphere.
//! * **Zero-speed samples** (tension 0 stops at every control point) take the bisector of the
//!   nearest non-zero tangents on either side, so frames never see a zero tangent. A curve
//!   whose tangent vanishes everywhere is [`Error::DegenerateTubeCurve`].
//! * **2D curves** are lifted to z = 0 (a round tube lying in the plane). Flat strokes in the
//!   plane are [`crate::stroke`]'s. 4D curves are refused ([`Error::TubeNeeds3d`]).
//!
//! With [`TubeOptions::tolerance`] set, the centre line is sampled in tolerance mode at that
//! tolerance ([`TessellateOptions::with_tolerance`]) and N is the least with
//! R (1 - cos(pi / N)) <= tolerance (a ring's chords stray at most that far from the circle).
//!
//! The same mesh is made on the GPU by [`crate::gpu::Tessellator::prepare_tube`] into a
//! [`crate::gpu::GpuTubeMesh`] (docs/ALGORITHMS.md says what runs where).

pub(crate) mod frames;
mod mesh;
mod sweep;

pub use mesh::{Sample, Sweeper, TubeMesh, tessellate, tessellate_into};
pub use sweep::{CurveSweep, Seam, SeamMeasure};

use crate::error::{Error, Result};
use crate::spline::TessellateOptions;

/// How an open tube's ends are closed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum TubeCap {
    /// Left open: the tube is a surface with two boundary circles.
    #[default]
    None,
    /// A flat disc at each end.
    Flat,
    /// A hemisphere of radius R at each end.
    Round,
}

impl std::str::FromStr for TubeCap {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        match s {
            "none" => Ok(TubeCap::None),
            "flat" => Ok(TubeCap::Flat),
            "round" => Ok(TubeCap::Round),
            _ => Err(format!("unknown cap `{s}` (expected none, flat, round)")),
        }
    }
}

/// What the second texture coordinate (along the tube) measures.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Along {
    /// Arc length from the curve's first point (of the sampled polyline), in the curve's units.
    #[default]
    ArcLength,
    /// The segment index plus u within it (`segment as f32 + u`).
    SegmentU,
}

/// How to sweep tubes: radius, ring resolution, caps and texture coordinates.
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TubeOptions {
    /// The tube's radius R, in the curve's units.
    ///
    /// Default value: 1.0.
    pub radius: f32,
    /// Vertices around each ring N (before the repeated seam vertex), in
    /// 3..=[`TubeOptions::MAX_RADIAL_SEGMENTS`]; not used when `tolerance` is set.
    ///
    /// Default value: 8.
    pub radial_segments: u32,
    /// When set, chooses both N (the least with R (1 - cos(pi / N)) <= tolerance) and the
    /// samples along the curve (tolerance mode at this tolerance); `radial_segments` and the
    /// tessellation options' samples and spacing are not used.
    ///
    /// Default value: None.
    pub tolerance: Option<f32>,
    /// Both ends of open curves (closed curves have none).
    ///
    /// Default value: `TubeCap::None`.
    pub caps: TubeCap,
    /// What the texture coordinate along the tube measures.
    ///
    /// Default value: `Along::ArcLength`.
    pub along: Along,
}

impl TubeOptions {
    /// The most vertices a ring may have: past it a tolerance is refused
    /// ([`Error::TubeToleranceTooFine`]) and so is `radial_segments`.
    pub const MAX_RADIAL_SEGMENTS: u32 = 1024;

    /// Radius 1, 8 radial segments, no caps, texture coordinate along by arc length.
    pub const DEFAULT: Self =
        TubeOptions { radius: 1.0, radial_segments: 8, tolerance: None, caps: TubeCap::None, along: Along::ArcLength };

    /// These options with radius `r`.
    pub const fn with_radius(mut self, r: f32) -> Self {
        self.radius = r;
        self
    }
    /// These options with `n` radial segments (and no tolerance).
    pub const fn with_radial_segments(mut self, n: u32) -> Self {
        self.radial_segments = n;
        self.tolerance = None;
        self
    }
    /// These options with tolerance `t`, which chooses the radial and the along-curve counts.
    pub const fn with_tolerance(mut self, t: f32) -> Self {
        self.tolerance = Some(t);
        self
    }
    /// These options with caps `caps`.
    pub const fn with_caps(mut self, caps: TubeCap) -> Self {
        self.caps = caps;
        self
    }
    /// These options with texture coordinate along `along`.
    pub const fn with_along(mut self, along: Along) -> Self {
        self.along = along;
        self
    }

    /// Checks the radius (above 0, at most [`crate::MAX_COORDINATE`]), the radial count (3..=MAX) or the tolerance (finite,
    /// above 0, needing at most [`TubeOptions::MAX_RADIAL_SEGMENTS`] per ring).
    pub fn validate(&self) -> Result<()> {
        self.radial_count().map(|_| ())
    }

    /// The vertices per ring N (before the seam's repeat), validating the options.
    pub fn radial_count(&self) -> Result<u32> {
        // At most MAX_COORDINATE, so that a vertex (a point plus R) stays finite in f32.
        if !(self.radius.is_finite() && self.radius > 0.0 && self.radius <= crate::spline::MAX_COORDINATE) {
            return Err(Error::InvalidTubeRadius(self.radius));
        }
        let Some(t) = self.tolerance else {
            if !(3..=Self::MAX_RADIAL_SEGMENTS).contains(&self.radial_segments) {
                return Err(Error::InvalidRadialSegments(self.radial_segments));
            }
            return Ok(self.radial_segments);
        };
        if !(t.is_finite() && t > 0.0) {
            return Err(Error::InvalidTubeTolerance(t));
        }
        let (r, t64) = (f64::from(self.radius), f64::from(t));
        let fits = |n: u32| r * (1.0 - (std::f64::consts::PI / f64::from(n)).cos()) <= t64;
        if fits(3) {
            return Ok(3);
        }
        // acos gives the real bound; the loop settles its rounding either way.
        let guess = (std::f64::consts::PI / (1.0 - t64 / r).acos()).ceil();
        if !(guess.is_finite() && guess <= f64::from(Self::MAX_RADIAL_SEGMENTS) + 1.0) {
            return Err(Error::TubeToleranceTooFine { tolerance: t, radius: self.radius });
        }
        let mut n = (guess as u32).max(4);
        while n > 3 && fits(n - 1) {
            n -= 1;
        }
        while !fits(n) {
            n += 1;
        }
        if n > Self::MAX_RADIAL_SEGMENTS {
            return Err(Error::TubeToleranceTooFine { tolerance: t, radius: self.radius });
        }
        Ok(n)
    }

    /// The tessellation options of the centre line: `base` with tangents, and in tolerance mode
    /// this tolerance (and no spacing).
    pub fn centre_line(&self, base: &TessellateOptions) -> TessellateOptions {
        let mut options = base.with_tangents(true);
        if let Some(t) = self.tolerance {
            options.spacing = None;
            options = options.with_tolerance(t);
        }
        options
    }
}

impl Default for TubeOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}
