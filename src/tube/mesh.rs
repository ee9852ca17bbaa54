//! The tube mesh: rings around each sample, quads between rings, caps at open ends.

use super::frames::{V3, add, cross, scale, unit};
use super::sweep::SeamMeasure;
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

    pub(super) fn reserve(&mut self, vertices: usize, indices: usize) {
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
        })
    }

    /// Vertices per ring, N (the mesh's rings hold N + 1, the seam repeated).
    pub fn radial_count(&self) -> u32 {
        self.n
    }

    /// Appends the tube of one curve, numbered `curve` in errors: `samples` in order along it
    /// (a closed curve's first sample not repeated at the end). On an error the mesh is left as
    /// it was.
    pub fn add_curve(&self, mesh: &mut TubeMesh, curve: usize, samples: &[Sample], closed: bool) -> Result<()> {
        let first = samples.first().ok_or(Error::DegenerateTubeCurve { curve })?;
        if samples.iter().all(|s| s.position == first.position) || samples.iter().all(|s| unit(s.tangent).is_none()) {
            return Err(Error::DegenerateTubeCurve { curve });
        }
        let (vertices, indices) = self.counts(samples.len(), closed);
        let total = (mesh.vertex_count() + vertices) as u64;
        if total > u64::from(u32::MAX) {
            return Err(Error::TubeTooLarge { vertices: total });
        }
        mesh.reserve(vertices, indices);
        let seam = if closed { Some(SeamMeasure::of(samples, curve)?) } else { None };
        let mut sweep = self.start_curve(curve, seam);
        sweep.push(mesh, samples)?;
        sweep.finish(mesh)
    }

    /// The vertices and indices of the tube of a curve of `samples` samples (at least one).
    pub fn counts(&self, samples: usize, closed: bool) -> (usize, usize) {
        let (ring, n) = (self.n as usize + 1, self.n as usize);
        let rings = samples + usize::from(closed);
        let (cap_vertices, cap_triangles) = self.cap_counts(closed);
        (rings * ring + cap_vertices, 6 * (rings - 1) * n + 3 * cap_triangles)
    }

    /// The vertices and triangles of both caps of a curve (none on a closed one).
    pub(super) fn cap_counts(&self, closed: bool) -> (usize, usize) {
        let (ring, n) = (self.n as usize + 1, self.n as usize);
        match if closed { TubeCap::None } else { self.caps } {
            TubeCap::None => (0, 0),
            TubeCap::Flat => (2 * (ring + 1), 2 * n),
            // Per cap: M - 1 latitude rings and a pole; 2 N triangles a ring, N at the pole.
            TubeCap::Round => (2 * ((self.latitudes() - 1) * ring + 1), 2 * (2 * (self.latitudes() - 1) + 1) * n),
        }
    }

    pub(super) fn caps(&self) -> TubeCap {
        self.caps
    }

    pub(super) fn along(&self) -> Along {
        self.along
    }

    /// Writes the ring around `x` with frame (`t`, `r`) and along coordinate `v`; where it starts.
    pub(super) fn write_ring(&self, mesh: &mut TubeMesh, x: V3, t: V3, r: V3, v: f64) -> u32 {
        let at = mesh.vertex_count() as u32;
        self.push_ring(mesh, x, self.ring_normals(t, r), v);
        at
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
    pub(super) fn quads(&self, mesh: &mut TubeMesh, a: u32, b: u32) {
        // a + offset, plus b - a on ring b (wrapping: b may come before a).
        let to_b = b.wrapping_sub(a);
        let pattern = self.quad_offsets.iter().zip(&self.quad_on_b);
        mesh.indices.extend(pattern.map(|(&j, &on_b)| (a + j).wrapping_add(on_b & to_b)));
    }

    /// A disc at an end: centre and rim vertices of its own with the outward tangent as normal.
    pub(super) fn flat_cap(&self, mesh: &mut TubeMesh, ring_start: u32, end: (V3, V3, V3, V3, f64), at_end: bool) {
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
    pub(super) fn round_cap(&self, mesh: &mut TubeMesh, ring_start: u32, end: (V3, V3, V3, V3, f64), at_end: bool) {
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
