//! The CPU stroke mesh, measured independently of how it is made: coverage on a fine grid
//! against the distance to a densely sampled f64 curve, outline positions against the true
//! offset, seams, joins and caps, and the options' errors.

use cardinal_tess::stroke::{self, LineCap, LineJoin, StrokeMesh, StrokeOptions};
use cardinal_tess::{CurveBatch, Dims, Ends, Error, TessellateOptions, cpu};

/// A dense f64 polyline of every curve of `batch`, and segments bucketed for distance queries.
struct Reference {
    /// Polyline pieces (a, b).
    pieces: Vec<[[f64; 2]; 2]>,
    cell: f64,
    buckets: std::collections::HashMap<(i64, i64), Vec<usize>>,
}

impl Reference {
    fn new(batch: &CurveBatch, options: &TessellateOptions, cell: f64) -> Self {
        let t = cpu::reference(batch, &options.with_samples(512)).unwrap();
        let mut pieces = Vec::new();
        let offsets = t.curve_offsets();
        for (c, ends) in batch.ends().iter().enumerate() {
            let (start, end) = (offsets[c], offsets[c + 1]);
            let point = |i: usize| [t.positions()[2 * i], t.positions()[2 * i + 1]];
            for i in start..end - 1 {
                pieces.push([point(i), point(i + 1)]);
            }
            if *ends == Ends::Closed {
                pieces.push([point(end - 1), point(start)]);
            }
        }
        let mut buckets: std::collections::HashMap<(i64, i64), Vec<usize>> = Default::default();
        for (i, [a, b]) in pieces.iter().enumerate() {
            let key = (((a[0] + b[0]) * 0.5 / cell).floor() as i64, ((a[1] + b[1]) * 0.5 / cell).floor() as i64);
            buckets.entry(key).or_default().push(i);
        }
        Reference { pieces, cell, buckets }
    }

    /// Distance from `p` to the curve, exact for distances below the cell size.
    fn distance(&self, p: [f64; 2]) -> f64 {
        let (cx, cy) = ((p[0] / self.cell).floor() as i64, (p[1] / self.cell).floor() as i64);
        let mut best = f64::INFINITY;
        for dx in -1..=1 {
            for dy in -1..=1 {
                for &i in self.buckets.get(&(cx + dx, cy + dy)).into_iter().flatten() {
                    best = best.min(segment_distance(p, self.pieces[i]));
                }
            }
        }
        best
    }
}

fn segment_distance(p: [f64; 2], [a, b]: [[f64; 2]; 2]) -> f64 {
    let (ab, ap) = ([b[0] - a[0], b[1] - a[1]], [p[0] - a[0], p[1] - a[1]]);
    let len2 = ab[0] * ab[0] + ab[1] * ab[1];
    let t = if len2 > 0.0 { ((ap[0] * ab[0] + ap[1] * ab[1]) / len2).clamp(0.0, 1.0) } else { 0.0 };
    let (x, y) = (a[0] + t * ab[0] - p[0], a[1] + t * ab[1] - p[1]);
    (x * x + y * y).sqrt()
}

/// Which points of a grid (origin, step, nx x ny) a mesh's triangles cover (boundary included).
fn coverage(mesh: &StrokeMesh, origin: [f64; 2], step: f64, nx: usize, ny: usize) -> Vec<bool> {
    let mut covered = vec![false; nx * ny];
    for t in mesh.indices.chunks_exact(3) {
        let v = [t[0], t[1], t[2]].map(|i| {
            let p = mesh.vertices[i as usize].position;
            [f64::from(p[0]), f64::from(p[1])]
        });
        let edge =
            |a: [f64; 2], b: [f64; 2], p: [f64; 2]| (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
        let area = edge(v[0], v[1], v[2]);
        if area == 0.0 {
            continue;
        }
        let lo = |c: usize| v.iter().map(|p| p[c]).fold(f64::INFINITY, f64::min);
        let hi = |c: usize| v.iter().map(|p| p[c]).fold(f64::NEG_INFINITY, f64::max);
        let i0 = (((lo(0) - origin[0]) / step).floor().max(0.0)) as usize;
        let i1 = (((hi(0) - origin[0]) / step).ceil().max(0.0) as usize).min(nx - 1);
        let j0 = (((lo(1) - origin[1]) / step).floor().max(0.0)) as usize;
        let j1 = (((hi(1) - origin[1]) / step).ceil().max(0.0) as usize).min(ny - 1);
        for j in j0..=j1 {
            for i in i0..=i1 {
                let p = [origin[0] + i as f64 * step, origin[1] + j as f64 * step];
                let s = area.signum();
                let eps = -1e-9 * area.abs();
                if s * edge(v[0], v[1], p) >= eps && s * edge(v[1], v[2], p) >= eps && s * edge(v[2], v[0], p) >= eps {
                    covered[j * nx + i] = true;
                }
            }
        }
    }
    covered
}

/// Checks that with round joins and caps the mesh covers a grid point iff its distance to the
/// curve is at most w / 2, up to the tolerance; returns (points checked, points near the edge).
fn assert_pen_coverage(batch: &CurveBatch, options: &TessellateOptions, stroke: &StrokeOptions, step: f64) -> usize {
    let mesh = stroke::tessellate(batch, options, stroke).unwrap();
    let h = f64::from(stroke.width) / 2.0;
    let slack = f64::from(stroke.tolerance) + 1e-3 * h;
    let reference = Reference::new(batch, options, h + slack + 1.0);
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in batch.coords().chunks_exact(2) {
        for c in 0..2 {
            lo[c] = lo[c].min(f64::from(p[c]));
            hi[c] = hi[c].max(f64::from(p[c]));
        }
    }
    let origin = [lo[0] - 2.0 * h - 2.0, lo[1] - 2.0 * h - 2.0];
    let nx = ((hi[0] - origin[0] + 2.0 * h + 2.0) / step) as usize;
    let ny = ((hi[1] - origin[1] + 2.0 * h + 2.0) / step) as usize;
    let covered = coverage(&mesh, origin, step, nx, ny);
    let mut near = 0;
    for j in 0..ny {
        for i in 0..nx {
            let p = [origin[0] + i as f64 * step, origin[1] + j as f64 * step];
            let d = reference.distance(p);
            let c = covered[j * nx + i];
            if d <= h - slack {
                assert!(c, "({:.3}, {:.3}) at distance {d:.4} <= {h} - {slack} is not covered", p[0], p[1]);
            } else if d >= h + slack {
                assert!(!c, "({:.3}, {:.3}) at distance {d:.4} >= {h} + {slack} is covered", p[0], p[1]);
            } else {
                near += 1;
            }
        }
    }
    assert!(near > 0, "the grid reaches the edge");
    nx * ny
}

fn round() -> StrokeOptions {
    StrokeOptions::DEFAULT.with_join(LineJoin::Round).with_caps(LineCap::Round)
}

/// A wiggle with bends tighter than the widths below.
fn wiggle() -> Vec<[f32; 2]> {
    vec![[0.0, 0.0], [10.0, 14.0], [12.0, 2.0], [20.0, 16.0], [21.0, 15.0], [30.0, 0.0], [34.0, 9.0]]
}

#[test]
fn round_joins_and_caps_cover_exactly_the_points_within_half_the_width() {
    let batch = CurveBatch::from_curves([wiggle()], Ends::Reflect).unwrap();
    for (width, tolerance) in [(1.0, 0.05), (6.0, 0.05), (12.0, 0.1)] {
        let stroke = round().with_width(width).with_tolerance(tolerance);
        assert_pen_coverage(&batch, &TessellateOptions::DEFAULT, &stroke, 0.1);
    }
}

#[test]
fn tension_zero_and_repeated_points_get_joins_and_still_cover_the_pen() {
    let mut points = wiggle();
    points.insert(3, points[2]);
    let batch = CurveBatch::from_curves([points.clone()], Ends::Clamp).unwrap();
    let stroke = round().with_width(5.0).with_tolerance(0.05);
    for k in [0.0, 0.5, 1.0] {
        assert_pen_coverage(&batch, &TessellateOptions::DEFAULT.with_tension(k), &stroke, 0.1);
    }
    // Back and forth: the curve reverses at a point, where its speed is zero.
    let reversal =
        CurveBatch::from_curves([[[0.0f32, 0.0], [10.0, 0.0], [5.0, 0.0], [5.0, 8.0]]], Ends::Clamp).unwrap();
    assert_pen_coverage(&reversal, &TessellateOptions::DEFAULT.with_tension(0.0), &stroke, 0.1);
    // Tension 0 stops at every control point: a join (centre vertex at distance 0) at each of
    // the interior ones, and none of them without.
    let batch = CurveBatch::from_curves([wiggle()], Ends::Reflect).unwrap();
    let bevel = StrokeOptions::DEFAULT.with_join(LineJoin::Bevel).with_width(2.0);
    let centres = |k: f32| {
        let mesh = stroke::tessellate(&batch, &TessellateOptions::DEFAULT.with_tension(k), &bevel).unwrap();
        mesh.vertices.iter().filter(|v| v.distance == 0.0).count()
    };
    assert_eq!(centres(0.0), wiggle().len() - 2);
    assert_eq!(centres(0.5), 0);
}

#[test]
fn closed_curves_are_seamless_and_covered() {
    let ring: Vec<[f32; 2]> = (0..7)
        .map(|i| {
            let a = i as f32 * std::f32::consts::TAU / 7.0;
            let r = if i % 2 == 0 { 10.0 } else { 6.0 };
            [r * a.cos(), r * a.sin()]
        })
        .collect();
    let batch = CurveBatch::from_curves([ring], Ends::Closed).unwrap();
    let stroke = round().with_width(4.0).with_tolerance(0.05);
    assert_pen_coverage(&batch, &TessellateOptions::DEFAULT, &stroke, 0.1);
    let mesh = stroke::tessellate(&batch, &TessellateOptions::DEFAULT, &stroke).unwrap();
    // A smooth closed curve: one strip, no join or cap (no centre vertex), and its last quad
    // ends on its first pair (indices 0 and 1), not on a copy of it.
    assert!(mesh.vertices.iter().all(|v| v.distance.abs() == 2.0));
    let last = &mesh.indices[mesh.indices.len() - 6..];
    assert!(last.contains(&0) && last.contains(&1), "last quad {last:?}");
    assert_eq!(mesh.vertices.len() * 3, mesh.indices.len(), "two vertices and two triangles a step");
    // With tension 0 the closed curve has a corner at its first point too: joined there.
    let mesh = stroke::tessellate(&batch, &TessellateOptions::DEFAULT.with_tension(0.0), &stroke).unwrap();
    assert_eq!(mesh.vertices.iter().filter(|v| v.distance == 0.0).count(), 7);
    assert_pen_coverage(&batch, &TessellateOptions::DEFAULT.with_tension(0.0), &stroke, 0.1);
}

/// The true offset F(u) +- h N(u) in f64 from the exact Bézier of the vertex's segment.
fn true_offset(beziers: &cardinal_tess::bezier::Beziers, segment: u32, u: f32, distance: f32) -> [f64; 2] {
    let b = beziers.segment(segment as usize).unwrap().map(|p| [f64::from(p[0]), f64::from(p[1])]);
    let u = f64::from(u);
    let v = 1.0 - u;
    let point =
        |c: usize| v * v * v * b[0][c] + 3.0 * v * v * u * b[1][c] + 3.0 * v * u * u * b[2][c] + u * u * u * b[3][c];
    let tangent = |c: usize| {
        3.0 * (v * v * (b[1][c] - b[0][c]) + 2.0 * v * u * (b[2][c] - b[1][c]) + u * u * (b[3][c] - b[2][c]))
    };
    let (tx, ty) = (tangent(0), tangent(1));
    let len = (tx * tx + ty * ty).sqrt();
    let d = f64::from(distance);
    [point(0) - ty / len * d, point(1) + tx / len * d]
}

#[test]
fn outline_vertices_lie_on_the_true_offsets_and_edges_stay_within_the_tolerance() {
    let batch = CurveBatch::from_curves([wiggle()], Ends::Reflect).unwrap();
    let options = TessellateOptions::DEFAULT;
    let beziers = cardinal_tess::bezier::to_bezier(&batch, &options).unwrap();
    for (width, tolerance) in [(2.0f32, 0.1f32), (8.0, 0.05), (8.0, 0.01)] {
        let stroke = StrokeOptions::DEFAULT.with_width(width).with_tolerance(tolerance);
        let mesh = stroke::tessellate(&batch, &options, &stroke).unwrap();
        let h = f64::from(width) / 2.0;
        for v in mesh.vertices.iter().filter(|v| v.distance.abs() == width / 2.0) {
            let t = true_offset(&beziers, v.segment, v.u, v.distance);
            let e = ((f64::from(v.position[0]) - t[0]).hypot(f64::from(v.position[1]) - t[1])) / h.max(40.0);
            assert!(e < 1e-5, "vertex {v:?} is {e} (relative) from the true offset {t:?}");
        }
        // Every edge between consecutive outline vertices of one segment, sampled: never beyond
        // h + T of the curve (no spike), and where the curve bends gently (radius > 2h all along
        // the step, so the offset is a proper curve there) within T of the offset: its distance
        // to that stretch of the curve is in [h - T, h + T].
        let reference = Reference::new(&batch, &options, h + 2.0);
        let t = f64::from(tolerance);
        let mut checked = 0;
        for quad in mesh.indices.chunks_exact(6) {
            // A strip quad is [l0, r0, l1, r0, r1, l1].
            if quad[1] != quad[3] || quad[2] != quad[5] {
                continue;
            }
            for (a, b) in [(quad[0], quad[2]), (quad[1], quad[4])] {
                let (va, vb) = (mesh.vertices[a as usize], mesh.vertices[b as usize]);
                // A step that starts a segment begins on the previous one's end pair (u = 1).
                let ua = if vb.segment == va.segment { f64::from(va.u) } else { 0.0 };
                let ub = f64::from(vb.u);
                let bez = beziers.segment(vb.segment as usize).unwrap().map(|p| [f64::from(p[0]), f64::from(p[1])]);
                let gentle = (0..=8).all(|i| radius(&bez, ua + (ub - ua) * f64::from(i) / 8.0) > 2.0 * h);
                for f in [0.25, 0.5, 0.75] {
                    let p = [0, 1].map(|c| f64::from(va.position[c]) * (1.0 - f) + f64::from(vb.position[c]) * f);
                    let d = reference.distance(p);
                    assert!(d <= h + t + 1e-4, "edge point {p:?} at {d} > h + T (w {width}, T {tolerance})");
                    if gentle {
                        let (lo, hi) = ((ua - 0.1).max(0.0), (ub + 0.1).min(1.0));
                        let local = (0..=400)
                            .map(|i| {
                                let q = bezier_point(&bez, lo + (hi - lo) * f64::from(i) / 400.0);
                                (q[0] - p[0]).hypot(q[1] - p[1])
                            })
                            .fold(f64::INFINITY, f64::min);
                        assert!(
                            (local - h).abs() <= t + 1e-4,
                            "edge point {p:?} at {local} from the curve, not h +- T (w {width}, T {tolerance})"
                        );
                        checked += 1;
                    }
                }
            }
        }
        assert!(checked > 100);
    }
}

#[test]
fn the_outer_side_of_a_tight_bend_gets_more_vertices_than_the_centre_needs() {
    let batch =
        CurveBatch::from_curves([[[0.0f32, 0.0], [10.0, 0.0], [10.0, 1.0], [0.0, 1.0]]], Ends::Reflect).unwrap();
    let count = |w: f32| {
        stroke::tessellate(&batch, &TessellateOptions::DEFAULT, &StrokeOptions::DEFAULT.with_width(w))
            .unwrap()
            .vertices
            .len()
    };
    assert!(count(10.0) > count(0.1) + 10, "{} vs {}", count(10.0), count(0.1));
}

#[test]
fn miter_bevel_and_square_caps_reach_where_they_should() {
    // A right angle at (10, 0) (tension 0: straight segments), width 2.
    let batch = CurveBatch::from_curves([[[0.0f32, 0.0], [10.0, 0.0], [10.0, 10.0]]], Ends::Clamp).unwrap();
    let options = TessellateOptions::DEFAULT.with_tension(0.0);
    let covers = |stroke: StrokeOptions, p: [f64; 2]| {
        let mesh = stroke::tessellate(&batch, &options, &stroke).unwrap();
        coverage(&mesh, p, 1.0, 1, 1)[0]
    };
    let base = StrokeOptions::DEFAULT.with_width(2.0);
    // The miter tip is at (11, -1); the bevel cuts the corner along x - y = 11 - ... (from
    // (10, -1) to (11, 0)).
    let corner = [10.9, -0.9];
    assert!(covers(base.with_join(LineJoin::Miter), corner));
    assert!(!covers(base.with_join(LineJoin::Bevel), corner));
    // A right angle's miter ratio is sqrt(2): a limit of 1.4 bevels it.
    assert!(!covers(base.with_join(LineJoin::Miter).with_miter_limit(1.4), corner));
    assert!(covers(base.with_join(LineJoin::Round), [10.65, -0.65]));
    assert!(!covers(base.with_join(LineJoin::Round), [10.8, -0.8]));
    // Caps: the start is at (0, 0) heading +x.
    assert!(covers(base.with_start_cap(LineCap::Square), [-0.9, 0.9]));
    assert!(!covers(base.with_start_cap(LineCap::Butt), [-0.1, 0.0]));
    assert!(covers(base.with_start_cap(LineCap::Round), [-0.9, 0.0]));
    assert!(!covers(base.with_start_cap(LineCap::Round), [-0.8, 0.8]));
    assert!(covers(base.with_end_cap(LineCap::Square), [10.9, 10.9]));
    assert!(!covers(base.with_end_cap(LineCap::Butt), [10.0, 10.1]));
}

#[test]
fn bad_options_and_3d_curves_are_typed_errors() {
    let batch = CurveBatch::from_curves([wiggle()], Ends::Reflect).unwrap();
    let options = TessellateOptions::DEFAULT;
    let err = |s: StrokeOptions| stroke::tessellate(&batch, &options, &s).unwrap_err();
    assert_eq!(err(StrokeOptions::DEFAULT.with_width(0.0)), Error::InvalidStrokeWidth(0.0));
    assert_eq!(err(StrokeOptions::DEFAULT.with_width(-1.0)), Error::InvalidStrokeWidth(-1.0));
    assert!(matches!(err(StrokeOptions::DEFAULT.with_width(f32::NAN)), Error::InvalidStrokeWidth(w) if w.is_nan()));
    assert_eq!(err(StrokeOptions::DEFAULT.with_width(f32::INFINITY)), Error::InvalidStrokeWidth(f32::INFINITY));
    assert_eq!(err(StrokeOptions::DEFAULT.with_tolerance(0.0)), Error::InvalidStrokeTolerance(0.0));
    assert_eq!(err(StrokeOptions::DEFAULT.with_miter_limit(0.5)), Error::InvalidMiterLimit(0.5));
    let mut batch3 = CurveBatch::new(Dims::D3);
    batch3.push_curve(&[[0.0f32, 0.0, 0.0], [1.0, 1.0, 1.0]], Ends::Reflect).unwrap();
    assert_eq!(stroke::tessellate(&batch3, &options, &StrokeOptions::DEFAULT).unwrap_err(), Error::StrokeNeeds2d(3));
    assert_eq!(Error::InvalidMiterLimit(0.5).to_string(), "miter limit 0.5 is not a finite number of at least 1");
    // One closed flag per curve: a short or long slice is an error, not read as open.
    let beziers = cardinal_tess::bezier::to_bezier(&batch, &options).unwrap();
    for flags in [&[][..], &[false, true]] {
        let e = stroke::stroke_beziers(&beziers, flags, &StrokeOptions::DEFAULT, &mut StrokeMesh::new()).unwrap_err();
        assert_eq!(e, Error::LengthMismatch { what: "closed flags (one per curve)", expected: 1, found: flags.len() });
    }
}

#[test]
fn a_curve_of_one_repeated_point_is_a_dot_with_round_caps() {
    let batch = CurveBatch::from_curves([[[5.0f32, 5.0], [5.0, 5.0]]], Ends::Reflect).unwrap();
    let stroke = round().with_width(4.0).with_tolerance(0.01);
    let mesh = stroke::tessellate(&batch, &TessellateOptions::DEFAULT, &stroke).unwrap();
    assert!(coverage(&mesh, [6.9, 5.0], 1.0, 1, 1)[0] && coverage(&mesh, [3.1, 5.0], 1.0, 1, 1)[0]);
    assert!(coverage(&mesh, [5.0, 6.9], 1.0, 1, 1)[0] && coverage(&mesh, [5.0, 3.1], 1.0, 1, 1)[0]);
    assert!(!coverage(&mesh, [6.5, 6.5], 1.0, 1, 1)[0]);
    let butt = stroke::tessellate(&batch, &TessellateOptions::DEFAULT, &StrokeOptions::DEFAULT).unwrap();
    assert!(butt.indices.is_empty());
}

#[test]
fn every_curve_of_a_batch_is_in_one_mesh_with_its_own_indices() {
    let batch =
        CurveBatch::from_curves([wiggle(), wiggle().iter().map(|p| [p[0], p[1] + 40.0]).collect()], Ends::Reflect)
            .unwrap();
    let mesh =
        stroke::tessellate(&batch, &TessellateOptions::DEFAULT, &StrokeOptions::DEFAULT.with_width(3.0)).unwrap();
    assert!(mesh.indices.iter().all(|&i| (i as usize) < mesh.vertices.len()));
    for t in mesh.indices.chunks_exact(3) {
        let curves = [t[0], t[1], t[2]].map(|i| mesh.vertices[i as usize].curve);
        assert!(curves[0] == curves[1] && curves[1] == curves[2]);
    }
    assert_eq!(mesh.vertices.last().unwrap().curve, 1);
    assert_eq!(mesh.vertices.last().unwrap().segment, 11);
}

fn bezier_point(b: &[[f64; 2]; 4], u: f64) -> [f64; 2] {
    let v = 1.0 - u;
    [0, 1].map(|c| v * v * v * b[0][c] + 3.0 * v * v * u * b[1][c] + 3.0 * v * u * u * b[2][c] + u * u * u * b[3][c])
}

/// The radius of curvature of a Bézier at u.
fn radius(b: &[[f64; 2]; 4], u: f64) -> f64 {
    let v = 1.0 - u;
    let d1 = |c: usize| {
        3.0 * (v * v * (b[1][c] - b[0][c]) + 2.0 * v * u * (b[2][c] - b[1][c]) + u * u * (b[3][c] - b[2][c]))
    };
    let d2 = |c: usize| 6.0 * (v * (b[2][c] - 2.0 * b[1][c] + b[0][c]) + u * (b[3][c] - 2.0 * b[2][c] + b[1][c]));
    let (x1, y1, x2, y2) = (d1(0), d1(1), d2(0), d2(1));
    (x1 * x1 + y1 * y1).powf(1.5) / (x1 * y2 - y1 * x2).abs()
}

/// Power-of-two scales near 1e-30, 1e-20, 1, 1e20 and 1e29: scaling by them is exact.
pub const SCALES: [i32; 5] = [-100, -66, 0, 66, 96];

/// `batch` with every coordinate times 2^k.
pub fn scaled_batch(batch: &CurveBatch, k: i32) -> CurveBatch {
    let mut scaled = batch.clone();
    let coords: Vec<f32> = batch.coords().iter().map(|&v| v * 2f32.powi(k)).collect();
    scaled.set_coords(&coords).unwrap();
    scaled
}

/// The stroke of a shape scaled by 2^k, with its width and tolerance scaled alike, is the
/// shape's stroke scaled, vertex for vertex (its squared lengths would leave f32's range past
/// 2^±64: the walk keeps its differences near 1).
#[test]
fn a_stroke_is_the_same_at_every_scale() {
    let mut batch = CurveBatch::new(Dims::D2);
    batch.push_curve(&[[0.0f32, 0.0], [1.0, 1.0], [-1.0, 1.0]], Ends::Clamp).unwrap();
    batch.push_curve(&[[0.0f32, 0.0], [3.0, 0.5], [0.2, 0.1], [2.0, 2.0], [2.5, -1.0]], Ends::Closed).unwrap();
    let options = TessellateOptions::DEFAULT;
    for join in [LineJoin::Miter, LineJoin::Round] {
        let stroke =
            StrokeOptions::DEFAULT.with_width(0.1).with_tolerance(1e-3).with_join(join).with_caps(LineCap::Round);
        let at_one = stroke::tessellate(&batch, &options, &stroke).unwrap();
        for k in SCALES {
            let s = 2f32.powi(k);
            let scaled_stroke = stroke.with_width(0.1 * s).with_tolerance(1e-3 * s);
            let got = stroke::tessellate(&scaled_batch(&batch, k), &options, &scaled_stroke).unwrap();
            assert_eq!(got.indices, at_one.indices, "{join:?} 2^{k}: indices");
            for (a, b) in got.vertices.iter().zip(&at_one.vertices) {
                let expected = [b.position[0] * s, b.position[1] * s];
                assert_eq!((a.position, a.distance, a.u), (expected, b.distance * s, b.u), "{join:?} 2^{k}");
            }
        }
    }
}

/// A tolerance below a millionth of the width is refused, naming both: past it the outline's angle
/// steps leave f32's resolution and the walk would halve every step to its deepest (the 4-point
/// hairpin of width 1 made 34 million triangles at 1e-9). At the floor the mesh stays small.
#[test]
fn a_stroke_tolerance_below_a_millionth_of_the_width_is_refused() {
    let mut hairpin = CurveBatch::new(Dims::D2);
    hairpin.push_curve(&[[0.0f32, 0.0], [10.0, 0.0], [0.0, 0.01], [10.0, 0.02]], Ends::Clamp).unwrap();
    let options = TessellateOptions::DEFAULT;
    let fine = StrokeOptions::DEFAULT.with_width(1.0).with_tolerance(1e-9);
    assert_eq!(
        stroke::tessellate(&hairpin, &options, &fine).unwrap_err(),
        Error::StrokeToleranceTooFine { tolerance: 1e-9, width: 1.0, min: 1e-6 }
    );
    assert!(fine.validate().unwrap_err().to_string().contains("give at least 1e-6"));
    let floor = StrokeOptions::DEFAULT.with_width(1.0).with_tolerance(StrokeOptions::MIN_RELATIVE_TOLERANCE);
    let mesh = stroke::tessellate(&hairpin, &options, &floor).unwrap();
    assert!(mesh.vertices.len() < 100_000, "{} vertices at the floor", mesh.vertices.len());
}
