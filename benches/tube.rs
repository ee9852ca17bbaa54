//! Tube meshes on the CPU: `tube::tessellate` (rotation-minimizing frames by double reflection,
//! the centre line from the crate's SIMD path) against a sweep written the plain way, as
//! three.js's `TubeGeometry` is used with a `CatmullRomCurve3`: per sample, point, first and
//! second derivative evaluated afresh, a Frenet frame from them, a ring of N + 1 vertices.
//! Both make the same vertex and index counts (no caps) on 1000 curves of 9 points from a 3D
//! random walk, 16 samples per segment, N = 16, one thread for the sweep, both into a reused
//! mesh (and ours into a fresh one, as `tube::tessellate` makes). Throughput is in mesh vertices.
//!
//! `cargo bench --bench tube`

use criterion::{Criterion, Throughput, criterion_group, criterion_main};

use cardinal_tess::tube::{self, TubeMesh, TubeOptions};
use cardinal_tess::{CurveBatch, Ends, TessellateOptions};

const CURVES: usize = 1000;
const POINTS: usize = 9;
const SAMPLES: u32 = 16;
const N: u32 = 16;

fn walk() -> Vec<Vec<[f32; 3]>> {
    let mut state = 0x9e3779b97f4a7c15u64;
    let mut uniform = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64 - 0.5
    };
    (0..CURVES)
        .map(|_| {
            let mut p = [0.0f64; 3];
            (0..POINTS)
                .map(|_| {
                    p = [p[0] + 10.0 * uniform(), p[1] + 10.0 * uniform(), p[2] + 10.0 * uniform()];
                    p.map(|c| c as f32)
                })
                .collect()
        })
        .collect()
}

type V = [f32; 3];
fn sub(a: V, b: V) -> V {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn cross(a: V, b: V) -> V {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
fn unit(a: V) -> V {
    let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    if n > 0.0 { a.map(|c| c / n) } else { [1.0, 0.0, 0.0] }
}

/// The plain sweep: Catmull-Rom (k = 1/2, reflected ends) point, F' and F'' per sample, a
/// Frenet frame from them (normal along F'' minus its tangential part), a ring.
fn frenet_sweep(curves: &[Vec<[f32; 3]>], mesh: &mut TubeMesh) {
    mesh.clear();
    let k = 0.5f32;
    for pts in curves {
        let n = pts.len();
        let p = |i: isize| -> V {
            if i < 0 {
                sub(pts[0], sub(pts[1], pts[0]))
            } else if i as usize >= n {
                sub(pts[n - 1], sub(pts[n - 2], pts[n - 1]))
            } else {
                pts[i as usize]
            }
        };
        let base = mesh.vertex_count() as u32;
        let mut rings = 0u32;
        for s in 0..n - 1 {
            let q = [p(s as isize - 1), p(s as isize), p(s as isize + 1), p(s as isize + 2)];
            let last = if s == n - 2 { SAMPLES } else { SAMPLES - 1 };
            for j in 0..=last {
                let u = j as f32 / SAMPLES as f32;
                let (u2, u3) = (u * u, u * u * u);
                let w = [
                    -k * u + 2.0 * k * u2 - k * u3,
                    1.0 + (k - 3.0) * u2 + (2.0 - k) * u3,
                    k * u + (3.0 - 2.0 * k) * u2 + (k - 2.0) * u3,
                    -k * u2 + k * u3,
                ];
                let d = [
                    -k + 4.0 * k * u - 3.0 * k * u2,
                    2.0 * (k - 3.0) * u + 3.0 * (2.0 - k) * u2,
                    k + 2.0 * (3.0 - 2.0 * k) * u + 3.0 * (k - 2.0) * u2,
                    -2.0 * k * u + 3.0 * k * u2,
                ];
                let dd = [
                    4.0 * k - 6.0 * k * u,
                    2.0 * (k - 3.0) + 6.0 * (2.0 - k) * u,
                    2.0 * (3.0 - 2.0 * k) + 6.0 * (k - 2.0) * u,
                    -2.0 * k + 6.0 * k * u,
                ];
                let comb = |w: [f32; 4]| -> V { std::array::from_fn(|c| (0..4).map(|i| w[i] * q[i][c]).sum()) };
                let (x, t, a) = (comb(w), unit(comb(d)), comb(dd));
                let b = unit(cross(t, a));
                let nrm = cross(b, t);
                for r in 0..=N {
                    let theta = std::f32::consts::TAU * (r % N) as f32 / N as f32;
                    let (sin, cos) = theta.sin_cos();
                    let v: V = std::array::from_fn(|c| cos * nrm[c] + sin * b[c]);
                    mesh.positions.push(std::array::from_fn(|c| x[c] + 0.1 * v[c]));
                    mesh.normals.push(v);
                    mesh.texcoords.push([r as f32 / N as f32, u + s as f32]);
                }
                rings += 1;
            }
        }
        for ring in 0..rings - 1 {
            let (a, b) = (base + ring * (N + 1), base + (ring + 1) * (N + 1));
            for j in 0..N {
                mesh.indices.extend_from_slice(&[a + j, a + j + 1, b + j, a + j + 1, b + j + 1, b + j]);
            }
        }
    }
}

fn bench(c: &mut Criterion) {
    let curves = walk();
    let batch = CurveBatch::from_curves(
        curves.iter().map(|c| c.iter().map(|p| glam::Vec3::from_array(*p)).collect::<Vec<_>>()),
        Ends::Reflect,
    )
    .unwrap();
    let options = TessellateOptions::DEFAULT.with_samples(SAMPLES);
    let tube_options = TubeOptions::DEFAULT.with_radius(0.1).with_radial_segments(N);
    let ours = tube::tessellate(&batch, &options, &tube_options).unwrap();
    let mut plain = TubeMesh::new();
    frenet_sweep(&curves, &mut plain);
    assert_eq!((ours.vertex_count(), ours.indices.len()), (plain.vertex_count(), plain.indices.len()));
    eprintln!("tube bench: {} vertices, {} triangles per mesh", ours.vertex_count(), ours.triangle_count());
    let mut group = c.benchmark_group("tube_mesh");
    group.throughput(Throughput::Elements(ours.vertex_count() as u64));
    let mut reused = TubeMesh::new();
    group.bench_function("cardinal_tess_rmf", |b| {
        b.iter(|| tube::tessellate_into(&batch, &options, &tube_options, &mut reused).unwrap())
    });
    group.bench_function("plain_frenet_sweep", |b| b.iter(|| frenet_sweep(&curves, &mut plain)));
    // A fresh mesh per call (`tube::tessellate`): the allocation and first-touch cost included.
    group.bench_function("cardinal_tess_rmf_fresh_mesh", |b| {
        b.iter(|| tube::tessellate(&batch, &options, &tube_options).unwrap())
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
