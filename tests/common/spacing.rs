//! Spacing mode's checks, shared by tests/spacing.rs and tests/gpu_spacing.rs: every gap
//! measured in f64 by adaptive Simpson on the segment cubic built here (not the library's
//! quadrature).

use cardinal_tess::internals::Window;
use cardinal_tess::{CurveBatch, Dims, Ends, TessellateOptions, Tessellation};

/// A deterministic generator (64-bit LCG), values in [0, 1).
pub struct Lcg(pub u64);
impl Lcg {
    pub fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// A few random curves of `dims` with `ends`, coordinates in [-10, 10], some points close
/// together (short segments beside long ones) and some repeated (zero-length segments).
pub fn random_batch(rng: &mut Lcg, dims: usize, ends: Ends) -> CurveBatch {
    let mut batch = CurveBatch::new(Dims::from_count(dims).unwrap());
    for _ in 0..3 {
        let n = ends.min_points() + (rng.next() * 6.0) as usize;
        let mut coords = Vec::new();
        let mut p: Vec<f64> = (0..dims).map(|_| rng.next() * 20.0 - 10.0).collect();
        for _ in 0..n {
            coords.extend(p.iter().map(|&v| v as f32));
            let step = match rng.next() {
                r if r < 0.1 => 0.0,
                r if r < 0.3 => 0.05,
                _ => 6.0,
            };
            for v in &mut p {
                *v = (*v + (rng.next() - 0.5) * step).clamp(-10.0, 10.0);
            }
        }
        batch.push_curve_flat(&coords, ends).unwrap();
    }
    batch
}

/// Window point j (from -1) of a curve of `n` points, from the end-mode table of the crate docs.
pub fn window(coords: &[f32], d: usize, ends: Ends, i: usize) -> Vec<Vec<f64>> {
    let n = coords.len() / d;
    let p = |j: usize| -> Vec<f64> { coords[j * d..(j + 1) * d].iter().map(|&v| f64::from(v)).collect() };
    let at = |j: isize| -> Vec<f64> {
        match ends {
            Ends::Closed => p(j.rem_euclid(n as isize) as usize),
            Ends::Reflect if j < 0 => p(0).iter().zip(p(1)).map(|(a, b)| 2.0 * a - b).collect(),
            Ends::Reflect if j >= n as isize => p(n - 1).iter().zip(p(n - 2)).map(|(a, b)| 2.0 * a - b).collect(),
            Ends::Clamp => p(j.clamp(0, n as isize - 1) as usize),
            _ => p(j as usize),
        }
    };
    let first = if ends == Ends::Phantom { i as isize } else { i as isize - 1 };
    (0..4).map(|r| at(first + r)).collect()
}

/// The segment's cubic C0 + C1 u + C2 u^2 + C3 u^3: the cardinal formulas for alpha = 0, else
/// the Hermite form with the library's f64 non-uniform tangents.
pub fn cubic(w: &[Vec<f64>], k: f64, alpha: f64) -> [Vec<f64>; 4] {
    let d = w[0].len();
    let (m1, p0, p1, p2) = (&w[0], &w[1], &w[2], &w[3]);
    let c = |f: &dyn Fn(usize) -> f64| (0..d).map(f).collect::<Vec<_>>();
    if alpha == 0.0 {
        return [
            p0.clone(),
            c(&|j| -k * m1[j] + k * p1[j]),
            c(&|j| 2.0 * k * m1[j] + (k - 3.0) * p0[j] + (3.0 - 2.0 * k) * p1[j] - k * p2[j]),
            c(&|j| -k * m1[j] + (2.0 - k) * p0[j] + (k - 2.0) * p1[j] + k * p2[j]),
        ];
    }
    fn of<const D: usize>(w: &[Vec<f64>], k: f64, alpha: f64) -> [Vec<f64>; 2] {
        let win: Window<f64, D> = std::array::from_fn(|r| std::array::from_fn(|c| w[r][c]));
        cardinal_tess::internals::nonuniform_tangents(&win, k, alpha).map(|t| t.to_vec())
    }
    let t = match d {
        2 => of::<2>(w, k, alpha),
        3 => of::<3>(w, k, alpha),
        _ => of::<4>(w, k, alpha),
    };
    [
        p0.clone(),
        t[0].clone(),
        c(&|j| 3.0 * (p1[j] - p0[j]) - 2.0 * t[0][j] - t[1][j]),
        c(&|j| 2.0 * (p0[j] - p1[j]) + t[0][j] + t[1][j]),
    ]
}

pub fn eval(c: &[Vec<f64>; 4], u: f64) -> Vec<f64> {
    (0..c[0].len()).map(|j| c[0][j] + u * (c[1][j] + u * (c[2][j] + u * c[3][j]))).collect()
}

pub fn derivative(c: &[Vec<f64>; 4], u: f64) -> Vec<f64> {
    (0..c[0].len()).map(|j| c[1][j] + u * (2.0 * c[2][j] + u * 3.0 * c[3][j])).collect()
}

pub fn speed(c: &[Vec<f64>; 4], u: f64) -> f64 {
    derivative(c, u).iter().map(|v| v * v).sum::<f64>().sqrt()
}

/// The arc length of `c` over [a, b] by adaptive Simpson to about `eps`.
pub fn arc(c: &[Vec<f64>; 4], a: f64, b: f64, eps: f64) -> f64 {
    fn step(
        c: &[Vec<f64>; 4],
        (a, fa): (f64, f64),
        (b, fb): (f64, f64),
        fm: f64,
        whole: f64,
        eps: f64,
        depth: u32,
    ) -> f64 {
        let m = 0.5 * (a + b);
        let (lm, rm) = (0.5 * (a + m), 0.5 * (m + b));
        let (flm, frm) = (speed(c, lm), speed(c, rm));
        let left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
        let right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
        if depth == 0 || (left + right - whole).abs() <= 15.0 * eps {
            return left + right + (left + right - whole) / 15.0;
        }
        step(c, (a, fa), (m, fm), flm, left, eps / 2.0, depth - 1)
            + step(c, (m, fm), (b, fb), frm, right, eps / 2.0, depth - 1)
    }
    if b <= a {
        return 0.0;
    }
    let (fa, fb, fm) = (speed(c, a), speed(c, b), speed(c, 0.5 * (a + b)));
    let whole = (b - a) / 6.0 * (fa + 4.0 * fm + fb);
    step(c, (a, fa), (b, fb), fm, whole, eps, 40)
}

/// What [`check_curve`] measured.
#[derive(Default, Debug)]
pub struct Measured {
    pub worst_gap: f64,
    pub points: usize,
}

/// Checks curve `c` of `out` against the curve measured here: the first point is P0 (u = 0 of
/// the first segment with length), every gap D within 1e-4 D, an open curve's last gap in
/// (0, D] and its last point the end point, a closed curve's wrap gap in (0, D]; each point is
/// F(u) of its segment and u, and its tangent F'(u).
pub fn check_curve<T: Into<f64> + Copy>(
    batch: &CurveBatch,
    options: &TessellateOptions,
    out: &Tessellation<T>,
    c: usize,
    measured: &mut Measured,
) {
    let (k, alpha, spacing) = (options.tension as f64, options.alpha as f64, options.spacing.unwrap() as f64);
    let (coords, ends) = (batch.curve(c).unwrap(), batch.ends()[c]);
    let d = batch.dims().count();
    let segments = ends.segments(coords.len() / d);
    let cubics: Vec<_> = (0..segments).map(|i| cubic(&window(coords, d, ends, i), k, alpha)).collect();
    let eps = 1e-9 * spacing;
    let lengths: Vec<f64> = cubics.iter().map(|c| arc(c, 0.0, 1.0, eps)).collect();
    let mut before = vec![0.0];
    for l in &lengths {
        before.push(before.last().unwrap() + l);
    }
    let total = *before.last().unwrap();
    let extent = coords.iter().fold(1.0f64, |m, &v| m.max(f64::from(v).abs()));
    // Arc length from the curve's start of each point.
    let mut at = Vec::new();
    for (i, (segment, u, p)) in out.curve_points(c).enumerate() {
        let u = f64::from(u);
        assert!((0.0..=1.0).contains(&u), "curve {c} point {i}: u {u}");
        let cu = &cubics[segment];
        let expected = eval(cu, u);
        let p: Vec<f64> = p.iter().map(|&v| v.into()).collect();
        let error = p.iter().zip(&expected).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        let slack = 4e-6 * extent + 1e-7 * speed(cu, u);
        assert!(error <= slack, "curve {c} point {i}: F(u) off by {error:e}");
        if let Some(t) = out.tangent(out.curve_offsets()[c] + i) {
            let expected = derivative(cu, u);
            let scale = expected.iter().fold(extent, |m, v| m.max(v.abs()));
            let error = t.iter().zip(&expected).map(|(&a, b)| (a.into() - b).abs()).fold(0.0, f64::max);
            assert!(error <= 1e-5 * scale, "curve {c} point {i}: tangent off by {error:e}");
        }
        at.push(before[segment] + arc(cu, 0.0, u, eps));
    }
    assert!(!at.is_empty() || (total == 0.0 && !ends.is_open()), "curve {c} has points");
    measured.points += at.len();
    if total > 0.0 {
        let first = out.curve_points(c).next().unwrap();
        let p0: Vec<f64> = first.2.iter().map(|&v| v.into()).collect();
        assert_eq!(p0, window(coords, d, ends, 0)[1], "curve {c} starts at its first point");
        assert_eq!(at[0], 0.0, "curve {c}: first point at arc length 0");
    }
    let gaps: Vec<f64> = at.windows(2).map(|w| w[1] - w[0]).collect();
    let (inner, last) = match ends.is_open() {
        true => (&gaps[..gaps.len().saturating_sub(1)], gaps.last().copied()),
        false => (&gaps[..], Some(total - at.last().copied().unwrap_or(0.0))),
    };
    for (g, &gap) in inner.iter().enumerate() {
        let off = (gap - spacing).abs();
        measured.worst_gap = measured.worst_gap.max(off / spacing);
        assert!(off <= 1e-4 * spacing, "curve {c} ({ends}) gap {g}: {gap} vs spacing {spacing} (off {off:e})");
    }
    if let Some(last) = last.filter(|_| total > 0.0) {
        assert!(last > 0.0 && last <= spacing * (1.0 + 1e-4), "curve {c} ({ends}): last gap {last} of {spacing}");
    }
    if ends.is_open() {
        let end: Vec<f64> = out.curve_points(c).last().unwrap().2.iter().map(|&v| v.into()).collect();
        assert_eq!(end, window(coords, d, ends, segments - 1)[2], "curve {c} ends at its end point");
    }
}

pub fn check_batch<T: Into<f64> + Copy>(
    batch: &CurveBatch,
    options: &TessellateOptions,
    out: &Tessellation<T>,
) -> Measured {
    let mut measured = Measured::default();
    for c in 0..batch.len() {
        check_curve(batch, options, out, c, &mut measured);
    }
    measured
}

/// Two paths' f32 (or f64) results of one batch, `a` against `b` (f32 against f64, the GPU
/// against the CPU): per curve at most one point more or fewer (a total within rounding of a
/// multiple of D), each segment boundary at most one mark off, and the points themselves
/// within f32 noise where the counts agree.
pub fn assert_paths_agree<B: Into<f64> + Copy>(
    batch: &CurveBatch,
    f32s: &Tessellation<f32>,
    f64s: &Tessellation<B>,
    spacing: f64,
) -> usize {
    let d = batch.dims().count();
    let mut differ = 0;
    for c in 0..batch.len() {
        let (a, b) = (f32s.curve_segment_samples(c).unwrap(), f64s.curve_segment_samples(c).unwrap());
        let (mut sa, mut sb) = (0i64, 0i64);
        for (x, y) in a.iter().zip(b) {
            sa += i64::from(*x);
            sb += i64::from(*y);
            assert!((sa - sb).abs() <= 1, "curve {c}: marks up to a segment differ by {}", sa - sb);
        }
        let (na, nb) = (f32s.curve_points(c).count(), f64s.curve_points(c).count());
        assert!(na.abs_diff(nb) <= 1, "curve {c}: {na} vs {nb} points");
        differ += usize::from(na != nb);
        if na == nb {
            let extent = batch.curve(c).unwrap().iter().fold(1.0f64, |m, &v| m.max(f64::from(v).abs()));
            for (p, q) in f32s.curve_points(c).zip(f64s.curve_points(c)) {
                let error = (0..d).map(|j| (f64::from(p.2[j]) - q.2[j].into()).abs()).fold(0.0, f64::max);
                assert!(error <= 1e-5 * spacing + 4e-6 * extent, "curve {c}: f32 point off by {error:e}");
            }
        }
    }
    differ
}

/// A curve about 100 000 spacings of [`LONG_RING_SPACING`] long: a wavy ring of 20 000 points
/// about 0.6 apart (about 5 marks a segment), centred far from the origin.
pub fn long_ring() -> Vec<[f32; 2]> {
    let n = 20_000;
    (0..n)
        .map(|i| {
            let a = i as f64 / n as f64 * std::f64::consts::TAU;
            let r = 1910.0 + (i as f64 * 0.37).sin() * 0.3;
            [(3000.0 + r * a.cos()) as f32, (-2000.0 + r * a.sin()) as f32]
        })
        .collect()
}

/// The spacing of [`long_ring`].
pub const LONG_RING_SPACING: f32 = 0.12;
