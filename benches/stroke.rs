//! Stroke meshes on the CPU against lyon_tessellation's `StrokeTessellator` (the data of
//! ANCHORS: 1000 Catmull-Rom curves of 9 points from a 2D random walk with N(0, 10) steps,
//! converted exactly to 8000 cubic Béziers), round joins and caps, u32 indices, reused buffers,
//! paths built once, one thread, at equal width and tolerance. Before timing it prints each
//! side's vertex count and its worst coverage error on a grid: the largest | d - w / 2 | over
//! grid points whose coverage disagrees with their distance d to the true curve (at most the
//! tolerance means the stroke is the pen's region to within it).
//!
//! A second group times whole strokes at equal or better accuracy (lyon at a finer tolerance).
//!
//! `cargo bench --bench stroke`

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, Throughput, criterion_group, criterion_main};
use lyon_tessellation as lyon;
use lyon_tessellation::math::point;
use lyon_tessellation::path::Path;

use cardinal_tess::bezier::{Beziers, to_bezier};
use cardinal_tess::stroke::{LineCap, LineJoin, StrokeMesh, StrokeOptions, stroke_beziers};
use cardinal_tess::{CurveBatch, Ends, TessellateOptions};

const CURVES: usize = 1000;
const POINTS: usize = 9;

/// The random walk of ANCHORS (a fixed-seed xorshift and Box-Muller).
fn walk() -> CurveBatch {
    let mut state = 0x9e3779b97f4a7c15u64;
    let mut uniform = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    };
    let mut normal = || (-2.0 * uniform().ln()).sqrt() * (std::f64::consts::TAU * uniform()).cos();
    let curves: Vec<Vec<[f32; 2]>> = (0..CURVES)
        .map(|_| {
            let mut p = [0.0f64; 2];
            (0..POINTS)
                .map(|_| {
                    p = [p[0] + 10.0 * normal(), p[1] + 10.0 * normal()];
                    [p[0] as f32, p[1] as f32]
                })
                .collect()
        })
        .collect();
    CurveBatch::from_curves(&curves, Ends::Reflect).unwrap()
}

fn lyon_path(beziers: &Beziers, curves: std::ops::Range<usize>) -> Path {
    let mut builder = Path::builder();
    let offsets = beziers.curve_segments();
    for c in curves {
        for s in offsets[c]..offsets[c + 1] {
            let b = beziers.segment(s).unwrap();
            if s == offsets[c] {
                builder.begin(point(b[0][0], b[0][1]));
            }
            builder.cubic_bezier_to(point(b[1][0], b[1][1]), point(b[2][0], b[2][1]), point(b[3][0], b[3][1]));
        }
        builder.end(false);
    }
    builder.build()
}

/// What both groups stroke (the walk, its Béziers and lyon path) and each side's reused output.
struct Setup {
    batch: CurveBatch,
    beziers: Beziers,
    closed: Vec<bool>,
    path: Path,
    tess: lyon::StrokeTessellator,
    lyon_out: lyon::VertexBuffers<[f32; 2], u32>,
    mesh: StrokeMesh,
}

impl Setup {
    fn new() -> Self {
        let batch = walk();
        let beziers = to_bezier(&batch, &TessellateOptions::DEFAULT).unwrap();
        let path = lyon_path(&beziers, 0..CURVES);
        Setup {
            batch,
            beziers,
            closed: vec![false; CURVES],
            path,
            tess: lyon::StrokeTessellator::new(),
            lyon_out: lyon::VertexBuffers::new(),
            mesh: StrokeMesh::new(),
        }
    }
}

/// A criterion group of 10 samples in 2 s after 0.5 s of warm-up, as both groups here run.
fn short_group<'a>(c: &'a mut Criterion, name: &str) -> BenchmarkGroup<'a, WallTime> {
    let mut group = c.benchmark_group(name);
    group
        .sample_size(10)
        .measurement_time(std::time::Duration::from_secs(2))
        .warm_up_time(std::time::Duration::from_millis(500));
    group
}

fn ours_options(w: f32, t: f32) -> StrokeOptions {
    StrokeOptions::DEFAULT.with_width(w).with_tolerance(t).with_join(LineJoin::Round).with_caps(LineCap::Round)
}

fn lyon_options(w: f32, t: f32) -> lyon::StrokeOptions {
    lyon::StrokeOptions::tolerance(t)
        .with_line_width(w)
        .with_line_join(lyon::LineJoin::Round)
        .with_line_cap(lyon::LineCap::Round)
}

fn lyon_stroke(
    tess: &mut lyon::StrokeTessellator,
    path: &Path,
    o: &lyon::StrokeOptions,
    out: &mut lyon::VertexBuffers<[f32; 2], u32>,
) {
    out.vertices.clear();
    out.indices.clear();
    tess.tessellate_path(path, o, &mut lyon::BuffersBuilder::new(out, |v: lyon::StrokeVertex| v.position().to_array()))
        .unwrap();
}

/// The worst | d - h | over grid points (step 0.1) where the triangles' coverage disagrees with
/// d <= h, d the distance to the curves (Béziers sampled 256 times each, in f64).
fn coverage_error(
    beziers: &Beziers,
    curves: std::ops::Range<usize>,
    h: f64,
    positions: &[[f32; 2]],
    indices: &[u32],
) -> f64 {
    let step = 0.1;
    let mut pieces = Vec::new();
    let offsets = beziers.curve_segments();
    for c in curves {
        for s in offsets[c]..offsets[c + 1] {
            let b = beziers.segment(s).unwrap().map(|p| [f64::from(p[0]), f64::from(p[1])]);
            let at = |u: f64| {
                let v = 1.0 - u;
                [0, 1].map(|k| {
                    v * v * v * b[0][k] + 3.0 * v * v * u * b[1][k] + 3.0 * v * u * u * b[2][k] + u * u * u * b[3][k]
                })
            };
            for i in 0..256 {
                pieces.push([at(f64::from(i) / 256.0), at(f64::from(i + 1) / 256.0)]);
            }
        }
    }
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in pieces.iter().flatten() {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k] - h - 1.0);
            hi[k] = hi[k].max(p[k] + h + 1.0);
        }
    }
    let (nx, ny) = (((hi[0] - lo[0]) / step) as usize + 1, ((hi[1] - lo[1]) / step) as usize + 1);
    let cell = h + 1.0;
    let mut buckets: std::collections::HashMap<(i64, i64), Vec<usize>> = Default::default();
    for (i, [a, b]) in pieces.iter().enumerate() {
        buckets
            .entry((((a[0] + b[0]) / 2.0 / cell).floor() as i64, ((a[1] + b[1]) / 2.0 / cell).floor() as i64))
            .or_default()
            .push(i);
    }
    let mut covered = vec![false; nx * ny];
    for t in indices.chunks_exact(3) {
        let v = [t[0], t[1], t[2]].map(|i| positions[i as usize].map(f64::from));
        let edge =
            |a: [f64; 2], b: [f64; 2], p: [f64; 2]| (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
        let area = edge(v[0], v[1], v[2]);
        if area == 0.0 {
            continue;
        }
        let (mut tl, mut th) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in &v {
            for k in 0..2 {
                tl[k] = tl[k].min(p[k]);
                th[k] = th[k].max(p[k]);
            }
        }
        let i0 = ((tl[0] - lo[0]) / step).floor().max(0.0) as usize;
        let i1 = (((th[0] - lo[0]) / step).ceil() as usize).min(nx - 1);
        let j0 = ((tl[1] - lo[1]) / step).floor().max(0.0) as usize;
        let j1 = (((th[1] - lo[1]) / step).ceil() as usize).min(ny - 1);
        for j in j0..=j1 {
            for i in i0..=i1 {
                let p = [lo[0] + i as f64 * step, lo[1] + j as f64 * step];
                let s = area.signum();
                if s * edge(v[0], v[1], p) >= 0.0 && s * edge(v[1], v[2], p) >= 0.0 && s * edge(v[2], v[0], p) >= 0.0 {
                    covered[j * nx + i] = true;
                }
            }
        }
    }
    let mut worst = 0.0f64;
    for j in 0..ny {
        for i in 0..nx {
            let p = [lo[0] + i as f64 * step, lo[1] + j as f64 * step];
            let (cx, cy) = ((p[0] / cell).floor() as i64, (p[1] / cell).floor() as i64);
            let mut d = f64::INFINITY;
            for dx in -1..=1 {
                for dy in -1..=1 {
                    for &k in buckets.get(&(cx + dx, cy + dy)).into_iter().flatten() {
                        let [a, b] = pieces[k];
                        let (ab, ap) = ([b[0] - a[0], b[1] - a[1]], [p[0] - a[0], p[1] - a[1]]);
                        let len2 = ab[0] * ab[0] + ab[1] * ab[1];
                        let t = if len2 > 0.0 { ((ap[0] * ab[0] + ap[1] * ab[1]) / len2).clamp(0.0, 1.0) } else { 0.0 };
                        d = d.min((a[0] + t * ab[0] - p[0]).hypot(a[1] + t * ab[1] - p[1]));
                    }
                }
            }
            if covered[j * nx + i] != (d <= h) && d.is_finite() {
                worst = worst.max((d - h).abs());
            }
        }
    }
    worst
}

/// The first 10 curves of the walk, as exact Béziers (the accuracy sample).
fn few_beziers(batch: &CurveBatch) -> Beziers {
    let few = CurveBatch::from_flat(
        cardinal_tess::Dims::D2,
        batch.coords()[..10 * POINTS * 2].to_vec(),
        (0..=10).map(|c| c * POINTS).collect(),
        Ends::Reflect,
    )
    .unwrap();
    to_bezier(&few, &TessellateOptions::DEFAULT).unwrap()
}

/// Our worst coverage error on the first 10 curves.
fn ours_few_error(batch: &CurveBatch, ours: &StrokeOptions) -> f64 {
    let beziers = few_beziers(batch);
    let mut mesh = StrokeMesh::new();
    stroke_beziers(&beziers, &[false; 10], ours, &mut mesh).unwrap();
    let positions: Vec<[f32; 2]> = mesh.vertices.iter().map(|v| v.position).collect();
    coverage_error(&beziers, 0..10, f64::from(ours.width) / 2.0, &positions, &mesh.indices)
}

/// lyon's worst coverage error on the first 10 curves.
fn lyon_few_error(batch: &CurveBatch, tess: &mut lyon::StrokeTessellator, theirs: &lyon::StrokeOptions) -> f64 {
    let beziers = few_beziers(batch);
    let mut out = lyon::VertexBuffers::new();
    lyon_stroke(tess, &lyon_path(&beziers, 0..10), theirs, &mut out);
    coverage_error(&beziers, 0..10, f64::from(theirs.line_width) / 2.0, &out.vertices, &out.indices)
}

fn strokes(c: &mut Criterion) {
    let Setup { batch, beziers, closed, path, mut tess, mut lyon_out, mut mesh } = Setup::new();
    let mut group = short_group(c, "stroke");
    for (w, t) in [(2.0f32, 0.1f32), (8.0, 0.1), (2.0, 0.01), (8.0, 0.01)] {
        let ours = ours_options(w, t);
        let theirs = lyon_options(w, t);
        mesh.clear();
        stroke_beziers(&beziers, &closed, &ours, &mut mesh).unwrap();
        lyon_stroke(&mut tess, &path, &theirs, &mut lyon_out);
        // Accuracy on the first 10 curves.
        let ours_error = ours_few_error(&batch, &ours);
        let lyon_error = lyon_few_error(&batch, &mut tess, &theirs);
        println!(
            "stroke w {w} T {t}: cardinal-tess {} vertices (worst coverage error {ours_error:.4}), lyon {} vertices (worst coverage error {lyon_error:.4})",
            mesh.vertices.len(),
            lyon_out.vertices.len()
        );
        group.throughput(Throughput::Elements(mesh.vertices.len() as u64));
        group.bench_function(format!("cardinal_tess_cpu_1t_w{w}_t{t}"), |b| {
            b.iter(|| {
                mesh.clear();
                stroke_beziers(&beziers, &closed, &ours, &mut mesh).unwrap();
            })
        });
        group.throughput(Throughput::Elements(lyon_out.vertices.len() as u64));
        group.bench_function(format!("lyon_1t_w{w}_t{t}"), |b| {
            b.iter(|| lyon_stroke(&mut tess, &path, &theirs, &mut lyon_out))
        });
    }
    group.finish();
}

/// Whole strokes per second at equal or better accuracy: ours at tolerance 0.1 against lyon at
/// the coarsest tolerance of a ladder whose coverage error is no worse than ours (lyon flattens
/// the centre line to its tolerance, so its outline needs a finer one to be as close).
fn strokes_at_equal_accuracy(c: &mut Criterion) {
    let Setup { batch, beziers, closed, path, mut tess, mut lyon_out, mut mesh } = Setup::new();
    let mut group = short_group(c, "stroke_equal_accuracy");
    group.throughput(Throughput::Elements(CURVES as u64));
    for w in [2.0f32, 8.0] {
        let ours = ours_options(w, 0.1);
        let ours_error = ours_few_error(&batch, &ours);
        let ladder = [0.1f32, 0.03, 0.01, 0.003, 0.001, 0.0003, 0.0001];
        let found = ladder
            .iter()
            .map(|&t| (t, lyon_few_error(&batch, &mut tess, &lyon_options(w, t))))
            .find(|&(_, e)| e <= ours_error);
        let Some((t, lyon_error)) = found else {
            println!(
                "stroke w {w}: no lyon tolerance down to 1e-4 reaches cardinal-tess's error {ours_error:.4} at T 0.1"
            );
            continue;
        };
        let theirs = lyon_options(w, t);
        println!(
            "stroke w {w}: cardinal-tess at T 0.1 (worst coverage error {ours_error:.4}) against lyon at T {t} ({lyon_error:.4})"
        );
        group.bench_function(format!("cardinal_tess_cpu_1t_w{w}_t0.1"), |b| {
            b.iter(|| {
                mesh.clear();
                stroke_beziers(&beziers, &closed, &ours, &mut mesh).unwrap();
            })
        });
        group.bench_function(format!("lyon_1t_w{w}_t{t}"), |b| {
            b.iter(|| lyon_stroke(&mut tess, &path, &theirs, &mut lyon_out))
        });
    }
    group.finish();
}

criterion_group!(benches, strokes, strokes_at_equal_accuracy);
criterion_main!(benches);
