//! Tolerance mode (adaptive sampling) on the CPU and the GPU: the bound holds against the true curve measured
//! in f64 independently of the library, the counts are the least that guarantee it (within one),
//! rows carry each segment's own u, endpoints are exact, and bad tolerances are refused.

use cardinal_tess::cpu;
use cardinal_tess::internals::{Window, tolerance_samples, tolerance_scale};
use cardinal_tess::{CurveBatch, Dims, Ends, Error, TessellateOptions, Tessellation};

/// A deterministic generator (64-bit LCG), values in [0, 1).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// A few random curves of `dims`, each with `ends`, coordinates in [-10, 10], some points close
/// together (short segments next to long ones make the counts vary).
fn random_batch(rng: &mut Lcg, dims: usize, ends: Ends) -> CurveBatch {
    let mut batch = CurveBatch::new(Dims::from_count(dims).unwrap());
    for _ in 0..4 {
        let n = ends.min_points() + (rng.next() * 6.0) as usize;
        let mut coords = Vec::new();
        let mut p: Vec<f64> = (0..dims).map(|_| rng.next() * 20.0 - 10.0).collect();
        for _ in 0..n {
            coords.extend(p.iter().map(|&v| v as f32));
            let step = if rng.next() < 0.2 { 0.05 } else { 6.0 };
            for v in &mut p {
                *v = (*v + (rng.next() - 0.5) * step).clamp(-10.0, 10.0);
            }
        }
        batch.push_curve_flat(&coords, ends).unwrap();
    }
    batch
}

/// The window of segment `i` of a curve of `n` points in f64, built here from the end-mode
/// table of the crate docs (not the library's code).
fn window(coords: &[f32], d: usize, ends: Ends, i: usize) -> Vec<Vec<f64>> {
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
    // Segment i runs from P_i to P_i+1 (phantom: from P_i+1, its first point only shapes).
    let first = if ends == Ends::Phantom { i as isize } else { i as isize - 1 };
    (0..4).map(|r| at(first + r)).collect()
}

/// The segment's cubic coefficients C0..C3 (component-wise): the DESIGN formulas for alpha = 0;
/// for alpha > 0 the Hermite form with the library's non-uniform tangents in f64 (the tangents
/// are the library's, the cubic and everything measured from it are not).
fn coefficients(w: &[Vec<f64>], k: f64, alpha: f64) -> [Vec<f64>; 4] {
    let d = w[0].len();
    let (m1, p0, p1, p2) = (&w[0], &w[1], &w[2], &w[3]);
    if alpha == 0.0 {
        let c = |f: &dyn Fn(usize) -> f64| (0..d).map(f).collect::<Vec<_>>();
        return [
            p0.clone(),
            c(&|j| -k * m1[j] + k * p1[j]),
            c(&|j| 2.0 * k * m1[j] + (k - 3.0) * p0[j] + (3.0 - 2.0 * k) * p1[j] - k * p2[j]),
            c(&|j| -k * m1[j] + (2.0 - k) * p0[j] + (k - 2.0) * p1[j] + k * p2[j]),
        ];
    }
    let t = tangents(w, k, alpha);
    let c2 = (0..d).map(|j| 3.0 * (p1[j] - p0[j]) - 2.0 * t[0][j] - t[1][j]).collect();
    let c3 = (0..d).map(|j| 2.0 * (p0[j] - p1[j]) + t[0][j] + t[1][j]).collect();
    [p0.clone(), t[0].clone(), c2, c3]
}

/// The library's f64 non-uniform tangents for a window of any dimension.
fn tangents(w: &[Vec<f64>], k: f64, alpha: f64) -> [Vec<f64>; 2] {
    fn of<const D: usize>(w: &[Vec<f64>], k: f64, alpha: f64) -> [Vec<f64>; 2] {
        let win: Window<f64, D> = std::array::from_fn(|r| std::array::from_fn(|c| w[r][c]));
        cardinal_tess::internals::nonuniform_tangents(&win, k, alpha).map(|t| t.to_vec())
    }
    match w[0].len() {
        2 => of::<2>(w, k, alpha),
        3 => of::<3>(w, k, alpha),
        _ => of::<4>(w, k, alpha),
    }
}

fn eval(c: &[Vec<f64>; 4], u: f64) -> Vec<f64> {
    (0..c[0].len()).map(|j| c[0][j] + u * (c[1][j] + u * (c[2][j] + u * c[3][j]))).collect()
}

/// Distance from `q` to the segment [a, b].
fn to_chord(q: &[f64], a: &[f64], b: &[f64]) -> f64 {
    let ab: Vec<f64> = a.iter().zip(b).map(|(a, b)| b - a).collect();
    let aq: Vec<f64> = a.iter().zip(q).map(|(a, q)| q - a).collect();
    let len2: f64 = ab.iter().map(|v| v * v).sum();
    let s = if len2 > 0.0 { (aq.iter().zip(&ab).map(|(x, y)| x * y).sum::<f64>() / len2).clamp(0.0, 1.0) } else { 0.0 };
    aq.iter().zip(&ab).map(|(x, y)| (x - s * y).powi(2)).sum::<f64>().sqrt()
}

/// The least n with n^2 >= M / (8T), M the largest |F''| from the coefficients (exact in f64
/// up to rounding far below the library's margin).
fn needed(c: &[Vec<f64>; 4], t: f64) -> u32 {
    let norm = |v: Vec<f64>| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let d = c[0].len();
    let m = norm((0..d).map(|j| 2.0 * c[2][j]).collect())
        .max(norm((0..d).map(|j| 2.0 * c[2][j] + 6.0 * c[3][j]).collect()));
    ((m / (8.0 * t)).sqrt().ceil() as u32).clamp(1, 65536)
}

/// Checks every segment of `out` (f32) against the true curve, and returns the worst distance
/// over T and the counts that came out above the least needed.
fn check_batch(batch: &CurveBatch, options: &TessellateOptions, out: &Tessellation<f32>) -> (f64, usize) {
    let (t, k, alpha) = (f64::from(options.tolerance.unwrap()), f64::from(options.tension), f64::from(options.alpha));
    let d = batch.dims().count();
    let (mut worst, mut above) = (0f64, 0);
    for (c, (coords, ends)) in batch.curves().enumerate() {
        let counts = out.curve_segment_samples(c).expect("tolerance mode");
        assert_eq!(counts.len(), ends.segments(coords.len() / d));
        let mut points = out.curve_points(c);
        let point = |v: &[f32]| v.iter().map(|&x| f64::from(x)).collect::<Vec<_>>();
        for (i, &n) in counts.iter().enumerate() {
            let w = window(coords, d, ends, i);
            let coef = coefficients(&w, k, alpha);
            let least = needed(&coef, t);
            assert!(n >= least, "curve {c} segment {i}: {n} samples, {least} needed");
            above += usize::from(n > least);
            assert!(n <= least + 1, "curve {c} segment {i}: {n} samples, only {least} needed");
            let mut emitted = Vec::new();
            for j in 0..n {
                let (segment, u, p) = points.next().expect("a point per sample");
                assert_eq!((segment, u), (i, j as f32 / n as f32), "curve {c}");
                emitted.push((f64::from(u), point(p)));
            }
            // The first sample is the control point itself, bit for bit.
            assert_eq!(emitted[0].1, w[1], "curve {c} segment {i}");
            // The chord to the next segment's first point, P_i+1 (or the end point), closes it.
            if ends.is_open() && i + 1 == counts.len() {
                let (segment, u, p) = points.next().expect("the end point");
                assert_eq!((segment, u), (i, 1.0));
                assert_eq!(point(p), w[2], "an open curve ends on its last point");
            }
            emitted.push((1.0, w[2].clone()));
            for pair in emitted.windows(2) {
                let ((u0, a), (u1, b)) = (&pair[0], &pair[1]);
                for s in 0..=32 {
                    let u = u0 + (u1 - u0) * f64::from(s) / 32.0;
                    worst = worst.max(to_chord(&eval(&coef, u), a, b) - t);
                }
            }
        }
        assert!(points.next().is_none(), "curve {c} has no points beyond its segments");
    }
    (worst, above)
}

/// Every case the bound tests sweep: 2D to 4D, every end mode, alpha 0 / 0.5 / 1 and T from
/// 1e-3 to 1, each with a random batch and tension from `seed`; `check` gets a description.
fn for_each_case(seed: u64, mut check: impl FnMut(CurveBatch, TessellateOptions, String)) {
    let mut rng = Lcg(seed);
    for dims in 2..=4 {
        for ends in Ends::ALL {
            for alpha in [0.0, 0.5, 1.0] {
                for t in [1e-3f32, 1e-2, 0.1, 1.0] {
                    let batch = random_batch(&mut rng, dims, ends);
                    let k = [0.0, 0.5, 1.0, rng.next() as f32][(rng.next() * 4.0) as usize];
                    let options = TessellateOptions::DEFAULT.with_tension(k).with_alpha(alpha).with_tolerance(t);
                    check(batch, options, format!("{dims}D {ends} alpha {alpha} k {k} T {t}"));
                }
            }
        }
    }
}

#[test]
fn the_tolerance_bound_holds_on_random_batches() {
    let (mut segments, mut above) = (0, 0);
    for_each_case(0x70_1e, |batch, options, case| {
        let out = cpu::tessellate(&batch, &options).unwrap();
        let (worst, a) = check_batch(&batch, &options, &out);
        // f32 positions: their rounding on coordinates within 30, and more for the f32
        // non-uniform tangents.
        let noise = if options.alpha == 0.0 { 2e-5 } else { 1e-4 };
        assert!(worst <= noise, "{case}: strays {worst:e} past T");
        segments += out.segment_samples().unwrap().len();
        above += a;
        // The f64 reference has the same layout and u, point for point.
        let reference = cpu::reference(&batch, &options).unwrap();
        assert_eq!(reference.segment_samples(), out.segment_samples());
        assert_eq!(reference.curve_offsets(), out.curve_offsets());
        for i in 0..out.len() {
            assert_eq!(reference.point_info(i), out.point_info(i));
        }
    });
    // The margin is tiny: a count one above the least needed is rare.
    eprintln!("{above} of {segments} counts one above the least needed");
    assert!(above * 50 < segments, "{above} of {segments} counts are one above the least needed");
}

#[test]
fn f32_counts_are_never_below_f64_counts() {
    // The library counts in f32 (what a shader can mirror); the same function in f64 is all
    // but exact, and the f32 margin must keep every count at or above it.
    let mut rng = Lcg(0xc0_47);
    let (mut total, mut differ) = (0, 0);
    for _ in 0..20_000 {
        let k = rng.next() as f32;
        let alpha = [0.0, 0.5, 1.0][(rng.next() * 3.0) as usize];
        let scale = 10f64.powf(rng.next() * 12.0 - 6.0);
        let w: Window<f32, 3> = std::array::from_fn(|_| std::array::from_fn(|_| ((rng.next() - 0.5) * scale) as f32));
        let t = (10f64.powf(rng.next() * 8.0 - 6.0) * scale) as f32;
        let (n32, _) = tolerance_samples(&w, k, alpha, tolerance_scale(t));
        let w64: Window<f64, 3> = w.map(|p| p.map(f64::from));
        let (n64, _) = tolerance_samples(&w64, f64::from(k), f64::from(alpha), 1.0 / (8.0 * f64::from(t)));
        assert!(n32 >= n64, "{w:?} k {k} alpha {alpha} T {t}: f32 {n32} < f64 {n64}");
        total += 1;
        differ += usize::from(n32 != n64);
    }
    eprintln!("{differ} of {total} f32 counts differ from f64 (all above)");
}

#[test]
fn bad_tolerances_are_refused() {
    let batch = crate::common::golden_batch(Ends::Reflect);
    for t in [0.0, -1.0, f32::NAN, f32::INFINITY, -0.0] {
        let options = TessellateOptions::DEFAULT.with_tolerance(t);
        assert!(matches!(options.validate(), Err(Error::InvalidTolerance(_))), "{t}");
        assert!(matches!(cpu::tessellate(&batch, &options), Err(Error::InvalidTolerance(_))), "{t}");
    }
}

#[test]
fn a_tiny_tolerance_clamps_and_says_how_many_segments() {
    let batch = crate::common::golden_batch(Ends::Reflect);
    let out = cpu::tessellate(&batch, &TessellateOptions::DEFAULT.with_tolerance(1e-12)).unwrap();
    assert_eq!(out.clamped_segments(), 3);
    assert_eq!(out.segment_samples(), Some(&[65536, 65536, 65536][..]));
    assert_eq!(out.len(), 3 * 65536 + 1);
    let fine = cpu::tessellate(&batch, &TessellateOptions::DEFAULT.with_tolerance(0.01)).unwrap();
    assert_eq!(fine.clamped_segments(), 0);
}

#[test]
fn straight_evenly_spaced_segments_need_one_sample() {
    // Down to tolerances near f32 rounding: below it the count's rounding margin (8 eps of the
    // terms) alone asks for more.
    let line = [[0.0f32, 0.0], [1.0, 1.0], [2.0, 2.0], [3.0, 3.0]];
    let batch = CurveBatch::from_curves([line], Ends::Reflect).unwrap();
    let out = cpu::tessellate(&batch, &TessellateOptions::DEFAULT.with_tolerance(1e-4)).unwrap();
    assert_eq!(out.segment_samples(), Some(&[1, 1, 1][..]));
    assert_eq!(out.len(), 4);
}

#[test]
fn tangents_and_uniform_mode_are_unchanged_by_the_option() {
    let batch = crate::common::golden_batch(Ends::Reflect);
    let options = TessellateOptions::DEFAULT.with_tolerance(0.05).with_tangents(true);
    let out = cpu::tessellate(&batch, &options).unwrap();
    let n = out.segment_samples().unwrap().to_vec();
    // Every point and tangent is what uniform mode gives at that segment's n and j.
    for (i, &ni) in n.iter().enumerate() {
        let uniform =
            cpu::tessellate(&batch, &TessellateOptions::DEFAULT.with_samples(ni).with_tangents(true)).unwrap();
        let first = out.curve_points(0).position(|(s, _, _)| s == i).unwrap();
        for j in 0..ni as usize {
            let (a, b) = (first + j, i * ni as usize + j);
            assert_eq!(out.point(a), uniform.point(b), "segment {i} j {j}");
            assert_eq!(out.tangent(a), uniform.tangent(b), "segment {i} j {j}");
        }
    }
    assert!(cpu::tessellate(&batch, &TessellateOptions::DEFAULT).unwrap().segment_samples().is_none());
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn the_tolerance_bound_holds_on_the_gpu_too() {
    let mut gpu = crate::common::gpu();
    for_each_case(0x9e_70, |batch, options, case| {
        let out = gpu.tessellate(&batch, &options).unwrap();
        let (worst, _) = check_batch(&batch, &options, &out);
        let noise = if options.alpha == 0.0 { 2e-5 } else { 1e-4 };
        assert!(worst <= noise, "{case}: strays {worst:e} past T");
        // alpha = 0: the CPU f32 path's bits (alpha > 0 takes the GPU's own pow).
        if options.alpha == 0.0 {
            let cpu = cpu::tessellate(&batch, &options).unwrap();
            let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(out.positions()), bits(cpu.positions()), "{case}");
        }
    });
}

/// Counts follow the curve's own scale: a batch scaled by a power of two with its tolerance
/// gets the same counts (every operation of the count scales exactly), from 2^-100 to 2^96,
/// on the f32 path and the f64 reference; and the curve of extent 3e-25 at T = 1e-28
/// keeps its bound (it was one sample a segment, 105 times T off).
#[test]
fn counts_are_the_same_at_every_scale() {
    let mut rng = Lcg(0x5ca1e);
    for dims in 2..=4 {
        for ends in Ends::ALL {
            let batch = random_batch(&mut rng, dims, ends);
            let options = TessellateOptions::DEFAULT.with_tolerance(0.01);
            let want = cpu::tessellate(&batch, &options).unwrap();
            for exponent in [-100, -84, -60, -20, 20, 60, 96] {
                let (scaled, t) = scaled_by(&batch, exponent, 0.01);
                let options = options.with_tolerance(t);
                let got = cpu::tessellate(&scaled, &options).unwrap();
                let what = format!("{dims}D {ends} 2^{exponent}");
                assert_eq!(got.segment_samples(), want.segment_samples(), "{what}");
                let reference = cpu::reference(&scaled, &options).unwrap();
                assert_eq!(reference.segment_samples(), want.segment_samples(), "{what}: f64");
            }
        }
    }
    let tiny = [[0.0f32, 0.0], [1e-25, 1e-25], [2e-25, 0.0], [3e-25, 1e-25]];
    let batch = CurveBatch::from_curves([tiny], Ends::Reflect).unwrap();
    let options = TessellateOptions::DEFAULT.with_tolerance(1e-28);
    let out = cpu::tessellate(&batch, &options).unwrap();
    assert!(out.len() > 60, "{} points", out.len());
    let (worst, _) = check_batch(&batch, &options, &out);
    assert!(worst <= 1e-3 * 1e-28, "strays {worst:e} past T");
}

/// `batch` with every coordinate, and `t`, times 2^exponent (exact in f32).
pub(crate) fn scaled_by(batch: &CurveBatch, exponent: i32, t: f32) -> (CurveBatch, f32) {
    let factor = 2f32.powi(exponent);
    let mut scaled = CurveBatch::new(batch.dims());
    for c in 0..batch.len() {
        let (start, end) = (batch.offsets()[c] * batch.dims().count(), batch.offsets()[c + 1] * batch.dims().count());
        let coords: Vec<f32> = batch.coords()[start..end].iter().map(|v| v * factor).collect();
        scaled.push_curve_flat(&coords, batch.ends()[c]).unwrap();
    }
    (scaled, t * factor)
}
