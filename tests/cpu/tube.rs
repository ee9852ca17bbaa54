//! The CPU tube mesh, measured against a curve evaluated here in f64 (not the crate's code):
//! ring distances, normals, frame turning, the closed seam, watertight and outward caps.

use crate::common::tube::*;
use cardinal_tess::tube::{self, Along, TubeCap, TubeMesh, TubeOptions};
use cardinal_tess::{CurveBatch, Ends, Error, TessellateOptions};

fn mesh(curve: &Curve, tube: TubeOptions, samples: u32) -> TubeMesh {
    let options = TessellateOptions::DEFAULT.with_samples(samples);
    tube::tessellate(&curve.batch(), &options, &tube.with_along(Along::SegmentU)).unwrap()
}

#[test]
fn ring_vertices_lie_at_distance_r_from_the_curve() {
    let curve = helix();
    let (r, t) = (0.25f32, 1e-3f32);
    let options = TubeOptions::DEFAULT.with_radius(r).with_tolerance(t);
    let n = options.radial_count().unwrap() as usize;
    let m = mesh(&curve, options, 1);
    assert!(m.vertex_count() > 1000, "tolerance mode sampled finely: {}", m.vertex_count());
    for ring in rings(&m, n) {
        let (s, u) = curve.param(m.texcoords[ring.start][1]);
        let centre = curve.point(s, u);
        for i in ring {
            let x = f64s(m.positions[i]);
            let to_centre = len(sub(x, centre));
            assert!((to_centre - f64::from(r)).abs() <= 1e-5, "vertex {i}: {to_centre} from its centre");
            let d = curve.distance(x);
            assert!((d - f64::from(r)).abs() <= f64::from(t), "vertex {i}: {d} from the curve, radius {r}");
        }
    }
}

#[test]
fn normals_are_unit_perpendicular_to_the_tangent_and_point_at_the_vertex() {
    let curve = helix();
    let options = TubeOptions::DEFAULT.with_radius(0.3).with_radial_segments(12);
    let m = mesh(&curve, options, 10);
    for ring in rings(&m, 12) {
        let (s, u) = curve.param(m.texcoords[ring.start][1]);
        let (centre, tangent) = (curve.point(s, u), curve.derivative(s, u));
        for i in ring {
            let normal = f64s(m.normals[i]);
            assert!((len(normal) - 1.0).abs() < 1e-6, "normal {i} has length {}", len(normal));
            assert!(dot(normal, tangent).abs() / len(tangent) < 1e-5, "normal {i} is not perpendicular");
            let radial = sub(f64s(m.positions[i]), centre);
            assert!(angle(radial, normal) < 1e-4, "normal {i} does not point from the centre to the vertex");
        }
    }
}

/// The frame turns between consecutive rings by no more than the tangent does (plus rounding):
/// on the straight run not at all, and no flip at the inflection (where Frenet frames flip).
#[test]
fn consecutive_frames_turn_no_more_than_the_curve() {
    for curve in [straight_then_s(), helix()] {
        let m = mesh(&curve, TubeOptions::DEFAULT.with_radius(0.1).with_radial_segments(8), 16);
        let rings = rings(&m, 8);
        for w in rings.windows(2) {
            let (a, b) = (w[0].start, w[1].start);
            let (sa, ua) = curve.param(m.texcoords[a][1]);
            let (sb, ub) = curve.param(m.texcoords[b][1]);
            let turn = angle(curve.derivative(sa, ua), curve.derivative(sb, ub));
            let frame = angle(f64s(m.normals[a]), f64s(m.normals[b]));
            assert!(frame <= turn + 1e-5, "rings at {a} and {b}: frame turns {frame}, curve {turn}");
        }
        // The straight run keeps its frame exactly (up to f32 rounding of the normals).
        if curve.points[1][1] == 0.0 && curve.points[3][1] == 0.0 {
            let first = f64s(m.normals[0]);
            let straight: Vec<_> = rings.iter().filter(|r| f64::from(m.texcoords[r.start][1]) <= 2.0).collect();
            assert!(straight.len() > 16);
            for r in straight {
                assert!(angle(first, f64s(m.normals[r.start])) < 1e-6);
            }
        }
    }
}

#[test]
fn a_closed_tubes_seam_vertices_coincide_and_turn_smoothly() {
    let curve = closed_loop();
    let m = mesh(&curve, TubeOptions::DEFAULT.with_radius(0.2).with_radial_segments(10), 16);
    let rings = rings(&m, 10);
    assert_eq!(rings.len(), 7 * 16 + 1, "one ring per sample plus the seam's repeat");
    let (first, last) = (&rings[0], &rings[rings.len() - 1]);
    for (i, j) in first.clone().zip(last.clone()) {
        assert_eq!(m.positions[i], m.positions[j], "seam vertex {i}");
        assert_eq!(m.normals[i], m.normals[j], "seam normal {i}");
    }
    assert_eq!(m.texcoords[last.start][1], 7.0, "along runs to the segment count");
    // The ring before the seam turns into the seam ring no more than the curve does there
    // (the leftover twist was spread, not dumped in the last step).
    let before = rings[rings.len() - 2].start;
    let (s, u) = curve.param(m.texcoords[before][1]);
    let turn = angle(curve.derivative(s, u), curve.derivative(0, 0.0));
    let frame = angle(f64s(m.normals[before]), f64s(m.normals[last.start]));
    assert!(frame <= turn + 1e-4, "seam step: frame turns {frame}, curve {turn}");
    // This loop's frame comes round turned by about 1.2 rad: carried over unspread, the last
    // step would turn by that much, which the check above catches.
    assert_eq!(m.triangle_count(), (rings.len() - 1) * 10 * 2);
}

#[test]
fn capped_tubes_are_watertight_and_wound_outward() {
    let curve = helix();
    let (r, length) = (0.2, curve.arc_length());
    let cylinder = std::f64::consts::PI * r * r * length;
    for (caps, extra) in [(TubeCap::Flat, 0.0), (TubeCap::Round, 4.0 / 3.0 * std::f64::consts::PI * r * r * r)] {
        let m = mesh(&curve, TubeOptions::DEFAULT.with_radius(r as f32).with_radial_segments(24).with_caps(caps), 24);
        let volume = check_watertight(&m);
        let expected = cylinder + extra;
        // Chords of 24-gons hold 1 - sin(2 pi / 24) / (2 pi / 24), 1.1%, less area than the circle.
        assert!(volume > 0.0, "{caps:?}: signed volume {volume}");
        assert!((volume / expected - 1.0).abs() < 0.02, "{caps:?}: volume {volume}, a tube holds {expected}");
    }
    // Without caps there are holes: the check above can fail.
    let open = mesh(&curve, TubeOptions::DEFAULT.with_radius(0.2), 8);
    let result = std::panic::catch_unwind(|| check_watertight(&open));
    assert!(result.is_err(), "an uncapped tube is not watertight");
}

#[test]
fn a_closed_tube_is_watertight_by_position() {
    let m = mesh(&closed_loop(), TubeOptions::DEFAULT.with_radius(0.2).with_radial_segments(10), 8);
    assert!(check_watertight(&m) > 0.0);
}

#[test]
fn zero_speed_points_get_finite_frames() {
    // Tension 0 stops at every control point (zero tangent) and turns corners there.
    let mut curve = straight_then_s();
    curve.k = 0.0;
    let options = TessellateOptions::DEFAULT.with_tension(0.0).with_samples(8);
    let tube_options = TubeOptions::DEFAULT.with_radius(0.1).with_caps(TubeCap::Round);
    let m = tube::tessellate(&curve.batch(), &options, &tube_options).unwrap();
    assert!(m.positions.iter().chain(&m.normals).flatten().all(|v| v.is_finite()));
    assert!(m.normals.iter().all(|n| (len(f64s(*n)) - 1.0).abs() < 1e-6));
}

#[test]
fn two_d_curves_lie_in_the_plane_z_0() {
    let batch = CurveBatch::from_curves(
        [[glam::Vec2::new(0.0, 0.0), glam::Vec2::new(1.0, 1.0), glam::Vec2::new(2.0, 0.0)]],
        Ends::Reflect,
    )
    .unwrap();
    let m = tube::tessellate(&batch, &TessellateOptions::DEFAULT, &TubeOptions::DEFAULT.with_radius(0.1)).unwrap();
    assert!(m.positions.iter().all(|p| p[2].abs() <= 0.1 + 1e-6));
    assert!(m.positions.iter().any(|p| p[2] > 0.09), "the ring goes round out of the plane");
}

#[test]
fn tolerance_chooses_the_least_radial_count() {
    for (r, t) in [(1.0f32, 0.01f32), (0.5, 1e-4), (2.0, 0.3), (1.0, 0.6)] {
        let n = TubeOptions::DEFAULT.with_radius(r).with_tolerance(t).radial_count().unwrap();
        let err = |n: u32| f64::from(r) * (1.0 - (std::f64::consts::PI / f64::from(n)).cos());
        assert!(err(n) <= f64::from(t), "N = {n} strays {} > {t}", err(n));
        assert!(n == 3 || err(n - 1) > f64::from(t), "N = {n} is not the least for R {r}, T {t}");
    }
}

#[test]
fn bad_input_is_a_clear_error() {
    let base = TubeOptions::DEFAULT;
    for r in [0.0, -1.0, f32::NAN, f32::INFINITY, 1e31] {
        assert!(matches!(base.with_radius(r).validate(), Err(Error::InvalidTubeRadius(_))));
    }
    assert_eq!(base.with_radial_segments(2).validate(), Err(Error::InvalidRadialSegments(2)));
    assert_eq!(base.with_radial_segments(1025).validate(), Err(Error::InvalidRadialSegments(1025)));
    assert!(matches!(base.with_tolerance(1e-9).validate(), Err(Error::TubeToleranceTooFine { .. })));
    assert!(matches!(base.with_tolerance(0.0).validate(), Err(Error::InvalidTubeTolerance(_))));
    let options = TessellateOptions::DEFAULT;
    let four = CurveBatch::from_curves([[glam::Vec4::ZERO, glam::Vec4::ONE]], Ends::Reflect).unwrap();
    assert_eq!(tube::tessellate(&four, &options, &base).unwrap_err(), Error::TubeNeeds3d(4));
    let p = glam::Vec3::new(1.0, 2.0, 3.0);
    let batch = CurveBatch::from_curves([vec![glam::Vec3::ZERO, glam::Vec3::X], vec![p, p, p]], Ends::Reflect).unwrap();
    let err = tube::tessellate(&batch, &options, &base).unwrap_err();
    assert_eq!(err, Error::DegenerateTubeCurve { curve: 1 });
    assert!(err.to_string().contains("curve 1"), "{err}");
}

/// A tube of a shape scaled by 2^k (power-of-two scales near 1e-30, 1e-20, 1, 1e20 and 1e29),
/// its radius and tolerance scaled alike, is the shape's tube scaled: the same counts and
/// indices, positions within f32 noise of the scaled ones, the same normals.
#[test]
fn a_tube_is_the_same_at_every_scale() {
    let points = [[0.0f32, 0.0, 0.0], [10.0, 0.0, 0.5], [0.0, 0.01, 1.0], [10.0, 0.02, 0.0], [3.0, 4.0, 2.0]];
    for ends in [Ends::Clamp, Ends::Closed] {
        let batch = CurveBatch::from_curves([&points], ends).unwrap();
        let shape = |s: f32| TubeOptions::DEFAULT.with_radius(0.2 * s).with_caps(TubeCap::Round);
        let options = |s: f32| TessellateOptions::DEFAULT.with_tolerance(1e-2 * s);
        let at_one = tube::tessellate(&batch, &options(1.0), &shape(1.0)).unwrap();
        for k in [-100, -66, 0, 66, 96] {
            let s = 2f32.powi(k);
            let mut scaled = batch.clone();
            scaled.set_coords(&batch.coords().iter().map(|&v| v * s).collect::<Vec<_>>()).unwrap();
            let got = tube::tessellate(&scaled, &options(s), &shape(s)).unwrap();
            let what = format!("{ends} 2^{k}");
            assert_eq!((got.vertex_count(), &got.indices), (at_one.vertex_count(), &at_one.indices), "{what}");
            for (a, b) in got.positions.iter().zip(&at_one.positions) {
                let far = (0..3).map(|i| (f64::from(a[i]) / f64::from(s) - f64::from(b[i])).abs()).fold(0.0, f64::max);
                assert!(far <= 1e-5, "{what}: {a:?} vs {b:?} scaled");
            }
            for (a, b) in got.normals.iter().zip(&at_one.normals) {
                let off = (0..3).map(|i| (a[i] - b[i]).abs()).fold(0.0, f32::max);
                assert!(off <= 1e-5, "{what}: normal {a:?} vs {b:?}");
            }
        }
    }
}

/// The samples `mesh` sweeps for `batch`'s only curve: positions, tangents and params.
fn samples_of(batch: &CurveBatch, options: &TessellateOptions) -> Vec<tube::Sample> {
    let t = cardinal_tess::cpu::tessellate(batch, &options.with_tangents(true)).unwrap();
    let tangents = t.tangents().unwrap();
    let f = |v: &[f32]| [f64::from(v[0]), f64::from(v[1]), f64::from(v[2])];
    t.curve_points(0)
        .enumerate()
        .map(|(i, (segment, u, p))| tube::Sample {
            position: f(p),
            tangent: f(&tangents[3 * i..3 * i + 3]),
            param: segment as f64 + f64::from(u),
        })
        .collect()
}

/// A curve swept piece by piece (`Sweeper::start_curve`, a closed curve's seam measured over
/// the pieces) is the whole curve's tube: bit for bit into one mesh, and, with the mesh written
/// out and emptied after every piece, the same triangles, each part standing alone.
#[test]
fn a_tube_swept_in_pieces_is_the_whole_curves_tube() {
    let mut stops = straight_then_s();
    stops.k = 0.0;
    let mut closed_stops = closed_loop();
    closed_stops.k = 0.0;
    // Tension 0 stops at every control point: zero tangents, and a closed curve's first one.
    let cases = [(helix(), 0.5), (closed_loop(), 0.5), (stops, 0.0), (closed_stops, 0.0)];
    for (curve, tension) in cases {
        let batch = curve.batch();
        let options = TessellateOptions::DEFAULT.with_tension(tension).with_samples(5);
        let samples = samples_of(&batch, &options);
        if curve.k == 0.0 {
            assert_eq!(samples[0].tangent, [0.0; 3], "the case has a zero first tangent");
        }
        for caps in [TubeCap::None, TubeCap::Flat, TubeCap::Round] {
            for along in [Along::ArcLength, Along::SegmentU] {
                let what = format!("closed {}, k {}, {caps:?}, {along:?}", curve.closed, curve.k);
                let sweeper = tube::Sweeper::new(
                    &TubeOptions::DEFAULT.with_radius(0.1).with_radial_segments(6).with_caps(caps).with_along(along),
                )
                .unwrap();
                let mut whole = TubeMesh::new();
                sweeper.add_curve(&mut whole, 0, &samples, curve.closed).unwrap();
                for piece in [1, 2, 7] {
                    let seam = curve.closed.then(|| {
                        let mut measure = tube::SeamMeasure::new();
                        loop {
                            samples.chunks(piece).for_each(|s| measure.push(s));
                            if !measure.end_pass() {
                                break measure.into_seam(0).unwrap();
                            }
                        }
                    });
                    let mut one = TubeMesh::new();
                    let mut sweep = sweeper.start_curve(0, seam);
                    samples.chunks(piece).for_each(|s| sweep.push(&mut one, s).unwrap());
                    sweep.finish(&mut one).unwrap();
                    assert_eq!(one, whole, "{what}, pieces of {piece}: one mesh");

                    let mut parts = Vec::new();
                    let mut part = TubeMesh::new();
                    let mut sweep = sweeper.start_curve(0, seam);
                    for s in samples.chunks(piece) {
                        sweep.push(&mut part, s).unwrap();
                        parts.push(std::mem::take(&mut part));
                    }
                    sweep.finish(&mut part).unwrap();
                    parts.push(part);
                    let mut joined = TubeMesh::new();
                    for p in &parts {
                        assert!(
                            p.indices.iter().all(|&i| (i as usize) < p.vertex_count()),
                            "{what}: a part stands alone"
                        );
                        let base = joined.vertex_count() as u32;
                        joined.positions.extend(&p.positions);
                        joined.normals.extend(&p.normals);
                        joined.texcoords.extend(&p.texcoords);
                        joined.indices.extend(p.indices.iter().map(|i| i + base));
                    }
                    assert!(joined.vertex_count() > whole.vertex_count(), "{what}: boundary rings repeated");
                    assert_eq!(triangle_bits(&joined), triangle_bits(&whole), "{what}, pieces of {piece}: parts");
                }
            }
        }
    }
}

/// A curve in pieces that never moves, or whose tangents are all zero, is refused at its end.
#[test]
fn a_tube_in_pieces_that_never_moves_is_refused() {
    let sweeper = tube::Sweeper::new(&TubeOptions::DEFAULT).unwrap();
    let still = tube::Sample { position: [1.0, 2.0, 3.0], tangent: [0.0, 0.0, 1.0], param: 0.0 };
    let mut mesh = TubeMesh::new();
    let mut sweep = sweeper.start_curve(3, None);
    sweep.push(&mut mesh, &[still, still]).unwrap();
    assert_eq!(sweep.finish(&mut mesh), Err(Error::DegenerateTubeCurve { curve: 3 }));
    let stopped = tube::Sample { tangent: [0.0; 3], ..still };
    let mut measure = tube::SeamMeasure::new();
    measure.push(&[stopped, tube::Sample { position: [0.0; 3], ..stopped }]);
    assert!(!measure.end_pass());
    assert_eq!(measure.into_seam(4).unwrap_err(), Error::DegenerateTubeCurve { curve: 4 });
}
