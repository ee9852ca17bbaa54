//! Tube checks measured independently of the crate: a uniform cardinal spline in f64 written
//! from the basis in the crate's docs, test curves, and the watertight check.

use std::collections::HashMap;

use cardinal_tess::tube::TubeMesh;
use cardinal_tess::{CurveBatch, Ends};

pub type V = [f64; 3];

pub fn sub(a: V, b: V) -> V {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
pub fn dot(a: V, b: V) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
pub fn cross(a: V, b: V) -> V {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
pub fn len(a: V) -> f64 {
    dot(a, a).sqrt()
}
pub fn angle(a: V, b: V) -> f64 {
    (dot(a, b) / (len(a) * len(b))).clamp(-1.0, 1.0).acos()
}
pub fn f64s(p: [f32; 3]) -> V {
    p.map(f64::from)
}

/// A uniform cardinal spline of tension k in f64, written from the basis in the crate's docs.
pub struct Curve {
    pub points: Vec<V>,
    pub k: f64,
    pub closed: bool,
}

impl Curve {
    pub fn segments(&self) -> usize {
        if self.closed { self.points.len() } else { self.points.len() - 1 }
    }
    /// Control point i, phantom points reflected (open) or wrapped (closed).
    pub fn p(&self, i: isize) -> V {
        let n = self.points.len() as isize;
        if self.closed {
            return self.points[i.rem_euclid(n) as usize];
        }
        let at = |j: isize| self.points[j as usize];
        if i < 0 {
            sub(at(0), sub(at(1), at(0)))
        } else if i >= n {
            sub(at(n - 1), sub(at(n - 2), at(n - 1)))
        } else {
            at(i)
        }
    }
    pub fn combine(&self, s: usize, w: [f64; 4]) -> V {
        let s = s as isize;
        let q = [self.p(s - 1), self.p(s), self.p(s + 1), self.p(s + 2)];
        std::array::from_fn(|c| (0..4).map(|i| w[i] * q[i][c]).sum())
    }
    pub fn point(&self, s: usize, u: f64) -> V {
        let k = self.k;
        let (u2, u3) = (u * u, u * u * u);
        self.combine(
            s,
            [
                -k * u + 2.0 * k * u2 - k * u3,
                1.0 + (k - 3.0) * u2 + (2.0 - k) * u3,
                k * u + (3.0 - 2.0 * k) * u2 + (k - 2.0) * u3,
                -k * u2 + k * u3,
            ],
        )
    }
    pub fn derivative(&self, s: usize, u: f64) -> V {
        let k = self.k;
        let u2 = u * u;
        self.combine(
            s,
            [
                -k + 4.0 * k * u - 3.0 * k * u2,
                2.0 * (k - 3.0) * u + 3.0 * (2.0 - k) * u2,
                k + 2.0 * (3.0 - 2.0 * k) * u + 3.0 * (k - 2.0) * u2,
                -2.0 * k * u + 3.0 * k * u2,
            ],
        )
    }
    /// The distance from `x` to the curve: dense samples, then a golden-section search around
    /// the nearest.
    pub fn distance(&self, x: V) -> f64 {
        let steps = 400;
        let mut best = (f64::INFINITY, 0, 0.0);
        for s in 0..self.segments() {
            for j in 0..=steps {
                let u = j as f64 / steps as f64;
                let d = len(sub(self.point(s, u), x));
                if d < best.0 {
                    best = (d, s, u);
                }
            }
        }
        let (_, s, u) = best;
        let h = 1.0 / steps as f64;
        let (mut a, mut b) = ((u - h).max(0.0), (u + h).min(1.0));
        let g = (5f64.sqrt() - 1.0) / 2.0;
        for _ in 0..80 {
            let (c, d) = (b - g * (b - a), a + g * (b - a));
            if len(sub(self.point(s, c), x)) < len(sub(self.point(s, d), x)) { b = d } else { a = c }
        }
        len(sub(self.point(s, (a + b) / 2.0), x))
    }
    /// The parameter (segment, u) of an along coordinate `segment + u` (the last point's is the
    /// segment count).
    pub fn param(&self, v: f32) -> (usize, f64) {
        let v = f64::from(v);
        let s = (v.floor() as usize).min(self.segments() - 1);
        (s, v - s as f64)
    }
    pub fn arc_length(&self) -> f64 {
        let mut l = 0.0;
        for s in 0..self.segments() {
            for j in 0..2000 {
                let (a, b) = (j as f64 / 2000.0, (j + 1) as f64 / 2000.0);
                l += len(sub(self.point(s, b), self.point(s, a)));
            }
        }
        l
    }
    pub fn batch(&self) -> CurveBatch {
        let pts: Vec<[f32; 3]> = self.points.iter().map(|p| p.map(|c| c as f32)).collect();
        let glam: Vec<glam::Vec3> = pts.iter().map(|p| glam::Vec3::from_array(*p)).collect();
        CurveBatch::from_curves([glam], if self.closed { Ends::Closed } else { Ends::Reflect }).unwrap()
    }
}

/// A helix of radius 2 (radius of curvature about 2.2), open.
pub fn helix() -> Curve {
    let points = (0..9).map(|i| i as f64 * 0.8).map(|a| [2.0 * a.cos(), 2.0 * a.sin(), 0.5 * a]).collect();
    Curve { points, k: 0.5, closed: false }
}

/// A straight run (collinear points, so the first segments are straight), then an inflection.
pub fn straight_then_s() -> Curve {
    let points = vec![
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [2.0, 0.0, 0.0],
        [3.0, 0.0, 0.0],
        [4.0, 1.0, 0.0],
        [5.0, 0.0, 0.0],
        [6.0, -1.0, 0.0],
        [7.0, 0.0, 0.0],
        [8.0, 0.0, 0.0],
        [9.0, 0.0, 0.0],
    ];
    Curve { points, k: 0.5, closed: false }
}

/// A closed, non-planar loop: its frame comes round twisted, so the seam needs spreading.
pub fn closed_loop() -> Curve {
    let points = vec![
        [3.0, 0.0, 0.0],
        [1.0, 2.5, 1.5],
        [-2.0, 2.0, -1.0],
        [-3.0, -0.5, 2.0],
        [-1.0, -3.0, 0.5],
        [1.5, -2.0, 2.5],
        [2.5, -1.0, -1.5],
    ];
    Curve { points, k: 0.5, closed: true }
}

/// The rings of a capless tube: (N + 1) vertices each, in order.
pub fn rings(m: &TubeMesh, n: usize) -> Vec<std::ops::Range<usize>> {
    assert_eq!(m.vertex_count() % (n + 1), 0);
    (0..m.vertex_count() / (n + 1)).map(|k| k * (n + 1)..(k + 1) * (n + 1)).collect()
}

/// Welds bit-identical positions, then checks every undirected edge is in exactly two
/// triangles and every directed edge in exactly one (consistent winding); returns the signed
/// volume.
pub fn check_watertight(m: &TubeMesh) -> f64 {
    let mut ids: HashMap<[u32; 3], u32> = HashMap::new();
    let weld: Vec<u32> = m
        .positions
        .iter()
        .map(|p| {
            let next = ids.len() as u32;
            *ids.entry(p.map(f32::to_bits)).or_insert(next)
        })
        .collect();
    let mut directed: HashMap<(u32, u32), u32> = HashMap::new();
    let mut volume = 0.0;
    for t in m.indices.chunks_exact(3) {
        let w = [weld[t[0] as usize], weld[t[1] as usize], weld[t[2] as usize]];
        assert!(w[0] != w[1] && w[1] != w[2] && w[0] != w[2], "degenerate triangle {t:?}");
        for e in 0..3 {
            *directed.entry((w[e], w[(e + 1) % 3])).or_default() += 1;
        }
        let [a, b, c] = [0, 1, 2].map(|i| f64s(m.positions[t[i] as usize]));
        volume += dot(a, cross(b, c)) / 6.0;
        // Front faces agree with the vertex normals: outward.
        let face = cross(sub(b, a), sub(c, a));
        let normal = (0..3)
            .map(|i| f64s(m.normals[t[i] as usize]))
            .fold([0.0; 3], |s, n| [s[0] + n[0], s[1] + n[1], s[2] + n[2]]);
        assert!(dot(face, normal) > 0.0, "triangle {t:?} faces inward");
    }
    for (&(a, b), &count) in &directed {
        assert_eq!(count, 1, "directed edge ({a}, {b}) used {count} times");
        assert_eq!(directed.get(&(b, a)), Some(&1), "edge ({a}, {b}) has no opposite: a hole");
    }
    volume
}

/// Each triangle as its three vertices' bits (position, normal, texcoord), sorted.
pub fn triangle_bits(m: &TubeMesh) -> Vec<[u32; 24]> {
    let vertex = |i: u32| {
        let i = i as usize;
        let mut v = [0u32; 8];
        for (k, c) in m.positions[i].iter().chain(&m.normals[i]).chain(&m.texcoords[i]).enumerate() {
            v[k] = c.to_bits();
        }
        v
    };
    let mut out: Vec<[u32; 24]> = m
        .indices
        .chunks_exact(3)
        .map(|t| {
            let mut b = [0u32; 24];
            for (k, &i) in t.iter().enumerate() {
                b[8 * k..8 * k + 8].copy_from_slice(&vertex(i));
            }
            b
        })
        .collect();
    out.sort_unstable();
    out
}
