//! The tube mesh: rings around each sample, quads between rings, caps at open ends.

use super::frames::{V3, add, cross, norm, reference_vectors, scale, sub, unit};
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
}

impl Sweeper {
    /// A sweeper for `options` (validated).
    pub fn new(options: &TubeOptions) -> Result<Self> {
        let n = options.radial_count()?;
        let around =
            (0..n).map(|j| std::f64::consts::TAU * f64::from(j) / f64::from(n)).map(|a| (a.cos(), a.sin())).collect();
        Ok(Sweeper { radius: f64::from(options.radius), n, caps: options.caps, along: options.along, around })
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
        let t = unit_tangents(samples, closed).ok_or(Error::DegenerateTubeCurve { curve })?;
        let x: Vec<V3> = samples.iter().map(|s| s.position).collect();
        let r = reference_vectors(&x, &t, closed);
        let caps = if closed { TubeCap::None } else { self.caps };
        let rings = samples.len() + usize::from(closed);
        let ring = self.n as usize + 1;
        let cap_vertices = match caps {
            TubeCap::None => 0,
            TubeCap::Flat => 2 * (ring + 1),
            TubeCap::Round => 2 * ((self.latitudes() - 1) * ring + 1),
        };
        let total = (mesh.vertex_count() + rings * ring + cap_vertices) as u64;
        if total > u64::from(u32::MAX) {
            return Err(Error::TubeTooLarge { vertices: total });
        }
        let base = mesh.vertex_count() as u32;
        let v = self.along_coordinates(samples, closed);
        for (i, s) in samples.iter().enumerate() {
            self.push_ring(mesh, s.position, t[i], r[i], v[i]);
        }
        if closed {
            // The seam: ring 0 again, bit for bit, with the along coordinate of a full turn.
            let start = base as usize;
            for j in 0..ring {
                mesh.positions.push(mesh.positions[start + j]);
                mesh.normals.push(mesh.normals[start + j]);
                mesh.texcoords.push([mesh.texcoords[start + j][0], v[samples.len()] as f32]);
            }
        }
        for k in 0..rings as u32 - 1 {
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

    /// Rings of a round cap from the tube's end ring to the pole: a quarter circle in N / 4 steps.
    fn latitudes(&self) -> usize {
        (self.n as usize).div_ceil(4).max(1)
    }

    fn ring_normal(&self, j: usize, t: V3, r: V3) -> V3 {
        let (c, s) = self.around[j % self.n as usize];
        add(scale(r, c), scale(cross(t, r), s))
    }

    fn push_ring(&self, mesh: &mut TubeMesh, x: V3, t: V3, r: V3, v: f64) {
        let start = mesh.vertex_count();
        for j in 0..self.n as usize {
            let normal = self.ring_normal(j, t, r);
            mesh.push(add(x, scale(normal, self.radius)), normal, [j as f64 / f64::from(self.n), v]);
        }
        // The seam's repeat: the first vertex's exact position and normal, around = 1.
        mesh.positions.push(mesh.positions[start]);
        mesh.normals.push(mesh.normals[start]);
        mesh.texcoords.push([1.0, v as f32]);
    }

    /// Two triangles per quad between ring `a` and the next ring `b` along +t (outward front).
    fn quads(&self, mesh: &mut TubeMesh, a: u32, b: u32) {
        for j in 0..self.n {
            let (a0, a1, b0, b1) = (a + j, a + j + 1, b + j, b + j + 1);
            mesh.indices.extend_from_slice(&[a0, a1, b0, a1, b1, b0]);
        }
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
            for j in 0..self.n as usize {
                let normal = add(scale(self.ring_normal(j, t, r), phi.cos()), scale(outward, phi.sin()));
                mesh.push(add(x, scale(normal, self.radius)), normal, [j as f64 / f64::from(self.n), arc(phi)]);
            }
            mesh.positions.push(mesh.positions[start as usize]);
            mesh.normals.push(mesh.normals[start as usize]);
            mesh.texcoords.push([1.0, arc(phi) as f32]);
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

    /// The texture coordinate along at every sample, plus one for a closed curve's seam repeat.
    fn along_coordinates(&self, samples: &[Sample], closed: bool) -> Vec<f64> {
        match self.along {
            Along::ArcLength => {
                let mut v = Vec::with_capacity(samples.len() + 1);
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
                v
            }
            Along::SegmentU => {
                let mut v: Vec<f64> = samples.iter().map(|s| s.param).collect();
                if closed {
                    v.push(samples[samples.len() - 1].param.floor() + 1.0);
                }
                v
            }
        }
    }
}

/// Unit tangents of `samples`; a zero one takes the bisector of the nearest non-zero ones
/// before and after it (wrapping round a closed curve), or the one that exists. `None` when
/// every tangent is zero.
fn unit_tangents(samples: &[Sample], closed: bool) -> Option<Vec<V3>> {
    let units: Vec<Option<V3>> = samples.iter().map(|s| unit(s.tangent)).collect();
    let last_known = units.iter().rev().find_map(|u| *u)?;
    let first_known = units.iter().find_map(|u| *u)?;
    let mut before = vec![None; units.len()];
    let mut carried = closed.then_some(last_known);
    for (i, u) in units.iter().enumerate() {
        before[i] = carried;
        carried = u.or(carried);
    }
    let mut after = vec![None; units.len()];
    let mut carried = closed.then_some(first_known);
    for (i, u) in units.iter().enumerate().rev() {
        after[i] = carried;
        carried = u.or(carried);
    }
    let tangents = units
        .iter()
        .enumerate()
        .map(|(i, u)| {
            u.unwrap_or_else(|| match (before[i], after[i]) {
                (Some(b), Some(a)) => unit(add(a, b)).unwrap_or(b),
                (Some(only), None) | (None, Some(only)) => only,
                (None, None) => first_known,
            })
        })
        .collect();
    Some(tangents)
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
