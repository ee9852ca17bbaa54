//! The tube mesh: rings around each sample, quads between rings, caps at open ends.

use std::sync::Mutex;

use super::frames::{V3, add, cross, norm, scale, sub, sweep_frames, unit};
use super::{Along, TubeCap, TubeOptions};
use crate::error::{Error, Result};
use crate::spline::{CurveBatch, Dims, Ends, TessellateOptions};

/// A tube mesh: parallel vertex arrays and a `u32` triangle list, every curve in one mesh.
/// Triangles are wound counter-clockwise seen from outside (front faces outward).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TubeMesh {
    /// Vertex positions.
    pub positions: Vec<[f32; 3]>,
    /// Unit vertex normals, pointing out of the tube.
    pub normals: Vec<[f32; 3]>,
    /// Texture coordinates: around the ring in [0, 1] (0 and 1 at the seam vertex and its
    /// repeat), then along the curve (see [`Along`]).
    pub texcoords: Vec<[f32; 2]>,
    /// Three indices into the vertex arrays per triangle.
    pub indices: Vec<u32>,
}

impl TubeMesh {
    /// An empty mesh.
    pub fn new() -> Self {
        Self::default()
    }
    /// Empties the mesh, keeping its memory.
    pub fn clear(&mut self) {
        self.positions.clear();
        self.normals.clear();
        self.texcoords.clear();
        self.indices.clear();
    }
    /// Vertices held.
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }
    /// Triangles held.
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }
    /// Whether it holds no vertex.
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    fn reserve(&mut self, vertices: usize, indices: usize) {
        self.positions.reserve(vertices);
        self.normals.reserve(vertices);
        self.texcoords.reserve(vertices);
        self.indices.reserve(indices);
    }

    fn push(&mut self, p: V3, n: V3, uv: [f64; 2]) {
        self.positions.push(p.map(|v| v as f32));
        self.normals.push(n.map(|v| v as f32));
        self.texcoords.push(uv.map(|v| v as f32));
    }
}

/// One sample of a curve's centre line: position, dF/du (any length, zero allowed) and the
/// segment index plus u (`segment as f32 + u`, for [`Along::SegmentU`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// The point on the curve.
    pub position: V3,
    /// The derivative there (only its direction is used).
    pub tangent: V3,
    /// Segment plus u.
    pub param: f64,
}

/// Sweeps curves' samples into a [`TubeMesh`] (ring tables made once).
#[derive(Clone, Debug)]
pub struct Sweeper {
    radius: f64,
    n: u32,
    caps: TubeCap,
    along: Along,
    /// cos and sin of 2 pi j / N, j = 0..N.
    around: Vec<(f64, f64)>,
    /// The texture coordinate around of vertex j, j / N (in f64, then rounded), j = 0..N.
    around_uv: Vec<f32>,
    /// The quads between two rings a and b, per index (6 N, the order [`Sweeper::quads`]
    /// writes): its offset j or j + 1 from its ring's start, and all ones where that ring is b.
    quad_offsets: Vec<u32>,
    quad_on_b: Vec<u32>,
    scratch: ScratchCell,
}

impl Sweeper {
    /// A sweeper for `options` (validated).
    pub fn new(options: &TubeOptions) -> Result<Self> {
        let n = options.radial_count()?;
        let around =
            (0..n).map(|j| std::f64::consts::TAU * f64::from(j) / f64::from(n)).map(|a| (a.cos(), a.sin())).collect();
        let around_uv = (0..n).map(|j| (f64::from(j) / f64::from(n)) as f32).collect();
        let quad_offsets = (0..n).flat_map(|j| [j, j + 1, j, j + 1, j + 1, j]).collect();
        let quad_on_b = (0..n).flat_map(|_| [0, 0, u32::MAX, 0, u32::MAX, u32::MAX]).collect();
        Ok(Sweeper {
            radius: f64::from(options.radius),
            n,
            caps: options.caps,
            along: options.along,
            around,
            around_uv,
            quad_offsets,
            quad_on_b,
            scratch: ScratchCell::default(),
        })
    }

    /// Vertices per ring, N (the mesh's rings hold N + 1, the seam repeated).
    pub fn radial_count(&self) -> u32 {
        self.n
    }

    /// Appends the tube of one curve, numbered `curve` in errors: `samples` in order along it
    /// (a closed curve's first sample not repeated at the end).
    pub fn add_curve(&self, mesh: &mut TubeMesh, curve: usize, samples: &[Sample], closed: bool) -> Result<()> {
        let first = samples.first().ok_or(Error::DegenerateTubeCurve { curve })?;
        if samples.iter().all(|s| s.position == first.position) {
            return Err(Error::DegenerateTubeCurve { curve });
        }
        // This sweeper's buffers, or fresh ones while another thread holds them.
        let mut held = self.scratch.0.try_lock();
        let mut local = Scratch::default();
        let scratch = match held.as_deref_mut() {
            Ok(s) => s,
            Err(_) => &mut local,
        };
        let Scratch { x, t, r, v, known, after } = scratch;
        if !unit_tangents(samples, closed, [known, after], t) {
            return Err(Error::DegenerateTubeCurve { curve });
        }
        x.clear();
        x.extend(samples.iter().map(|s| s.position));
        let caps = if closed { TubeCap::None } else { self.caps };
        let ring = self.n as usize + 1;
        let (vertices, indices) = self.counts(samples.len(), closed);
        let total = (mesh.vertex_count() + vertices) as u64;
        if total > u64::from(u32::MAX) {
            return Err(Error::TubeTooLarge { vertices: total });
        }
        mesh.reserve(vertices, indices);
        let base = mesh.vertex_count() as u32;
        self.along_coordinates(samples, closed, v);
        // Each ring (and its quads to the ring before) as soon as its frame is known.
        sweep_frames(x, t, closed, r, |i, ri| {
            self.push_ring(mesh, samples[i].position, self.ring_normals(t[i], ri), v[i]);
            if i > 0 {
                let k = i as u32 - 1;
                self.quads(mesh, base + k * ring as u32, base + (k + 1) * ring as u32);
            }
        });
        if closed {
            // The seam: ring 0 again, bit for bit, with the along coordinate of a full turn.
            let start = base as usize;
            for j in 0..ring {
                mesh.positions.push(mesh.positions[start + j]);
                mesh.normals.push(mesh.normals[start + j]);
                mesh.texcoords.push([mesh.texcoords[start + j][0], v[samples.len()] as f32]);
            }
            let k = samples.len() as u32 - 1;
            self.quads(mesh, base + k * ring as u32, base + (k + 1) * ring as u32);
        }
        let last = samples.len() - 1;
        let last_ring = base + last as u32 * ring as u32;
        let end = |i: usize, outward: V3| (samples[i].position, outward, r[i], t[i], v[i]);
        match caps {
            TubeCap::None => {}
            TubeCap::Flat => {
                self.flat_cap(mesh, base, end(0, scale(t[0], -1.0)), false);
                self.flat_cap(mesh, last_ring, end(last, t[last]), true);
            }
            TubeCap::Round => {
                self.round_cap(mesh, base, end(0, scale(t[0], -1.0)), false);
                self.round_cap(mesh, last_ring, end(last, t[last]), true);
            }
        }
        Ok(())
    }

    /// The vertices and indices of the tube of a curve of `samples` samples (at least one).
    pub fn counts(&self, samples: usize, closed: bool) -> (usize, usize) {
        let (ring, n) = (self.n as usize + 1, self.n as usize);
        let rings = samples + usize::from(closed);
        let (cap_vertices, cap_triangles) = match if closed { TubeCap::None } else { self.caps } {
            TubeCap::None => (0, 0),
            TubeCap::Flat => (2 * (ring + 1), 2 * n),
            // Per cap: M - 1 latitude rings and a pole; 2 N triangles a ring, N at the pole.
            TubeCap::Round => (2 * ((self.latitudes() - 1) * ring + 1), 2 * (2 * (self.latitudes() - 1) + 1) * n),
        };
        (rings * ring + cap_vertices, 6 * (rings - 1) * n + 3 * cap_triangles)
    }

    /// Rings of a round cap from the tube's end ring to the pole: a quarter circle in N / 4 steps.
    fn latitudes(&self) -> usize {
        (self.n as usize).div_ceil(4).max(1)
    }

    /// The unit normals of a ring with frame (`t`, `r`): r cos + (t x r) sin at each angle.
    fn ring_normals(&self, t: V3, r: V3) -> impl Iterator<Item = V3> + Clone + '_ {
        let b = cross(t, r);
        self.around.iter().map(move |&(c, s)| add(scale(r, c), scale(b, s)))
    }

    /// A ring of N vertices around `x` with `normals`, then the seam's repeat; `v` along.
    fn push_ring(&self, mesh: &mut TubeMesh, x: V3, normals: impl Iterator<Item = V3> + Clone, v: f64) {
        let start = mesh.vertex_count();
        let radius = self.radius;
        // Three passes (each array written in one go); the normals are recomputed, not stored.
        mesh.positions.extend(normals.clone().map(|n| add(x, scale(n, radius)).map(|c| c as f32)));
        mesh.normals.extend(normals.map(|n| n.map(|c| c as f32)));
        let v32 = v as f32;
        mesh.texcoords.extend(self.around_uv.iter().map(|&u| [u, v32]));
        // The seam's repeat: the first vertex's exact position and normal, around = 1.
        mesh.positions.push(mesh.positions[start]);
        mesh.normals.push(mesh.normals[start]);
        mesh.texcoords.push([1.0, v32]);
    }

    /// Two triangles per quad between ring `a` and the next ring `b` along +t (outward front):
    /// a + j, a + j + 1, b + j, then a + j + 1, b + j + 1, b + j.
    fn quads(&self, mesh: &mut TubeMesh, a: u32, b: u32) {
        // a + offset, plus b - a on ring b (wrapping: b may come before a).
        let to_b = b.wrapping_sub(a);
        let pattern = self.quad_offsets.iter().zip(&self.quad_on_b);
        mesh.indices.extend(pattern.map(|(&j, &on_b)| (a + j).wrapping_add(on_b & to_b)));
    }

    /// A disc at an end: centre and rim vertices of its own with the outward tangent as normal.
    fn flat_cap(&self, mesh: &mut TubeMesh, ring_start: u32, end: (V3, V3, V3, V3, f64), at_end: bool) {
        let (x, outward, _, _, v) = end;
        let centre = mesh.vertex_count() as u32;
        mesh.push(x, outward, [0.5, v]);
        let normal = outward.map(|c| c as f32);
        for j in 0..=self.n {
            let p = mesh.positions[(ring_start + j) as usize];
            let uv = mesh.texcoords[(ring_start + j) as usize];
            mesh.positions.push(p);
            mesh.normals.push(normal);
            mesh.texcoords.push(uv);
        }
        for j in 0..self.n {
            let (a, b) = (centre + 1 + j, centre + 2 + j);
            let tri = if at_end { [centre, a, b] } else { [centre, b, a] };
            mesh.indices.extend_from_slice(&tri);
        }
    }

    /// A hemisphere at an end: latitude rings from the tube's end ring to a pole.
    fn round_cap(&self, mesh: &mut TubeMesh, ring_start: u32, end: (V3, V3, V3, V3, f64), at_end: bool) {
        let (x, outward, r, t, v) = end;
        let m = self.latitudes();
        let step = std::f64::consts::FRAC_PI_2 / m as f64;
        let arc = |phi: f64| match self.along {
            Along::ArcLength if at_end => v + self.radius * phi,
            Along::ArcLength => v - self.radius * phi,
            Along::SegmentU => v,
        };
        let mut previous = ring_start;
        for k in 1..m {
            let phi = step * k as f64;
            let start = mesh.vertex_count() as u32;
            let (cos, sin) = (phi.cos(), phi.sin());
            let normals = self.ring_normals(t, r).map(move |n| add(scale(n, cos), scale(outward, sin)));
            self.push_ring(mesh, x, normals, arc(phi));
            if at_end {
                self.quads(mesh, previous, start);
            } else {
                self.quads(mesh, start, previous);
            }
            previous = start;
        }
        let pole = mesh.vertex_count() as u32;
        mesh.push(add(x, scale(outward, self.radius)), outward, [0.5, arc(std::f64::consts::FRAC_PI_2)]);
        for j in 0..self.n {
            let (a, b) = (previous + j, previous + j + 1);
            let tri = if at_end { [a, b, pole] } else { [b, a, pole] };
            mesh.indices.extend_from_slice(&tri);
        }
    }

    /// The texture coordinate along at every sample, plus one for a closed curve's seam repeat,
    /// into `v`.
    fn along_coordinates(&self, samples: &[Sample], closed: bool, v: &mut Vec<f64>) {
        v.clear();
        match self.along {
            Along::ArcLength => {
                let mut s = 0.0;
                v.push(0.0);
                for w in samples.windows(2) {
                    s += norm(sub(w[1].position, w[0].position));
                    v.push(s);
                }
                if closed {
                    s += norm(sub(samples[0].position, samples[samples.len() - 1].position));
                    v.push(s);
                }
            }
            Along::SegmentU => {
                v.extend(samples.iter().map(|s| s.param));
                if closed {
                    v.push(samples[samples.len() - 1].param.floor() + 1.0);
                }
            }
        }
    }
}

/// Unit tangents of `samples` into `t`; a zero one takes the bisector of the nearest non-zero
/// ones before and after it (wrapping round a closed curve), or the one that exists. False
/// when every tangent is zero. `known` and `after` are scratch.
fn unit_tangents(samples: &[Sample], closed: bool, scratch: [&mut Vec<Option<V3>>; 2], t: &mut Vec<V3>) -> bool {
    let [known, after] = scratch;
    known.clear();
    known.extend(samples.iter().map(|s| unit(s.tangent)));
    t.clear();
    let Some(last_known) = known.iter().rev().find_map(|u| *u) else { return false };
    let first_known = known.iter().find_map(|u| *u).expect("one is known");
    // The nearest known tangent after each sample (only needed, and made, when one is zero).
    after.clear();
    if known.iter().any(Option::is_none) {
        after.resize(known.len(), None);
        let mut carried = closed.then_some(first_known);
        for (i, u) in known.iter().enumerate().rev() {
            after[i] = carried;
            carried = u.or(carried);
        }
    }
    let mut before = closed.then_some(last_known);
    for (i, u) in known.iter().enumerate() {
        t.push(u.unwrap_or_else(|| match (before, after[i]) {
            (Some(b), Some(a)) => unit(add(a, b)).unwrap_or(b),
            (Some(only), None) | (None, Some(only)) => only,
            (None, None) => first_known,
        }));
        before = u.or(before);
    }
    true
}

/// Buffers of one curve's sweep, kept by a [`Sweeper`] between curves.
#[derive(Debug, Default)]
struct Scratch {
    /// Positions, unit tangents, reference vectors and along coordinates of the samples.
    x: Vec<V3>,
    t: Vec<V3>,
    r: Vec<V3>,
    v: Vec<f64>,
    /// The samples' unit tangents where they are not zero, and the nearest such after each.
    known: Vec<Option<V3>>,
    after: Vec<Option<V3>>,
}

/// A sweeper's [`Scratch`], locked per curve (a clone starts empty).
#[derive(Debug, Default)]
struct ScratchCell(Mutex<Scratch>);

impl Clone for ScratchCell {
    fn clone(&self) -> Self {
        Self::default()
    }
}

/// The tube mesh of every curve of `batch`: the centre line tessellated with `options` (or in
/// tolerance mode, see [`TubeOptions::tolerance`]) on the CPU, then swept. 2D curves lie at z = 0.
pub fn tessellate(batch: &CurveBatch, options: &TessellateOptions, tube: &TubeOptions) -> Result<TubeMesh> {
    let mut mesh = TubeMesh::new();
    tessellate_into(batch, options, tube, &mut mesh)?;
    Ok(mesh)
}

/// As [`tessellate`], into `mesh` (emptied first, its memory reused across frames).
pub fn tessellate_into(
    batch: &CurveBatch,
    options: &TessellateOptions,
    tube: &TubeOptions,
    mesh: &mut TubeMesh,
) -> Result<()> {
    mesh.clear();
    let sweeper = Sweeper::new(tube)?;
    if batch.dims() == Dims::D4 {
        return Err(Error::TubeNeeds3d(4));
    }
    let line = crate::cpu::tessellate_parallel(batch, &tube.centre_line(options))?;
    let d = batch.dims().count();
    let tangents = line.tangents().expect("tangents were asked for");
    let lift = |v: &[f32]| -> V3 { [f64::from(v[0]), f64::from(v[1]), if d == 3 { f64::from(v[2]) } else { 0.0 }] };
    let mut samples = Vec::new();
    let offsets = line.curve_offsets();
    // The whole mesh's memory at once (a fresh mesh would otherwise grow, copying, curve by curve).
    let (mut vertices, mut indices) = (0, 0);
    for (c, &ends) in batch.ends().iter().enumerate() {
        let points = offsets[c + 1] - offsets[c];
        if points > 0 {
            let (v, i) = sweeper.counts(points, ends == Ends::Closed);
            (vertices, indices) = (vertices + v, indices + i);
        }
    }
    // (Past u32 indices the sweep refuses the mesh: nothing to reserve for.)
    if vertices <= u32::MAX as usize {
        mesh.reserve(vertices, indices);
    }
    for (c, &ends) in batch.ends().iter().enumerate() {
        samples.clear();
        let first = offsets[c];
        for (k, (segment, u, p)) in line.curve_points(c).enumerate() {
            let i = first + k;
            let tangent = lift(&tangents[i * d..(i + 1) * d]);
            samples.push(Sample { position: lift(p), tangent, param: segment as f64 + f64::from(u) });
        }
        sweeper.add_curve(mesh, c, &samples, ends == Ends::Closed)?;
    }
    Ok(())
}
