//! Equal arc-length spacing: points every D of arc length along each curve, from its first point.
//!
//! The algorithm, in the steps a GPU port mirrors (each a function here, no recursion):
//!
//! 1. **Arc length per segment** ([`SegmentArc::new`]): L_i = the integral of |F'(u)| over
//!    [0, 1] by 8-point Gauss-Legendre on P equal panels. P starts at 1 and doubles while the
//!    sums on P and 2P panels differ by more than [`refine_tolerance`] of the finer one, up to
//!    [`MAX_PANELS`] (so at most 8 * (1 + 2 + .. + 128) = 2040 speeds per segment); L_i is the
//!    finer sum, added panel by panel left to right.
//! 2. **Prefix sums per curve** ([`LongSum`]): start_0 = 0 (or the carried start of a piece),
//!    start_{i+1} = start_i + L_i, sequentially, in f64 on the f64 path and in two-float
//!    ([`TwoFloat`]) on the f32 path, so a sum over 100 000 spacings keeps about 2^-44 of its
//!    size (a plain f32 sum would lose about 1e-2 D there).
//! 3. **Marks per segment** ([`first_mark`]): mark m is at s = m D (m D exact: [`TwoFloat::mark`]).
//!    Segment i holds the marks with start_i <= m D < start_{i+1}, so its count is
//!    `first_mark(start_{i+1}) - first_mark(start_i)`, where `first_mark(s)` is the least m with
//!    m D >= s by exact comparison. A mark exactly on a boundary belongs to the segment that
//!    starts there. Every mark lands in exactly one segment, and a curve has
//!    `first_mark(total)` marks (mark 0 is its first point); an open curve then adds its end
//!    point (u = 1 of its last segment), a closed one does not (its last gap, back to its first
//!    point, is total - the last mark, in (0, D]).
//! 4. **Inversion per mark** ([`SegmentArc::invert`]): r = m D - start_i in the long sum, rounded
//!    to `T` (r < L_i, so `T` is enough); the panel p holding r (panel sums added left to right,
//!    as in step 1); then u in that panel with g(u) = (sum of panels before p) + GL8 over
//!    [a_p, u] - r = 0 by Newton steps u - g / |F'(u)| inside a bracket [lo, hi] updated by the
//!    sign of g, bisecting whenever a step leaves the bracket or |F'(u)| is 0 (tension 0 has zero
//!    speed at control points); at most [`MAX_STEPS`] steps, stopping when a step moves u by at
//!    most `T::EPSILON` or the bracket is that narrow.
//!
//! The GPU (src/gpu/points/spacing.rs, headless and embedded alike) runs every step in passes
//! that mirror these functions op for op: step 1 per segment (shaders/points/spacing_lengths.wgsl),
//! steps 2 and 3 per curve (spacing_marks.wgsl, `prefix_marks` step for step), step 4 per
//! segment (spacing_evaluate.wgsl), so its prefix sums and marks are the CPU's given the same L_i.
//!
//! Where f32 can differ (the GPU from this f32 path, or the f32 path from the f64 one): L_i by
//! a few ulps (the GPU's sqrt and division need not be correctly rounded, and its compiler may
//! fuse multiply-adds; the f64 path rounds differently), so a mark within a few ulps of L_i of a
//! segment boundary can move to the adjacent segment (one count down, the next one up, the same
//! point within rounding), and a curve's total count can differ by one when its total length is
//! within that much of a multiple of D (the open curve's last gap is then about 0 on one side
//! and about D on the other). The two-float sums themselves are exact on both (the shader keeps
//! them from being reassociated or fused). tests/spacing.rs (f32 against f64) and
//! tests/gpu_spacing.rs (GPU against f32) bound both.
//!
//! Accuracy limits: the f32 path's u has 2^-24 resolution and its L_i about 1e-6 relative error,
//! so gaps stay within 1e-4 D for segments up to roughly 100 D (tests/spacing.rs measures up to
//! about 75 D); at most 128 panels leave about 1e-6 of L_i near a cusp (a kink in |F'|), on
//! either path. Longer segments need a larger spacing, or more points in the curve.

use super::{Real, Window, basis_inputs, cardinal_basis_derivative, hermite_basis_derivative, segment_tangents};
use crate::error::{Error, Result};
use crate::layout::Layout;
use crate::spline::{CurveBatch, Dims, TessellateOptions};

/// The most points a curve may have in spacing mode, 2^24: every mark index m is then exact in
/// f32, and m D exact in two-float. Counted before anything is allocated.
pub const MAX_SPACING_POINTS: u32 = 1 << 24;

/// The most Gauss-Legendre panels a segment's arc length is refined to (a power of two).
pub const MAX_PANELS: usize = 128;

/// The most Newton or bisection steps one inversion takes (bisection alone narrows a panel of
/// 2^-7 to below f64's epsilon in 46).
pub const MAX_STEPS: u32 = 60;

/// The 8-point Gauss-Legendre nodes on [-1, 1] (the positive half; the rest are their negatives).
pub(crate) const GAUSS_NODES: [f64; 4] =
    [0.183_434_642_495_649_8, 0.525_532_409_916_329, 0.796_666_477_413_626_7, 0.960_289_856_497_536_3];
/// Their weights.
pub(crate) const GAUSS_WEIGHTS: [f64; 4] =
    [0.362_683_783_378_362, 0.313_706_645_877_887_3, 0.222_381_034_453_374_5, 0.101_228_536_290_376_3];

/// The float types spacing runs in, with the long sum each uses for prefix sums.
pub trait SpacingReal: Real {
    /// f64 for f64, [`TwoFloat`] for f32.
    type Long: LongSum<Self>;
    /// A constant rounded to this type.
    fn from_f64(v: f64) -> Self;
    /// Rounded to f32 (the u that output reports).
    fn to_f32(self) -> f32;
    /// The relative difference of two refinement levels at which a segment's arc length is
    /// taken as converged: f32 1e-6, f64 1e-12 (see [`refine_tolerance`]).
    const REFINE: f64;
}

impl SpacingReal for f32 {
    type Long = TwoFloat;
    fn from_f64(v: f64) -> Self {
        v as f32
    }
    fn to_f32(self) -> f32 {
        self
    }
    const REFINE: f64 = 1e-6;
}

impl SpacingReal for f64 {
    type Long = f64;
    fn from_f64(v: f64) -> Self {
        v
    }
    fn to_f32(self) -> f32 {
        self as f32
    }
    const REFINE: f64 = 1e-12;
}

/// The relative difference between the sums on P and 2P panels below which refinement stops.
pub fn refine_tolerance<T: SpacingReal>() -> T {
    T::from_f64(T::REFINE)
}

/// A running arc length along a curve: exact enough over 2^24 spacings.
pub trait LongSum<T>: Copy + std::fmt::Debug + PartialEq {
    /// 0.
    const ZERO: Self;
    /// `self + x`.
    fn add(self, x: T) -> Self;
    /// m D, exactly (m < 2^24).
    fn mark(m: u32, d: f32) -> Self;
    /// Whether `self >= other`, exactly.
    fn at_least(self, other: Self) -> bool;
    /// `self - other` rounded to `T`.
    fn minus(self, other: Self) -> T;
    /// The value rounded to `T`.
    fn round(self) -> T;
}

impl LongSum<f64> for f64 {
    const ZERO: Self = 0.0;
    fn add(self, x: f64) -> Self {
        self + x
    }
    /// Exact: m has at most 24 bits and D 24, so their product fits f64's 53.
    fn mark(m: u32, d: f32) -> Self {
        f64::from(m) * f64::from(d)
    }
    fn at_least(self, other: Self) -> bool {
        self >= other
    }
    fn minus(self, other: Self) -> f64 {
        self - other
    }
    fn round(self) -> f64 {
        self
    }
}

/// A double-f32 number hi + lo with |lo| <= ulp(hi) / 2 and hi = the f32 nearest hi + lo
/// (normalized by [`TwoFloat::quick_two_sum`]), so equal values have equal parts and compare
/// lexicographically. Every operation is a plain IEEE f32 addition or subtraction, or (in
/// [`TwoFloat::mark`]) a product of at most 12 by 12 significant bits, which is exact, so a fused
/// multiply-add gives the same bits; a shader must keep the additions as written (no
/// reassociation, no fast-math).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TwoFloat {
    /// The f32 nearest the value.
    pub hi: f32,
    /// The rest.
    pub lo: f32,
}

impl TwoFloat {
    /// a + b exactly, as s + e (Knuth's two-sum, no condition on a and b): six operations.
    pub fn two_sum(a: f32, b: f32) -> TwoFloat {
        let s = a + b;
        let bb = s - a;
        let e = (a - (s - bb)) + (b - bb);
        TwoFloat { hi: s, lo: e }
    }

    /// a + b exactly when |a| >= |b| (or a is 0), normalized: s = fl(a + b), e = b - (s - a).
    pub fn quick_two_sum(a: f32, b: f32) -> TwoFloat {
        let s = a + b;
        TwoFloat { hi: s, lo: b - (s - a) }
    }

    /// `self + b`: two_sum(hi, b), then lo added to its error and renormalized.
    pub fn add_f32(self, b: f32) -> TwoFloat {
        let s = Self::two_sum(self.hi, b);
        Self::quick_two_sum(s.hi, s.lo + self.lo)
    }

    /// `self - other` (the accurate double-f32 subtraction: both parts two-summed).
    pub fn difference(self, other: TwoFloat) -> TwoFloat {
        let s = Self::two_sum(self.hi, -other.hi);
        let t = Self::two_sum(self.lo, -other.lo);
        let u = Self::quick_two_sum(s.hi, s.lo + t.hi);
        Self::quick_two_sum(u.hi, u.lo + t.lo)
    }

    /// m D exactly for m < 2^24: m split into its top and bottom 12 bits, D into its top 12
    /// significant bits (the low 12 of its 23 stored mantissa bits cleared) and the rest, so each
    /// of the four partial products has at most 24 significant bits and is exact; they are then
    /// summed largest first.
    pub fn mark(m: u32, d: f32) -> TwoFloat {
        let (mh, ml) = ((m & !0xfff) as f32, (m & 0xfff) as f32);
        let dh = f32::from_bits(d.to_bits() & !0xfff);
        let dl = d - dh;
        Self::two_sum(mh * dh, mh * dl).add_f32(ml * dh).add_f32(ml * dl)
    }

    /// `self >= other`, exactly (both normalized).
    pub fn at_least(self, other: TwoFloat) -> bool {
        self.hi > other.hi || (self.hi == other.hi && self.lo >= other.lo)
    }

    /// hi + lo rounded to f32.
    pub fn to_f32(self) -> f32 {
        self.hi + self.lo
    }
}

impl LongSum<f32> for TwoFloat {
    const ZERO: Self = TwoFloat { hi: 0.0, lo: 0.0 };
    fn add(self, x: f32) -> Self {
        self.add_f32(x)
    }
    fn mark(m: u32, d: f32) -> Self {
        TwoFloat::mark(m, d)
    }
    fn at_least(self, other: Self) -> bool {
        TwoFloat::at_least(self, other)
    }
    fn minus(self, other: Self) -> f32 {
        self.difference(other).to_f32()
    }
    fn round(self) -> f32 {
        self.to_f32()
    }
}

/// The least m with m D >= s (s >= 0, s / D below [`MAX_SPACING_POINTS`]): the estimate
/// s / D in `T` truncated, then moved down while mark m - 1 is still >= s and up while mark m
/// is below s, by exact comparisons of [`LongSum::mark`] with s (a few steps: the estimate's
/// relative error is a few ulps, so below 2^24 it is off by a few units at most).
pub fn first_mark<T: SpacingReal>(s: T::Long, d: f32) -> u32 {
    let estimate = s.round() / T::from(d);
    // Truncated toward 0 (and kept in 0..=2^24, NaN as 0), as a shader's u32() does.
    let top = T::from(MAX_SPACING_POINTS as f32);
    let mut m = if estimate > T::default() { truncate(if estimate < top { estimate } else { top }) } else { 0 };
    while m > 0 && T::Long::mark(m - 1, d).at_least(s) {
        m -= 1;
    }
    while !T::Long::mark(m, d).at_least(s) {
        m += 1;
    }
    m
}

/// A value in [0, 2^24] truncated to an integer (through f32, exact below 2^24).
fn truncate<T: SpacingReal>(v: T) -> u32 {
    v.to_f32() as u32
}

/// |v|, scaled by 2^-64 (2^64) when its largest component is above 2^60 (below 2^-60) so that
/// the squares neither overflow nor underflow f32; the products by powers of two are exact.
fn length<T: Real, const D: usize>(v: &[T; D]) -> T {
    let m = v.iter().fold(T::default(), |m, &c| m.max(c.abs()));
    let (big, small) = (T::from((1u64 << 60) as f32), T::from(1.0 / (1u64 << 60) as f32));
    let (scale, back) = if m > big {
        (T::from(1.0 / 18446744073709551616.0), T::from(18446744073709551616.0))
    } else if m < small && m > T::default() {
        (T::from(18446744073709551616.0), T::from(1.0 / 18446744073709551616.0))
    } else {
        (T::from(1.0), T::from(1.0))
    };
    let squared = v.iter().fold(T::default(), |s, &c| s + (c * scale) * (c * scale));
    squared.sqrt() * back
}

/// The basis inputs with P_i taken from their points: the derivative weights of the points sum
/// to 0 (the cardinal basis' four, the Hermite basis' h00 and h01), so F' is the same sum over
/// the differences, which keeps |F'| free of the rounding of |P_i| (far from the origin that
/// would add a speed of about |P_i| eps everywhere, and length to a straight or still segment).
fn relative_inputs<T: Real, const D: usize>(mut inputs: Window<T, D>, origin: [T; D], alpha: T) -> Window<T, D> {
    let rows: &[usize] = if alpha == T::default() { &[0, 1, 2, 3] } else { &[0, 2] };
    for &r in rows {
        for c in 0..D {
            inputs[r][c] = inputs[r][c] - origin[c];
        }
    }
    inputs
}

/// One segment's arc-length function: its window, tangents and refined panel count.
pub struct SegmentArc<T, const D: usize> {
    inputs: Window<T, D>,
    alpha: T,
    k: T,
    panels: usize,
    /// L_i: the panel sums added left to right.
    length: T,
}

impl<T: SpacingReal, const D: usize> SegmentArc<T, D> {
    /// Step 1: the segment of window `w` with its panels refined (see the module docs).
    pub fn new(w: &Window<T, D>, k: T, alpha: T) -> Self {
        let t = segment_tangents(w, k, alpha);
        let inputs = relative_inputs(basis_inputs(w, &t, alpha), w[1], alpha);
        let mut arc = SegmentArc { inputs, alpha, k, panels: 1, length: T::default() };
        let tolerance = refine_tolerance::<T>();
        let mut coarse = arc.sum_panels(1);
        loop {
            let fine = arc.sum_panels(arc.panels * 2);
            arc.panels *= 2;
            arc.length = fine;
            if arc.panels >= MAX_PANELS || (fine - coarse).abs() <= tolerance * fine {
                return arc;
            }
            coarse = fine;
        }
    }

    /// L_i.
    pub fn length(&self) -> T {
        self.length
    }

    /// Panels the arc length was refined to.
    pub fn panels(&self) -> usize {
        self.panels
    }

    /// |F'(u)|, from the inputs relative to P_i.
    pub fn speed(&self, u: T) -> T {
        let basis =
            if self.alpha == T::default() { cardinal_basis_derivative(u, self.k) } else { hermite_basis_derivative(u) };
        length(&super::weighted_inputs(&self.inputs, basis))
    }

    /// GL8 over [a, b]: the nodes in the order of `GAUSS_NODES`, at - then + each.
    fn gauss(&self, a: T, b: T) -> T {
        let half = (b - a) * T::from(0.5);
        let mid = (a + b) * T::from(0.5);
        let mut sum = T::default();
        for (&x, &w) in GAUSS_NODES.iter().zip(&GAUSS_WEIGHTS) {
            let (x, w) = (T::from_f64(x), T::from_f64(w));
            sum = sum + w * (self.speed(mid - half * x) + self.speed(mid + half * x));
        }
        sum * half
    }

    /// Panel p of `panels`: [p / panels, (p + 1) / panels].
    fn panel(&self, p: usize, panels: usize) -> (T, T) {
        let n = T::from(panels as f32);
        (T::from(p as f32) / n, T::from((p + 1) as f32) / n)
    }

    /// The GL8 sums of `panels` equal panels, added left to right.
    fn sum_panels(&self, panels: usize) -> T {
        (0..panels).fold(T::default(), |s, p| {
            let (a, b) = self.panel(p, panels);
            s + self.gauss(a, b)
        })
    }

    /// Step 4: the u in [0, 1] at arc length `r` from the segment's start (0 for r <= 0).
    pub fn invert(&self, r: T) -> T {
        let zero = T::default();
        if r <= zero {
            return zero;
        }
        // The panel holding r: the sums before it, added as in `sum_panels`.
        let (mut before, mut p, mut q) = (zero, 0, zero);
        while p < self.panels {
            q = {
                let (a, b) = self.panel(p, self.panels);
                self.gauss(a, b)
            };
            if before + q > r || p + 1 == self.panels {
                break;
            }
            before = before + q;
            p += 1;
        }
        let (a, b) = self.panel(p, self.panels);
        let (mut lo, mut hi) = (a, b);
        let mut u = if q > zero { a + (b - a) * ((r - before) / q) } else { a };
        if !(u > lo && u < hi) {
            u = (lo + hi) * T::from(0.5);
        }
        for _ in 0..MAX_STEPS {
            let g = before + self.gauss(a, u) - r;
            if g == zero {
                break;
            }
            if g < zero {
                lo = u
            } else {
                hi = u
            }
            let speed = self.speed(u);
            let newton = u - g / speed;
            let next = if speed > zero && newton > lo && newton < hi { newton } else { (lo + hi) * T::from(0.5) };
            let step = (next - u).abs();
            u = next;
            if step <= T::EPSILON || hi - lo <= T::EPSILON {
                break;
            }
        }
        u
    }
}

/// Steps 2 and 3 for one curve from its segments' arc lengths L_i (step 1's, from the CPU or the
/// GPU): every start_i and the curve's end (`starts`, one more than the lengths), and
/// `first_mark` of each (so segment i has `firsts[i + 1] - firsts[i]` marks). A curve whose
/// marks would pass [`MAX_SPACING_POINTS`] (or whose length overflowed) is refused before
/// anything is made; `curve` names it.
pub(crate) fn prefix_marks<T: SpacingReal>(
    lengths: impl ExactSizeIterator<Item = T>,
    start: T::Long,
    d: f32,
    curve: usize,
) -> Result<(Vec<T::Long>, Vec<u32>)> {
    let mut starts = Vec::with_capacity(lengths.len() + 1);
    starts.push(start);
    for (i, length) in lengths.enumerate() {
        starts.push(starts[i].add(length));
    }
    let end = starts[starts.len() - 1];
    // Counted before any point is made: refused past the cap (or an overflowed length).
    let limit = T::from((MAX_SPACING_POINTS - 2) as f32);
    // Written so that NaN (an overflowed length) is refused too.
    let fits = end.round() / T::from(d) < limit;
    if !fits {
        return Err(Error::TooManySpacingPoints { curve, spacing: d, max: MAX_SPACING_POINTS });
    }
    let firsts = starts.iter().map(|&s| first_mark::<T>(s, d)).collect();
    Ok((starts, firsts))
}

/// One curve's spacing: the marks of each segment and every output point's u (its end point's,
/// u = 1, after the last segment's when `open`), and the curve's arc length at its end.
pub struct CurveMarks<T: SpacingReal> {
    /// Marks per segment.
    pub counts: Vec<u32>,
    /// The u of every output point, in order.
    pub u: Vec<T>,
    /// The arc length at the curve's end (start + its segments' L_i).
    pub end: T::Long,
}

/// Steps 1 to 4 for one curve of `window` (`D` per point, segment i reading window points
/// i..i + 4), `segments` segments, starting at arc length `start`. `curve` names it in errors.
pub fn curve_marks<T: SpacingReal, const D: usize>(
    window: &[T],
    segments: usize,
    (k, alpha, d): (T, T, f32),
    open: bool,
    start: T::Long,
    curve: usize,
) -> Result<CurveMarks<T>> {
    let arc = |i: usize| {
        let w: Window<T, D> = std::array::from_fn(|r| std::array::from_fn(|c| window[(i + r) * D + c]));
        SegmentArc::<T, D>::new(&w, k, alpha)
    };
    // Steps 1 to 3.
    let (starts, firsts) = prefix_marks::<T>((0..segments).map(|i| arc(i).length()), start, d, curve)?;
    let end = starts[segments];
    // Step 4.
    let mut counts = Vec::with_capacity(segments);
    let mut u = Vec::with_capacity((firsts[segments] - firsts[0]) as usize + usize::from(open));
    for i in 0..segments {
        let count = firsts[i + 1] - firsts[i];
        counts.push(count);
        if count > 0 {
            let segment = arc(i);
            u.extend((firsts[i]..firsts[i + 1]).map(|m| segment.invert(T::Long::mark(m, d).minus(starts[i]))));
        }
    }
    if open {
        u.push(T::from(1.0));
    }
    Ok(CurveMarks { counts, u, end })
}

/// The spacing-mode layout of `batch` in `T` from its windows (in `T`, curve after curve): each
/// segment's marks as its count, every output point's u, and the arc length at the end of the
/// last curve. The first curve starts at `start` (a piece of a longer curve), the others at 0.
pub(crate) fn layout<T: SpacingReal>(
    batch: &CurveBatch,
    options: &TessellateOptions,
    windows: &[T],
    start: Option<T::Long>,
) -> Result<(Layout, Vec<T>, T::Long)> {
    let d = options.spacing.expect("spacing mode");
    match batch.dims() {
        Dims::D2 => layout_in::<T, 2>(batch, options, d, windows, start),
        Dims::D3 => layout_in::<T, 3>(batch, options, d, windows, start),
        Dims::D4 => layout_in::<T, 4>(batch, options, d, windows, start),
    }
}

fn layout_in<T: SpacingReal, const D: usize>(
    batch: &CurveBatch,
    options: &TessellateOptions,
    d: f32,
    windows: &[T],
    start: Option<T::Long>,
) -> Result<(Layout, Vec<T>, T::Long)> {
    let shape = (T::from(options.tension), T::from(options.alpha), d);
    let starts = crate::layout::window_starts(batch.offsets(), batch.ends());
    let (mut counts, mut u, mut end) = (Vec::new(), Vec::new(), T::Long::ZERO);
    for (c, &ends) in batch.ends().iter().enumerate() {
        let window = &windows[starts[c] * D..starts[c + 1] * D];
        let segments = ends.segments(batch.offsets()[c + 1] - batch.offsets()[c]);
        let from = if c == 0 { start.unwrap_or(T::Long::ZERO) } else { T::Long::ZERO };
        let marks = curve_marks::<T, D>(window, segments, shape, ends.is_open(), from, c)?;
        counts.extend_from_slice(&marks.counts);
        u.extend_from_slice(&marks.u);
        end = marks.end;
    }
    let layout = Layout::with_counts(batch, 1, Some(counts), 0)?;
    Ok((layout, u, end))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_float_marks_are_exact() {
        for &d in &[0.1f32, 1.0, 3.3333333, 1e-20, 7.5e25, 0.7] {
            for &m in &[0u32, 1, 2, 4095, 4096, 4097, 123_456, (1 << 24) - 1] {
                let got = TwoFloat::mark(m, d);
                let exact = f64::from(m) * f64::from(d);
                assert_eq!(f64::from(got.hi) + f64::from(got.lo), exact, "{m} * {d}");
                assert_eq!(got.hi, exact as f32, "normalized");
            }
        }
    }

    #[test]
    fn two_float_sums_keep_long_sums() {
        let (mut long, mut exact) = (TwoFloat::ZERO, 0f64);
        for i in 0..200_000u32 {
            let x = 0.1f32 + (i % 7) as f32 * 0.013;
            long = long.add_f32(x);
            exact += f64::from(x);
        }
        let got = f64::from(long.hi) + f64::from(long.lo);
        assert!((got - exact).abs() <= exact * 1e-12, "{got} vs {exact}");
    }

    #[test]
    fn first_mark_is_the_least_mark_at_or_after() {
        let d = 0.3f32;
        for s in [0.0f64, 0.3, 0.2999, 0.30001, 1234.5678, 3e6] {
            let long = TwoFloat::two_sum(s as f32, (s - f64::from(s as f32)) as f32);
            let m = first_mark::<f32>(long, d);
            assert!(TwoFloat::mark(m, d).at_least(long));
            assert!(m == 0 || !TwoFloat::mark(m - 1, d).at_least(long));
            let m64 = first_mark::<f64>(s, d);
            assert!(f64::from(m64) * f64::from(d) >= s && (m64 == 0 || f64::from(m64 - 1) * f64::from(d) < s));
        }
    }
}
