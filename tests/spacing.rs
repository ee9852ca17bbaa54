//! Equal arc-length spacing on the CPU (f64 reference and f32 path): every gap is D within
//! 1e-4 D, measured in f64 by adaptive Simpson on the segment cubic built here (not the
//! library's quadrature), on random batches and on a curve of 100 000 spacings; first and end
//! points; f32 against f64; pieces of a cut curve against the whole; bad input.

mod common;

use cardinal_tess::cpu::{self, Window};
use cardinal_tess::{CurveBatch, Dims, Ends, Error, TessellateOptions, Tessellation};

/// A deterministic generator (64-bit LCG), values in [0, 1).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// A few random curves of `dims` with `ends`, coordinates in [-10, 10], some points close
/// together (short segments beside long ones) and some repeated (zero-length segments).
fn random_batch(rng: &mut Lcg, dims: usize, ends: Ends) -> CurveBatch {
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
    let first = if ends == Ends::Phantom { i as isize } else { i as isize - 1 };
    (0..4).map(|r| at(first + r)).collect()
}

/// The segment's cubic C0 + C1 u + C2 u^2 + C3 u^3: the cardinal formulas for alpha = 0, else
/// the Hermite form with the library's f64 non-uniform tangents.
fn cubic(w: &[Vec<f64>], k: f64, alpha: f64) -> [Vec<f64>; 4] {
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
        cpu::nonuniform_tangents(&win, k, alpha).map(|t| t.to_vec())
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

fn eval(c: &[Vec<f64>; 4], u: f64) -> Vec<f64> {
    (0..c[0].len()).map(|j| c[0][j] + u * (c[1][j] + u * (c[2][j] + u * c[3][j]))).collect()
}

fn derivative(c: &[Vec<f64>; 4], u: f64) -> Vec<f64> {
    (0..c[0].len()).map(|j| c[1][j] + u * (2.0 * c[2][j] + u * 3.0 * c[3][j])).collect()
}

fn speed(c: &[Vec<f64>; 4], u: f64) -> f64 {
    derivative(c, u).iter().map(|v| v * v).sum::<f64>().sqrt()
}

/// The arc length of `c` over [a, b] by adaptive Simpson to about `eps`.
fn arc(c: &[Vec<f64>; 4], a: f64, b: f64, eps: f64) -> f64 {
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
struct Measured {
    worst_gap: f64,
    points: usize,
}

/// Checks curve `c` of `out` against the curve measured here: the first point is P0 (u = 0 of
/// the first segment with length), every gap D within 1e-4 D, an open curve's last gap in
/// (0, D] and its last point the end point, a closed curve's wrap gap in (0, D]; each point is
/// F(u) of its segment and u, and its tangent F'(u).
fn check_curve<T: Into<f64> + Copy>(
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

fn check_batch<T: Into<f64> + Copy>(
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

/// f32 against f64: per curve at most one point more or fewer (a total within rounding of a
/// multiple of D), each segment boundary at most one mark off, and the points themselves
/// within f32 noise where the counts agree.
fn assert_paths_agree(batch: &CurveBatch, f32s: &Tessellation<f32>, f64s: &Tessellation<f64>, spacing: f64) -> usize {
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
                let error = (0..d).map(|j| (f64::from(p.2[j]) - q.2[j]).abs()).fold(0.0, f64::max);
                assert!(error <= 1e-5 * spacing + 4e-6 * extent, "curve {c}: f32 point off by {error:e}");
            }
        }
    }
    differ
}

#[test]
fn every_gap_is_the_spacing_on_random_batches_on_both_paths() {
    let mut rng = Lcg(12);
    let (mut worst32, mut worst64, mut points, mut differ) = (0f64, 0f64, 0, 0);
    for dims in [2, 3, 4] {
        for ends in Ends::ALL {
            for alpha in [0.0, 0.5, 1.0] {
                for tension in [0.0, 0.5, 1.0] {
                    let batch = random_batch(&mut rng, dims, ends);
                    let spacing = (0.2 + rng.next()) as f32;
                    let tangents = rng.next() < 0.3;
                    let options = TessellateOptions::DEFAULT
                        .with_tension(tension)
                        .with_alpha(alpha)
                        .with_spacing(spacing)
                        .with_tangents(tangents);
                    let f64s = cpu::reference(&batch, &options).unwrap();
                    let f32s = cpu::tessellate(&batch, &options).unwrap();
                    worst64 = worst64.max(check_batch(&batch, &options, &f64s).worst_gap);
                    let m = check_batch(&batch, &options, &f32s);
                    worst32 = worst32.max(m.worst_gap);
                    points += m.points;
                    differ += assert_paths_agree(&batch, &f32s, &f64s, f64::from(spacing));
                    // The parallel and scalar f32 entry points give the same bits.
                    assert_eq!(cpu::tessellate_parallel(&batch, &options).unwrap(), f32s);
                }
            }
        }
    }
    eprintln!(
        "{points} points; worst |gap - D| / D: f64 {worst64:e}, f32 {worst32:e}; {differ} curves differ by a point"
    );
}

/// A curve about 100 000 spacings long: a wavy ring of 20 000 points about 0.6 apart (about 5
/// marks a segment), centred far from the origin; open and closed.
#[test]
fn a_curve_of_100000_spacings_keeps_every_gap_on_both_paths() {
    for ends in [Ends::Reflect, Ends::Closed] {
        let n = 20_000;
        let points: Vec<[f32; 2]> = (0..n)
            .map(|i| {
                let a = i as f64 / n as f64 * std::f64::consts::TAU;
                let r = 1910.0 + (i as f64 * 0.37).sin() * 0.3;
                [(3000.0 + r * a.cos()) as f32, (-2000.0 + r * a.sin()) as f32]
            })
            .collect();
        let batch = CurveBatch::from_curves([&points], ends).unwrap();
        let spacing = 0.12f32;
        let options = TessellateOptions::DEFAULT.with_spacing(spacing);
        let f64s = cpu::reference(&batch, &options).unwrap();
        let f32s = cpu::tessellate(&batch, &options).unwrap();
        assert!(f32s.len() > 100_000, "{} points", f32s.len());
        let (m64, m32) = (check_batch(&batch, &options, &f64s), check_batch(&batch, &options, &f32s));
        assert_paths_agree(&batch, &f32s, &f64s, f64::from(spacing));
        // What a plain f32 running sum of the (exact) segment lengths would be off by at the end.
        let d = 2;
        let (mut plain, mut exact) = (0f32, 0f64);
        for i in 0..ends.segments(points.len()) {
            let l = arc(&cubic(&window(batch.coords(), d, ends, i), 0.5, 0.0), 0.0, 1.0, 1e-12);
            plain += l as f32;
            exact += l;
        }
        let drift = (f64::from(plain) - exact).abs() / f64::from(spacing);
        eprintln!(
            "{ends}: {} points; worst |gap - D| / D: f64 {:e}, f32 {:e}; a plain f32 sum drifts {drift:e} D",
            f32s.len(),
            m64.worst_gap,
            m32.worst_gap
        );
        assert!(drift > 1e-4, "the two-float sums are needed here");
    }
}

#[test]
fn a_zero_length_curve_gives_only_its_end_point_when_open() {
    let p = [[1.0f32, 2.0]; 3];
    for ends in [Ends::Reflect, Ends::Clamp, Ends::Closed] {
        let batch = CurveBatch::from_curves([&p], ends).unwrap();
        let out = cpu::tessellate(&batch, &TessellateOptions::DEFAULT.with_spacing(0.5)).unwrap();
        assert_eq!(out.len(), usize::from(ends.is_open()), "{ends}");
    }
}

#[test]
fn each_row_reports_its_segment_and_u() {
    // A straight line of unit segments (reflect ends keep its speed 1): mark m at s = 0.3 m is
    // at u = frac(s) of segment floor(s).
    let line: Vec<[f32; 2]> = (0..5).map(|i| [i as f32, 0.0]).collect();
    let batch = CurveBatch::from_curves([&line], Ends::Reflect).unwrap();
    let out = cpu::tessellate(&batch, &TessellateOptions::DEFAULT.with_spacing(0.3)).unwrap();
    assert_eq!(out.len(), 14 + 1);
    // 10 D is 3.0000001 (D is the f32 nearest 0.3): in segment 3, as are 3.3, 3.6 and 3.9.
    assert_eq!(out.segment_samples(), Some(&[4, 3, 3, 4][..]));
    for i in 0..14 {
        let (info, s) = (out.point_info(i).unwrap(), i as f64 * f64::from(0.3f32));
        assert_eq!(info.segment, s.floor() as usize, "point {i}");
        assert!((f64::from(info.u) - s.fract()).abs() < 1e-6, "point {i}: u {}", info.u);
        assert!((f64::from(out.point(i).unwrap()[0]) - s).abs() < 1e-6);
    }
    let last = out.point_info(14).unwrap();
    assert_eq!((last.segment, last.u), (3, 1.0));
    assert_eq!(out.point_u().unwrap().len(), out.len());
}

#[test]
fn prepared_batches_evaluate_the_same_points() {
    let batch = random_batch(&mut Lcg(3), 3, Ends::Closed);
    let options = TessellateOptions::DEFAULT.with_spacing(0.5).with_tangents(true);
    let expected = cpu::tessellate(&batch, &options).unwrap();
    let prepared = cpu::Prepared::new(&batch, &options).unwrap();
    let mut positions = vec![0.0; prepared.point_count() * 3];
    let mut tangents = positions.clone();
    prepared.evaluate_into(&mut positions, Some(&mut tangents), true).unwrap();
    assert_eq!(positions, expected.positions());
    assert_eq!(Some(&tangents[..]), expected.tangents());
}

/// The window points of a whole curve cut into phantom pieces of about `size` segments, each
/// tessellated from where the previous one ended, give the whole curve's output bit for bit.
#[test]
fn pieces_of_a_curve_give_the_whole_curves_points() {
    let mut rng = Lcg(99);
    for ends in Ends::ALL {
        let points: Vec<[f32; 3]> =
            (0..300).map(|_| [rng.next() as f32 * 10.0, rng.next() as f32 * 10.0, rng.next() as f32]).collect();
        let batch = CurveBatch::from_curves([&points], ends).unwrap();
        let options = TessellateOptions::DEFAULT.with_alpha(0.5).with_spacing(0.7).with_tangents(true);
        let whole = cpu::tessellate(&batch, &options).unwrap();
        let windows: Vec<f32> = cardinal_tess::internals::layout::windows(&batch);
        let segments = ends.segments(points.len());
        let (mut positions, mut tangents, mut us, mut start) = (Vec::new(), Vec::new(), Vec::new(), None);
        let mut first = 0;
        for size in [1, 7, 50, 1, 3].into_iter().cycle() {
            let last = (first + size).min(segments);
            let mut piece = CurveBatch::new(Dims::D3);
            piece.push_window_piece(&windows[first * 3..(last + 3) * 3]).unwrap();
            let (mut out, end) = cpu::tessellate_spacing_piece(&piece, &options, start).unwrap();
            // A piece's end point is the next one's first; a closed curve's last is P0 again.
            if last < segments || !ends.is_open() {
                out.drop_last_point();
            }
            positions.extend_from_slice(out.positions());
            tangents.extend_from_slice(out.tangents().unwrap());
            us.extend_from_slice(out.point_u().unwrap());
            start = Some(end);
            first = last;
            if first == segments {
                break;
            }
        }
        let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&positions), bits(whole.positions()), "{ends}");
        assert_eq!(bits(&tangents), bits(whole.tangents().unwrap()), "{ends}");
        assert_eq!(bits(&us), bits(whole.point_u().unwrap()), "{ends}");
    }
}

#[test]
fn bad_spacings_are_errors() {
    let batch = CurveBatch::from_curves([&common::GOLDEN_POINTS], Ends::Reflect).unwrap();
    for bad in [0.0, -1.0, f32::NAN, f32::INFINITY, -0.0] {
        let options = TessellateOptions::DEFAULT.with_spacing(bad);
        assert!(matches!(options.validate(), Err(Error::InvalidSpacing(_))), "{bad}");
        assert!(matches!(cpu::tessellate(&batch, &options), Err(Error::InvalidSpacing(_))), "{bad}");
        assert!(matches!(cpu::reference(&batch, &options), Err(Error::InvalidSpacing(_))), "{bad}");
        assert!(cpu::Prepared::new(&batch, &options).is_err());
    }
    let both = TessellateOptions::DEFAULT.with_spacing(0.1).with_tolerance(0.1);
    assert_eq!(cpu::tessellate(&batch, &both), Err(Error::ToleranceWithSpacing));
}

#[test]
fn too_many_points_are_refused_before_anything_is_made() {
    let far = [[0.0f32, 0.0], [1e6, 0.0], [2e6, 1.0]];
    let batch = CurveBatch::from_curves([&far[..], &common::GOLDEN_POINTS[..]], Ends::Reflect).unwrap();
    for spacing in [1e-3, f32::MIN_POSITIVE, 1e-45] {
        let options = TessellateOptions::DEFAULT.with_spacing(spacing);
        let error = cpu::tessellate(&batch, &options).unwrap_err();
        assert!(matches!(error, Error::TooManySpacingPoints { curve: 0, max: 16_777_216, .. }), "{error}");
        assert!(matches!(cpu::reference(&batch, &options), Err(Error::TooManySpacingPoints { .. })));
    }
    // A spacing the cap allows is fine: about 2e6 long at 1e3 is some 2000 points.
    let out = cpu::tessellate(&batch, &TessellateOptions::DEFAULT.with_spacing(1e3)).unwrap();
    assert!((2000..2100).contains(&out.curve_offsets()[1]));
}

#[test]
fn the_gpu_layout_refuses_spacing_for_now() {
    let batch = CurveBatch::from_curves([&common::GOLDEN_POINTS], Ends::Reflect).unwrap();
    let options = TessellateOptions::DEFAULT.with_spacing(0.5);
    let layout = cardinal_tess::internals::layout::Layout::new(&batch, &options);
    assert_eq!(layout.unwrap_err(), Error::NotOnGpu("equal arc-length spacing"));
    // The Bézier form is the same in every mode.
    assert_eq!(
        cardinal_tess::bezier::to_bezier(&batch, &options).unwrap(),
        cardinal_tess::bezier::to_bezier(&batch, &TessellateOptions::DEFAULT).unwrap()
    );
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn the_gpu_refuses_spacing_with_not_on_gpu() {
    let mut gpu = common::gpu();
    let batch = CurveBatch::from_curves([&common::GOLDEN_POINTS], Ends::Reflect).unwrap();
    let error = gpu.tessellate(&batch, &TessellateOptions::DEFAULT.with_spacing(0.5)).unwrap_err();
    assert_eq!(error, Error::NotOnGpu("equal arc-length spacing"));
}
