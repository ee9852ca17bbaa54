//! The crate's one error type.

use std::fmt;
use std::sync::Arc;

use crate::spline::Ends;

/// Everything that can go wrong in `cardinal_tess`; no public function panics on bad input.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// The tension k is NaN, infinite or outside [0, 1].
    #[error("tension {0} is not a finite number in [0, 1]")]
    InvalidTension(f32),
    /// The parameterization exponent alpha is NaN, infinite or outside [0, 1].
    #[error("alpha {0} is not a finite number in [0, 1]")]
    InvalidAlpha(f32),
    /// The samples per segment are outside 1..=65536.
    #[error("samples per segment {0} is outside 1..=65536")]
    InvalidSamples(u32),
    /// The tolerance is NaN, infinite, zero or negative.
    #[error("tolerance {0} is not a finite number above 0")]
    InvalidTolerance(f32),
    /// The spacing is NaN, infinite, zero or negative.
    #[error("spacing {0} is not a finite number above 0")]
    InvalidSpacing(f32),
    /// Tolerance and spacing both set: each picks the points its own way.
    #[error("tolerance and spacing are two ways to place the points: set one of them")]
    ToleranceWithSpacing,
    /// A curve would get more points at this spacing than
    /// [`crate::cpu::MAX_SPACING_POINTS`] (or its arc length overflows f32).
    #[error(
        "curve {curve} needs more than {max} points at spacing {spacing} (use a larger spacing or split the curve)"
    )]
    TooManySpacingPoints {
        /// Index of the curve in the batch.
        curve: usize,
        /// The spacing asked for.
        spacing: f32,
        /// The most points a curve may have.
        max: u32,
    },
    /// The GPU backend does not do this yet (the CPU paths in [`crate::cpu`] do): equal
    /// arc-length spacing, for now.
    #[error("the GPU backend does not support {0} yet (the CPU does)")]
    NotOnGpu(&'static str),
    /// A batch prepared in tolerance or spacing mode whose batch-wide tables (one u32 per
    /// segment, two per curve) exceed one storage binding.
    #[error(
        "a batch prepared in tolerance mode binds its {what} whole: {bytes} bytes, past the device's storage binding limit of {max} bytes; split the batch (the headless GpuTessellator does)"
    )]
    AdaptiveTooLarge {
        /// What did not fit.
        what: &'static str,
        /// Bytes it needs.
        bytes: u64,
        /// The binding limit.
        max: u64,
    },
    /// An output (or its line-strip indices) past the device's largest buffer.
    #[error("the output's {what} would take {bytes} bytes, past the device's max_buffer_size of {max} bytes")]
    OutputTooLarge {
        /// What did not fit.
        what: &'static str,
        /// Bytes it needs.
        bytes: u64,
        /// The device's `max_buffer_size`.
        max: u64,
    },
    /// A stroke width that is NaN, infinite, zero or negative.
    #[error("stroke width {0} is not a finite number above 0")]
    InvalidStrokeWidth(f32),
    /// A stroke tolerance that is NaN, infinite, zero or negative.
    #[error("stroke tolerance {0} is not a finite number above 0")]
    InvalidStrokeTolerance(f32),
    /// A stroke tolerance below [`StrokeOptions::MIN_RELATIVE_TOLERANCE`](crate::stroke::StrokeOptions::MIN_RELATIVE_TOLERANCE)
    /// of the width: the angle steps it asks for are finer than f32 tells apart.
    #[error(
        "stroke tolerance {tolerance:?} is finer than f32 can follow at width {width:?}: give at least {min:?} (a millionth of the width)"
    )]
    StrokeToleranceTooFine {
        /// The tolerance given.
        tolerance: f32,
        /// The stroke's width.
        width: f32,
        /// The finest tolerance at that width.
        min: f32,
    },
    /// A miter limit that is NaN, infinite or below 1.
    #[error("miter limit {0} is not a finite number of at least 1")]
    InvalidMiterLimit(f32),
    /// Strokes are drawn in the plane: the batch has 3D or 4D points.
    #[error("strokes are 2D: the curves have {0}-component points (use x, y only)")]
    StrokeNeeds2d(usize),
    /// A GPU stroke mesh part (its segments, offsets, vertices or indices) past one storage
    /// binding, or a batch with more segments than one scan takes.
    #[error(
        "the GPU stroke's {what} take {bytes} bytes, past the device's storage binding limit of {max} bytes; split the batch"
    )]
    StrokeTooLarge {
        /// What did not fit.
        what: &'static str,
        /// Bytes it needs.
        bytes: u64,
        /// The limit.
        max: u64,
    },
    /// Points were moved in a GPU stroke made from Béziers ([`crate::gpu::GpuStroker::prepare`]),
    /// which holds no control points.
    #[error(
        "the stroke was prepared from Béziers, not control points: prepare it again with the new Béziers, \
         or stroke control points with Tessellator::prepare_stroke"
    )]
    StrokeFromBeziers,
    /// A tube radius that is NaN, zero, negative or past [`crate::spline::MAX_COORDINATE`].
    #[error("tube radius {0} is not a number above 0 and at most 1e30")]
    InvalidTubeRadius(f32),
    /// A tube's radial segment count outside 3..=[`crate::tube::TubeOptions::MAX_RADIAL_SEGMENTS`].
    #[error("radial segments {0} is outside 3..={max}", max = crate::tube::TubeOptions::MAX_RADIAL_SEGMENTS)]
    InvalidRadialSegments(u32),
    /// A tube tolerance that is NaN, infinite, zero or negative.
    #[error("tube tolerance {0} is not a finite number above 0")]
    InvalidTubeTolerance(f32),
    /// A tube tolerance so small against the radius that the rings would need more than
    /// [`crate::tube::TubeOptions::MAX_RADIAL_SEGMENTS`] vertices.
    #[error(
        "tube tolerance {tolerance} at radius {radius} needs more than {max} vertices per ring (use a larger tolerance)",
        max = crate::tube::TubeOptions::MAX_RADIAL_SEGMENTS
    )]
    TubeToleranceTooFine {
        /// The tolerance asked for.
        tolerance: f32,
        /// The tube's radius.
        radius: f32,
    },
    /// Tubes are swept in 3D (2D curves are lifted to z = 0): the batch has 4D points.
    #[error("tubes are 3D: the curves have {0}-component points (use x, y[, z])")]
    TubeNeeds3d(usize),
    /// A curve whose tangent vanishes everywhere (all its points equal) has no direction to
    /// sweep the circle along.
    #[error("curve {curve} has no direction (all its points are equal): a tube needs a curve that moves")]
    DegenerateTubeCurve {
        /// Index of the curve in the batch.
        curve: usize,
    },
    /// A tube mesh with more vertices than `u32` indices address.
    #[error("the tube mesh would have {vertices} vertices, more than u32 indices address (split the batch)")]
    TubeTooLarge {
        /// The vertices it would have.
        vertices: u64,
    },
    /// A GPU tube mesh part (its vertices, indices, inputs or work buffer) past one storage
    /// binding.
    #[error(
        "the GPU tube's {what} take {bytes} bytes, past the device's storage binding limit of {max} bytes; split the batch"
    )]
    GpuTubeTooLarge {
        /// What did not fit.
        what: &'static str,
        /// Bytes it needs.
        bytes: u64,
        /// The limit.
        max: u64,
    },
    /// A batch past a limit of the GPU tube pass (samples of a segment, curves, indices or table
    /// size): an invocation walks a segment's samples whole, and lavapipe ends an invocation
    /// after 65535 loop iterations; tables and indices are u32.
    #[error(
        "the GPU tube takes at most {max} {what}, not {count} (prepare fewer curves at a time, or sample them less finely)"
    )]
    GpuTubeLimit {
        /// What is past the limit.
        what: &'static str,
        /// How many there are.
        count: u64,
        /// The most the pass takes.
        max: u64,
    },
    /// The dimension is not 2, 3 or 4.
    #[error("points must have 2, 3 or 4 components, not {0}")]
    UnsupportedDimension(usize),
    /// A curve's points have another dimension than the batch's.
    #[error("curve {curve} has {found}-component points but the batch holds {expected}-component points")]
    DimensionMismatch {
        /// Index of the curve in the batch.
        curve: usize,
        /// The batch's dimension.
        expected: usize,
        /// The dimension of the offending points.
        found: usize,
    },
    /// A flat coordinate array is not a whole number of points.
    #[error("{len} coordinates are not a whole number of {dims}-component points")]
    RaggedCoordinates {
        /// Number of f32 values given.
        len: usize,
        /// The batch's dimension.
        dims: usize,
    },
    /// Per-curve offsets do not start at 0, decrease, or do not end at the point count.
    #[error("curve offsets are invalid at curve {curve}: {reason}")]
    InvalidOffsets {
        /// Index of the first curve whose offsets are wrong.
        curve: usize,
        /// What is wrong with them.
        reason: &'static str,
    },
    /// The number of per-curve end modes differs from the number of curves.
    #[error("{ends} end modes given for {curves} curves")]
    EndsCountMismatch {
        /// Number of curves.
        curves: usize,
        /// Number of end modes.
        ends: usize,
    },
    /// A coordinate is NaN or infinite.
    #[error("curve {curve}, point {point}: coordinate {value} is not finite")]
    NonFinitePoint {
        /// Index of the curve in the batch.
        curve: usize,
        /// Index of the point within its curve.
        point: usize,
        /// The offending value.
        value: f32,
    },
    /// A coordinate is finite but beyond [`crate::spline::MAX_COORDINATE`] in magnitude, where
    /// the tessellation could overflow f32.
    #[error("curve {curve}, point {point}: coordinate {value:e} is outside the accepted range ±{max:e}", max = crate::spline::MAX_COORDINATE)]
    CoordinateOutOfRange {
        /// Index of the curve in the batch.
        curve: usize,
        /// Index of the point within its curve.
        point: usize,
        /// The offending value.
        value: f32,
    },
    /// New coordinates for a batch in place are not as many as it holds (moving points keeps
    /// the topology: curves, their sizes and the dimension).
    #[error(
        "{found} coordinates were given to move a batch that holds {expected} (moving points keeps every curve's size)"
    )]
    CoordinateCountChanged {
        /// The coordinates the batch holds.
        expected: usize,
        /// The coordinates given.
        found: usize,
    },
    /// The device lacks a limit or capability that [`crate::gpu::Tessellator`] needs.
    #[error(
        "the device's `{limit}` is {available}, but cardinal-tess needs at least {needed} (request Tessellator::required_limits())"
    )]
    DeviceTooLimited {
        /// The name of the `wgpu::Limits` field.
        limit: &'static str,
        /// What the tessellator needs.
        needed: u64,
        /// What the device has.
        available: u64,
    },
    /// The adapter lacks downlevel capabilities that [`crate::gpu::Tessellator`] needs.
    #[error("the adapter lacks {0:?}, which cardinal-tess needs (compute shaders, and indirect execution to draw)")]
    MissingDownlevelFlags(wgpu::DownlevelFlags),
    /// A curve has fewer points than its end mode needs.
    #[error("curve {curve} has {points} points but ends `{ends}` need at least {needed}")]
    CurveTooShort {
        /// Index of the curve in the batch.
        curve: usize,
        /// Its number of points.
        points: usize,
        /// Its end mode.
        ends: Ends,
        /// The minimum for that end mode.
        needed: usize,
    },
    /// The batch would produce more points than 32-bit GPU indices address.
    #[error("the batch produces {points} points; at most {max} fit one tessellation (split the batch)")]
    BatchTooLarge {
        /// Points the batch would produce (or control points it holds).
        points: u64,
        /// The most one tessellation handles.
        max: u64,
    },
    /// No usable GPU adapter was found.
    #[error("no GPU adapter: {0}")]
    NoAdapter(String),
    /// The adapter refused to create a device.
    #[error("could not create a GPU device: {0}")]
    RequestDevice(String),
    /// wgpu reported a validation or internal error (its source).
    #[error("GPU error: {0}")]
    Gpu(#[source] WgpuError),
    /// The GPU ran out of memory (wgpu's error is the source).
    #[error("GPU out of memory: {0}")]
    OutOfMemory(#[source] WgpuError),
    /// The GPU device was lost.
    #[error("GPU device lost: {0}")]
    DeviceLost(String),
    /// A buffer or option given beside a layout does not fit it.
    #[error("{what}: expected {expected}, found {found}")]
    LengthMismatch {
        /// What does not fit.
        what: &'static str,
        /// What the layout needs.
        expected: usize,
        /// What was given.
        found: usize,
    },
    /// A prepared product that cannot record, draw or report: never prepared, or its last update
    /// failed (update it again).
    #[error("the prepared product is not ready: {0}")]
    OutputMismatch(&'static str),
    /// The output buffer is too small for the batch's points from its offset.
    #[error("the output needs {needed} bytes from its offset but the buffer has {available}")]
    OutputTooSmall {
        /// Bytes the batch's points take.
        needed: u64,
        /// Bytes in the buffer from the offset.
        available: u64,
    },
    /// The output buffer lacks a usage it needs.
    #[error("the output buffer lacks the {0} usage")]
    OutputUsage(&'static str),
    /// The output offset is not a multiple of 4 bytes.
    #[error("the output offset {0} is not a multiple of 4 bytes")]
    OutputMisaligned(u64),
    /// A buffer would exceed the device's largest buffer.
    #[error("a {needed}-byte buffer exceeds the device's limit of {max} bytes (split the batch)")]
    BufferTooLarge {
        /// Bytes needed.
        needed: u64,
        /// The device's max_buffer_size.
        max: u64,
    },
    /// An image to render is empty or larger than the device's textures.
    #[error("a {width} x {height} image is outside 1..={max} pixels a side")]
    ImageSize {
        /// Width asked for.
        width: u32,
        /// Height asked for.
        height: u32,
        /// The device's largest 2D texture side.
        max: u32,
    },
    /// Reading results back from the GPU failed.
    #[error("GPU readback failed: {0}")]
    Readback(String),
}

/// A [`wgpu::Error`], shared so that [`Error`] stays `Clone`. It displays the error's sources
/// joined on one line (wgpu puts the useful part there) and gives the wgpu error as its source.
#[derive(Clone, Debug)]
pub struct WgpuError(Arc<wgpu::Error>);

impl WgpuError {
    /// Wraps `error`.
    pub fn new(error: wgpu::Error) -> Self {
        WgpuError(Arc::new(error))
    }
    /// The wgpu error.
    pub fn wgpu(&self) -> &wgpu::Error {
        &self.0
    }
}

impl fmt::Display for WgpuError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // wgpu's own Display of a validation or internal error is its whole multi-line chain:
        // print the parts below it once, on one line.
        let mut source = std::error::Error::source(&*self.0);
        if source.is_none() {
            return write!(f, "{}", self.0);
        }
        let mut first = true;
        while let Some(s) = source {
            write!(f, "{}{s}", if first { "" } else { ": " })?;
            first = false;
            source = s.source();
        }
        Ok(())
    }
}

impl std::error::Error for WgpuError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        Some(&*self.0)
    }
}

/// The same error, not merely an equal one (wgpu errors have no equality).
impl PartialEq for WgpuError {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }
}

/// `Result` with this crate's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;
