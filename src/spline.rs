//! Curve batches (flat points with per-curve offsets), end modes and tessellation options.

use std::fmt;
use std::str::FromStr;

use crate::error::{Error, Result};

/// Number of components per point; every curve in a batch shares it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Dims {
    /// (x, y)
    D2,
    /// (x, y, z)
    D3,
    /// (x, y, z, w)
    D4,
}

impl Dims {
    /// Components per point: 2, 3 or 4.
    pub const fn count(self) -> usize {
        match self {
            Dims::D2 => 2,
            Dims::D3 => 3,
            Dims::D4 => 4,
        }
    }

    /// The dimension with `count` components, or [`Error::UnsupportedDimension`].
    pub fn from_count(count: usize) -> Result<Self> {
        match count {
            2 => Ok(Dims::D2),
            3 => Ok(Dims::D3),
            4 => Ok(Dims::D4),
            n => Err(Error::UnsupportedDimension(n)),
        }
    }
}

/// How a curve's first and last segments are shaped (see the table in the crate docs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Ends {
    /// Phantom points mirrored through the ends: P_-1 = 2P_0 - P_1, P_n = 2P_{n-1} - P_{n-2}
    /// (bevy, three.js). n - 1 segments; at least 2 points.
    #[default]
    Reflect,
    /// Ends repeated: P_-1 = P_0, P_n = P_{n-1}. n - 1 segments; at least 2 points.
    Clamp,
    /// No phantom points: P_0 and P_{n-1} only shape the ends. n - 3 segments; at least 4 points.
    Phantom,
    /// The curve wraps around: n segments, the last from P_{n-1} back to P_0; at least 3 points.
    Closed,
}

impl Ends {
    /// Every end mode, in the order of the docs.
    pub const ALL: [Ends; 4] = [Ends::Reflect, Ends::Clamp, Ends::Phantom, Ends::Closed];

    /// The fewest control points a curve with these ends needs.
    pub const fn min_points(self) -> usize {
        match self {
            Ends::Reflect | Ends::Clamp => 2,
            Ends::Phantom => 4,
            Ends::Closed => 3,
        }
    }

    /// Segments of a curve of `n` points (0 when n is below [`Ends::min_points`]).
    pub const fn segments(self, n: usize) -> usize {
        match self {
            Ends::Reflect | Ends::Clamp => n.saturating_sub(1),
            Ends::Phantom => n.saturating_sub(3),
            Ends::Closed => n,
        }
    }

    /// Whether the curve is open, and so emits its end point after the last segment.
    pub const fn is_open(self) -> bool {
        !matches!(self, Ends::Closed)
    }

    /// The name used on the command line and in messages.
    pub const fn name(self) -> &'static str {
        match self {
            Ends::Reflect => "reflect",
            Ends::Clamp => "clamp",
            Ends::Phantom => "phantom",
            Ends::Closed => "closed",
        }
    }
}

impl fmt::Display for Ends {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Ends {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        Ends::ALL
            .into_iter()
            .find(|e| e.name() == s)
            .ok_or_else(|| format!("unknown end mode `{s}` (expected reflect, clamp, phantom or closed)"))
    }
}

/// A point type a curve can be built from: glam vectors or plain `[f32; N]` arrays.
pub trait ControlPoint: Copy {
    /// Components per point.
    const DIMS: Dims;
    /// The components, in order.
    fn components(&self) -> &[f32];
}

macro_rules! control_point {
    ($ty:ty, $dims:expr, |$p:ident| $components:expr) => {
        impl ControlPoint for $ty {
            const DIMS: Dims = $dims;
            fn components(&self) -> &[f32] {
                let $p = self;
                $components
            }
        }
    };
}
control_point!(glam::Vec2, Dims::D2, |p| AsRef::<[f32; 2]>::as_ref(p));
control_point!(glam::Vec3, Dims::D3, |p| AsRef::<[f32; 3]>::as_ref(p));
control_point!(glam::Vec4, Dims::D4, |p| AsRef::<[f32; 4]>::as_ref(p));
control_point!([f32; 2], Dims::D2, |p| p);
control_point!([f32; 3], Dims::D3, |p| p);
control_point!([f32; 4], Dims::D4, |p| p);

/// Many curves of one dimension, stored flat with per-curve offsets (CSR), each with its end mode.
///
/// A batch is always valid: every constructor checks that points are finite and that each curve
/// has the points its end mode needs, and reports the curve and point index otherwise.
#[derive(Clone, Debug, PartialEq)]
pub struct CurveBatch {
    dims: Dims,
    coords: Vec<f32>,
    offsets: Vec<usize>,
    ends: Vec<Ends>,
}

impl CurveBatch {
    /// An empty batch of `dims`-component curves.
    pub fn new(dims: Dims) -> Self {
        CurveBatch { dims, coords: Vec::new(), offsets: vec![0], ends: Vec::new() }
    }

    /// A batch built from curves of glam vectors or arrays, all with the same end mode.
    pub fn from_curves<P, C>(curves: impl IntoIterator<Item = C>, ends: Ends) -> Result<Self>
    where
        P: ControlPoint,
        C: AsRef<[P]>,
    {
        let mut batch = CurveBatch::new(P::DIMS);
        for curve in curves {
            batch.push_curve(curve.as_ref(), ends)?;
        }
        Ok(batch)
    }

    /// A batch from flat coordinates (`dims` per point) and offsets (in points, one per curve
    /// plus one, starting at 0), every curve with the same end mode.
    pub fn from_flat(dims: Dims, coords: Vec<f32>, offsets: Vec<usize>, ends: Ends) -> Result<Self> {
        let curves = offsets.len().saturating_sub(1);
        Self::from_flat_per_curve(dims, coords, offsets, vec![ends; curves])
    }

    /// As [`CurveBatch::from_flat`], with one end mode per curve.
    pub fn from_flat_per_curve(dims: Dims, coords: Vec<f32>, offsets: Vec<usize>, ends: Vec<Ends>) -> Result<Self> {
        let d = dims.count();
        if coords.len() % d != 0 {
            return Err(Error::RaggedCoordinates { len: coords.len(), dims: d });
        }
        if offsets.first() != Some(&0) {
            return Err(Error::InvalidOffsets { curve: 0, reason: "the first offset must be 0" });
        }
        let curves = offsets.len() - 1;
        if ends.len() != curves {
            return Err(Error::EndsCountMismatch { curves, ends: ends.len() });
        }
        for (curve, pair) in offsets.windows(2).enumerate() {
            if pair[1] < pair[0] {
                return Err(Error::InvalidOffsets { curve, reason: "offsets must not decrease" });
            }
            if pair[1].checked_mul(d).is_none_or(|end| end > coords.len()) {
                return Err(Error::InvalidOffsets { curve, reason: "offset past the last point" });
            }
            check_curve(curve, &coords[pair[0] * d..pair[1] * d], d, ends[curve])?;
        }
        if offsets[curves] * d != coords.len() {
            return Err(Error::InvalidOffsets {
                curve: curves.saturating_sub(1),
                reason: "the last offset must equal the number of points",
            });
        }
        Ok(CurveBatch { dims, coords, offsets, ends })
    }

    /// Appends one curve of glam vectors or arrays; returns its index. On error nothing is added.
    pub fn push_curve<P: ControlPoint>(&mut self, points: &[P], ends: Ends) -> Result<usize> {
        if P::DIMS != self.dims {
            return Err(Error::DimensionMismatch {
                curve: self.len(),
                expected: self.dims.count(),
                found: P::DIMS.count(),
            });
        }
        let start = self.coords.len();
        self.coords.extend(points.iter().flat_map(|p| p.components().iter().copied()));
        self.commit_pushed(start, ends)
    }

    /// Appends one curve from flat coordinates (`dims` per point); returns its index.
    pub fn push_curve_flat(&mut self, coords: &[f32], ends: Ends) -> Result<usize> {
        let d = self.dims.count();
        if coords.len() % d != 0 {
            return Err(Error::RaggedCoordinates { len: coords.len(), dims: d });
        }
        let start = self.coords.len();
        self.coords.extend_from_slice(coords);
        self.commit_pushed(start, ends)
    }

    /// The window points of curve `c`: the points its segments read, with the end mode's
    /// phantom or wrapped points spelled out (reflect: 2P0 - P1 before and 2Pn-1 - Pn-2 after;
    /// clamp: P0 and Pn-1 repeated; closed: Pn-1 before, P0 and P1 after; phantom: the points).
    /// Segment i reads window points i..i + 4. `None` past the last curve.
    ///
    /// This is how a curve too long to hold is streamed in pieces: the `phantom` curve of window
    /// points `a..b + 3` ([`CurveBatch::push_window_piece`]) has exactly the curve's segments
    /// `a..b`, so pieces cut at segment boundaries tessellate, bit for bit, into the whole
    /// curve's points (each piece's end point is the next one's first: drop one of the two). In
    /// spacing mode the arc length carries from piece to piece
    /// ([`cpu::tessellate_spacing_piece`](crate::cpu::tessellate_spacing_piece)); strokes join
    /// pieces with [`Stroker::add_run`](crate::stroke::Stroker::add_run).
    pub fn window_points(&self, c: usize) -> Option<Vec<f32>> {
        let (coords, ends) = (self.curve(c)?, self.ends[c]);
        let mut out = Vec::new();
        crate::layout::push_window(coords, self.dims.count(), ends, &mut out);
        Some(out)
    }

    /// Appends a piece of a longer curve as a `phantom` curve of the window points its segments
    /// read ([`CurveBatch::window_points`], the phantom or wrapped points spelled out): a caller
    /// that cuts a long curve at segment boundaries gets exactly that curve's segments. Window
    /// points may reach three times [`MAX_COORDINATE`] (a reflected phantom point), which the
    /// bound on intermediates allows.
    pub fn push_window_piece(&mut self, window: &[f32]) -> Result<usize> {
        let d = self.dims.count();
        if window.len() % d != 0 {
            return Err(Error::RaggedCoordinates { len: window.len(), dims: d });
        }
        let curve = self.len();
        if let Some(i) = window.iter().position(|v| v.is_nan() || v.abs() > 3.0 * MAX_COORDINATE) {
            return Err(Error::CoordinateOutOfRange { curve, point: i / d, value: window[i] });
        }
        let start = self.coords.len();
        self.coords.extend_from_slice(window);
        self.commit_checked(start, Ends::Phantom, |_, coords, _, ends| {
            check_curve_length(curve, coords.len() / d, ends)
        })
    }

    /// Checks the coordinates appended from `start` as a new curve; keeps or drops them.
    fn commit_pushed(&mut self, start: usize, ends: Ends) -> Result<usize> {
        self.commit_checked(start, ends, check_curve)
    }

    /// Checks the coordinates appended from `start` with `check`; keeps or drops them.
    fn commit_checked(
        &mut self,
        start: usize,
        ends: Ends,
        check: impl Fn(usize, &[f32], usize, Ends) -> Result<()>,
    ) -> Result<usize> {
        let curve = self.len();
        let d = self.dims.count();
        if let Err(e) = check(curve, &self.coords[start..], d, ends) {
            self.coords.truncate(start);
            return Err(e);
        }
        self.offsets.push(self.coords.len() / d);
        self.ends.push(ends);
        Ok(curve)
    }

    /// The dimension shared by every curve.
    pub fn dims(&self) -> Dims {
        self.dims
    }
    /// Number of curves.
    pub fn len(&self) -> usize {
        self.ends.len()
    }
    /// Whether the batch holds no curve.
    pub fn is_empty(&self) -> bool {
        self.ends.is_empty()
    }
    /// Number of control points over all curves.
    pub fn point_count(&self) -> usize {
        self.coords.len() / self.dims.count()
    }
    /// Output points of a uniform-mode tessellation with `samples` per segment: S per segment
    /// and each open curve's end point (what a [`GpuPoints`](crate::gpu::GpuPoints) output must
    /// hold for it).
    pub fn uniform_point_count(&self, samples: u32) -> usize {
        let curves = self.ends.iter().zip(self.offsets.windows(2));
        curves.map(|(&ends, o)| ends.segments(o[1] - o[0]) * samples as usize + usize::from(ends.is_open())).sum()
    }
    /// All coordinates, `dims` per point, curve after curve.
    pub fn coords(&self) -> &[f32] {
        &self.coords
    }
    /// Point offsets: curve `c` holds points `offsets[c]..offsets[c + 1]`.
    pub fn offsets(&self) -> &[usize] {
        &self.offsets
    }
    /// The end mode of every curve.
    pub fn ends(&self) -> &[Ends] {
        &self.ends
    }
    /// The coordinates of curve `c` (`dims` per point), or `None` past the last curve.
    pub fn curve(&self, c: usize) -> Option<&[f32]> {
        let d = self.dims.count();
        let (start, end) = (*self.offsets.get(c)?, *self.offsets.get(c + 1)?);
        Some(&self.coords[start * d..end * d])
    }

    /// Every curve's coordinates with its end mode, in order.
    pub fn curves(&self) -> impl Iterator<Item = (&[f32], Ends)> + '_ {
        let d = self.dims.count();
        self.offsets.windows(2).zip(&self.ends).map(move |(o, &e)| (&self.coords[o[0] * d..o[1] * d], e))
    }
    /// Moves every point in place: `coords` replaces all coordinates (as many as the batch holds,
    /// curve after curve), so curves, their sizes and end modes stay. Checked as a new batch would
    /// be (finite, within [`MAX_COORDINATE`]; the error names the curve and point) before anything
    /// changes. Allocates nothing: a per-frame path for moving curves.
    pub fn set_coords(&mut self, coords: &[f32]) -> Result<()> {
        check_moved(&self.offsets, self.dims.count(), self.coords.len(), coords)?;
        self.coords.copy_from_slice(coords);
        Ok(())
    }

    /// Sets every curve's end mode, checking that each curve still has enough points.
    pub fn set_all_ends(&mut self, ends: Ends) -> Result<()> {
        let d = self.dims.count();
        for (c, (coords, _)) in self.curves().enumerate() {
            check_curve(c, coords, d, ends)?;
        }
        self.ends.fill(ends);
        Ok(())
    }
}

/// The largest |coordinate| a batch accepts (1e30, about 2^100); beyond it
/// [`Error::CoordinateOutOfRange`].
///
/// Within it no intermediate of the tessellation overflows f32 (at most about 3.4e38, 2^128),
/// so every point and tangent is finite: with M this bound, a window's reflected phantom point
/// 2P_0 - P_1 is at most 3M, a difference of window points 6M per component and 12M long in 4D,
/// so a knot interval |d|^alpha is at most 12M (its length is taken without squaring beyond
/// 2^60), and the non-uniform tangents (each quotient d / |d|^alpha times 2k |d'|^alpha) stay
/// below about 100M = 1e32; the basis weights are at most 2 in magnitude. The largest
/// intermediate is thus below 2^107, and the bound leaves more than 2^20 to spare.
pub const MAX_COORDINATE: f32 = 1e30;

/// Validates one curve's coordinates: finite and within [`MAX_COORDINATE`], and enough points
/// for its end mode.
fn check_curve(curve: usize, coords: &[f32], dims: usize, ends: Ends) -> Result<()> {
    if let Some(i) = coords.iter().position(|v| v.is_nan() || v.abs() > MAX_COORDINATE) {
        let (point, value) = (i / dims, coords[i]);
        return Err(match value.is_finite() {
            true => Error::CoordinateOutOfRange { curve, point, value },
            false => Error::NonFinitePoint { curve, point, value },
        });
    }
    check_curve_length(curve, coords.len() / dims, ends)
}

/// Checks coordinates that move the points of curves with `offsets` (`dims` per point, `held`
/// values in all) in place: as many, each finite and within [`MAX_COORDINATE`].
pub(crate) fn check_moved(offsets: &[usize], dims: usize, held: usize, coords: &[f32]) -> Result<()> {
    if coords.len() != held {
        return Err(Error::CoordinateCountChanged { expected: held, found: coords.len() });
    }
    // A branch-free pass first (it vectorizes); the position only when something is wrong.
    if coords.iter().fold(true, |ok, v| ok & (v.abs() <= MAX_COORDINATE)) {
        return Ok(());
    }
    let Some(i) = coords.iter().position(|v| v.is_nan() || v.abs() > MAX_COORDINATE) else { return Ok(()) };
    let (point, value) = (i / dims, coords[i]);
    let curve = offsets.partition_point(|&o| o <= point).saturating_sub(1);
    let point = point - offsets[curve];
    Err(match value.is_finite() {
        true => Error::CoordinateOutOfRange { curve, point, value },
        false => Error::NonFinitePoint { curve, point, value },
    })
}

/// Checks that a curve of `points` points has enough for its end mode.
fn check_curve_length(curve: usize, points: usize, ends: Ends) -> Result<()> {
    if points < ends.min_points() {
        return Err(Error::CurveTooShort { curve, points, ends, needed: ends.min_points() });
    }
    Ok(())
}

/// How to tessellate: tension, parameterization, samples per segment, and whether to output tangents.
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TessellateOptions {
    /// The tension k in [0, 1]: the tangent at P_i is k (P_{i+1} - P_{i-1}); 0.5 is Catmull-Rom.
    ///
    /// Default value: 0.5.
    pub tension: f32,
    /// The parameterization exponent alpha in [0, 1]: 0 is uniform (the cardinal basis), 0.5
    /// centripetal, 1 chordal. For alpha > 0 each segment is the Hermite cubic with three.js's
    /// non-uniform Catmull-Rom tangents (knot intervals |P_{j+1} - P_j|^alpha), times 2k.
    ///
    /// Default value: 0.0.
    pub alpha: f32,
    /// Samples per segment S in 1..=65536: segment i emits u = j / S for j = 0..S.
    ///
    /// Default value: 16.
    pub samples: u32,
    /// Whether to output dF/du (the derivative along the segment's own u) beside each point.
    ///
    /// Default value: false.
    pub tangents: bool,
    /// Adaptive sampling: when set, each segment gets its own sample count n_i (see
    /// docs/CURVES.md) so that the polyline strays at most this far (in the
    /// curve's own units) from the curve, and `samples` is not used. The GPU runs it too, with
    /// the counts made on the GPU by the same rule.
    ///
    /// Default value: None (every segment has `samples`).
    pub tolerance: Option<f32>,
    /// Equal arc-length spacing: when set, points every this much arc length along each curve
    /// (in the curve's own units) from its first point, as docs/CURVES.md defines them;
    /// `samples` is not used. An open curve ends with its end point; a closed curve's last gap
    /// (to its first point) is what remains, in (0, spacing]. On the CPU and the headless
    /// [`crate::gpu::GpuTessellator`] (whose counts may differ from the CPU's by one per curve
    /// where f32 rounding decides, see docs/CURVES.md), and in the embedding
    /// [`crate::gpu::Tessellator`], whose records make the counts on the GPU with nothing read
    /// back (the headless tessellator runs the same passes and reads them back).
    ///
    /// Default value: None.
    pub spacing: Option<f32>,
}

/// Named parameterizations: the values of [`TessellateOptions::alpha`] they stand for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Parameterization {
    /// alpha = 0: the cardinal basis.
    Uniform,
    /// alpha = 0.5: no cusps or self-intersections within a segment.
    Centripetal,
    /// alpha = 1.
    Chordal,
}

impl Parameterization {
    /// The exponent alpha.
    pub const fn alpha(self) -> f32 {
        match self {
            Parameterization::Uniform => 0.0,
            Parameterization::Centripetal => 0.5,
            Parameterization::Chordal => 1.0,
        }
    }
}

impl FromStr for Parameterization {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        match s {
            "uniform" => Ok(Parameterization::Uniform),
            "centripetal" => Ok(Parameterization::Centripetal),
            "chordal" => Ok(Parameterization::Chordal),
            _ => Err(format!("unknown parameterization `{s}` (expected uniform, centripetal or chordal)")),
        }
    }
}

impl TessellateOptions {
    /// Catmull-Rom (k = 0.5), uniform, 16 samples per segment, no tangents.
    pub const DEFAULT: Self =
        TessellateOptions { tension: 0.5, alpha: 0.0, samples: 16, tangents: false, tolerance: None, spacing: None };
    /// The largest number of samples per segment.
    pub const MAX_SAMPLES: u32 = 65536;

    /// These options with tension `k`.
    pub const fn with_tension(mut self, k: f32) -> Self {
        self.tension = k;
        self
    }
    /// These options with parameterization exponent `alpha`.
    pub const fn with_alpha(mut self, alpha: f32) -> Self {
        self.alpha = alpha;
        self
    }
    /// These options with a named parameterization.
    pub const fn with_parameterization(self, p: Parameterization) -> Self {
        self.with_alpha(p.alpha())
    }
    /// These options with `s` samples per segment.
    pub const fn with_samples(mut self, s: u32) -> Self {
        self.samples = s;
        self
    }
    /// These options in tolerance mode: each segment sampled finely enough that the polyline stays
    /// within `t` of the curve (`samples` is then unused). `t` must be finite and positive.
    pub const fn with_tolerance(mut self, t: f32) -> Self {
        self.tolerance = Some(t);
        self
    }
    /// These options in spacing mode: points every `d` of arc length along each curve (`samples`
    /// is then unused). `d` must be finite and positive, and tolerance mode off.
    pub const fn with_spacing(mut self, d: f32) -> Self {
        self.spacing = Some(d);
        self
    }
    /// These options with tangent output on or off.
    pub const fn with_tangents(mut self, tangents: bool) -> Self {
        self.tangents = tangents;
        self
    }

    /// Checks the tension, alpha, the sample count, the tolerance and the spacing (at most one
    /// of the last two).
    pub fn validate(&self) -> Result<()> {
        if !(self.tension.is_finite() && (0.0..=1.0).contains(&self.tension)) {
            return Err(Error::InvalidTension(self.tension));
        }
        if !(self.alpha.is_finite() && (0.0..=1.0).contains(&self.alpha)) {
            return Err(Error::InvalidAlpha(self.alpha));
        }
        if !(1..=Self::MAX_SAMPLES).contains(&self.samples) {
            return Err(Error::InvalidSamples(self.samples));
        }
        if let Some(t) = self.tolerance
            && !(t.is_finite() && t > 0.0)
        {
            return Err(Error::InvalidTolerance(t));
        }
        if let Some(d) = self.spacing {
            if !(d.is_finite() && d > 0.0) {
                return Err(Error::InvalidSpacing(d));
            }
            if self.tolerance.is_some() {
                return Err(Error::ToleranceWithSpacing);
            }
        }
        Ok(())
    }
}

impl Default for TessellateOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}
