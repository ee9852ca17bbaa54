//! The CPU stroke mesh: see the module docs of [`crate::stroke`] for the geometry.

use glam::Vec2;

use super::{LineCap, LineJoin, StrokeOptions};
use crate::bezier::{Beziers, to_bezier};
use crate::error::{Error, Result};
use crate::spline::{CurveBatch, Dims, Ends, TessellateOptions};

/// One vertex of a stroke mesh, 24 bytes: what a fragment shader needs to antialias and to
/// pattern along the curve.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct StrokeVertex {
    /// (x, y).
    pub position: [f32; 2],
    /// Signed distance across the stroke, in [-w / 2, w / 2]: + on the left of the direction of
    /// travel, - on the right, 0 on the centre line (and at the centre of joins and caps; their
    /// rim vertices have |distance| = w / 2). Interpolated, its magnitude is the distance to the
    /// centre line to within the tolerance, so `w / 2 - |distance|` is the distance to the edge.
    pub distance: f32,
    /// The parameter u in [0, 1] along `segment` of the point the vertex belongs to.
    pub u: f32,
    /// The segment, counted over the whole batch (curve after curve).
    pub segment: u32,
    /// The curve, counted in the batch.
    pub curve: u32,
}

/// A stroke's triangles: vertices and a triangle list of `u32` indices, every curve in one mesh.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StrokeMesh {
    /// The vertices.
    pub vertices: Vec<StrokeVertex>,
    /// Three indices into `vertices` per triangle.
    pub indices: Vec<u32>,
}

impl StrokeMesh {
    /// An empty mesh.
    pub fn new() -> Self {
        Self::default()
    }
    /// Empties the mesh, keeping its memory.
    pub fn clear(&mut self) {
        self.vertices.clear();
        self.indices.clear();
    }
    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }
}

/// Strokes every curve of a 2D `batch` (shaped by `options`'s tension, alpha and end modes;
/// its sampling fields are not used: the stroke samples for its own tolerance) on the CPU.
pub fn tessellate(batch: &CurveBatch, options: &TessellateOptions, stroke: &StrokeOptions) -> Result<StrokeMesh> {
    if batch.dims() != Dims::D2 {
        return Err(Error::StrokeNeeds2d(batch.dims().count()));
    }
    stroke.validate()?;
    let beziers = to_bezier(batch, options)?;
    let closed: Vec<bool> = batch.ends().iter().map(|&e| e == Ends::Closed).collect();
    let mut mesh = StrokeMesh::new();
    stroke_beziers(&beziers, &closed, stroke, &mut mesh)?;
    Ok(mesh)
}

/// Appends the stroke of every curve of 2D `beziers` to `mesh`; `closed[c]` (one per curve) says whether curve
/// `c` is closed (its last segment ends at its first point: no caps, joined there).
pub fn stroke_beziers(beziers: &Beziers, closed: &[bool], stroke: &StrokeOptions, mesh: &mut StrokeMesh) -> Result<()> {
    if beziers.dims() != Dims::D2 {
        return Err(Error::StrokeNeeds2d(beziers.dims().count()));
    }
    let mut stroker = Stroker::new(stroke)?;
    check_closed_flags(beziers, closed)?;
    let offsets = beziers.curve_segments();
    let mut segments = Vec::new();
    for c in 0..beziers.curve_count() {
        segments.clear();
        for s in offsets[c]..offsets[c + 1] {
            let b = beziers.segment(s).expect("segment in range");
            segments.push(std::array::from_fn(|i| [b[i][0], b[i][1]]));
        }
        let is_closed = closed[c];
        let (start, end) = if is_closed { (RunStart::Closed, RunEnd::Closed) } else { (RunStart::Cap, RunEnd::Cap) };
        stroker.add_run(mesh, &segments, offsets[c] as u32, c as u32, start, end);
    }
    Ok(())
}

/// `closed` must give one flag per curve of `beziers` ([`Error::LengthMismatch`] otherwise).
pub(crate) fn check_closed_flags(beziers: &Beziers, closed: &[bool]) -> Result<()> {
    if closed.len() != beziers.curve_count() {
        return Err(Error::LengthMismatch {
            what: "closed flags (one per curve)",
            expected: beziers.curve_count(),
            found: closed.len(),
        });
    }
    Ok(())
}

/// How a run of segments starts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RunStart {
    /// With the start cap of the options.
    Cap,
    /// Nothing at the start: it goes on from a piece stroked before, whose tangent direction
    /// there was this (`None`: none was known); a join is made when the directions differ.
    After(Option<[f32; 2]>),
    /// The run is a closed curve: it starts where it ends, joined there.
    Closed,
}

/// How a run of segments ends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RunEnd {
    /// With the end cap of the options.
    Cap,
    /// Nothing at the end: a later piece goes on from here.
    Open,
    /// The run is a closed curve (use with [`RunStart::Closed`]).
    Closed,
    /// Nothing at the end but a join to this direction (`None`: none) when it differs: the last
    /// piece of a closed curve cut into pieces, joined to its first piece's start direction.
    Join(Option<[f32; 2]>),
}

/// The tangent directions a run starts and ends with (`None` for a run of points only): what a
/// following piece's [`RunStart::After`] and a closed curve's [`RunEnd::Join`] take.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RunDirections {
    /// At its first point.
    pub first: Option<[f32; 2]>,
    /// At its last point.
    pub last: Option<[f32; 2]>,
}

/// The deepest halving of a step to bound the tangent's turn on it (2^-14 of the step): deeper
/// than that the turn is a cusp and gets a round join.
const MAX_DEPTH: u32 = 14;

/// Strokes runs of cubic Bézier segments into a mesh: the builder behind [`tessellate`].
#[derive(Clone, Debug)]
pub struct Stroker {
    h: f32,
    join: LineJoin,
    miter_limit: f32,
    start_cap: LineCap,
    end_cap: LineCap,
    /// 1 / (4T): Wang's bound for the centre at T / 2 is n^2 >= M / (4T).
    wang_scale: f32,
    /// cos of half the largest turn per step: each half of a step turns at most that.
    cos_half_turn: f32,
    /// The angle of one chord of a round join or cap.
    round_step: f32,
    /// Tangent turns below this sine (times h) are continued without a join.
    join_sine: f32,
    /// The steps still to halve (kept to allocate once).
    stack: Vec<(f32, u32, Option<Vec2>)>,
}

/// The last vertex pair of the strip being built.
#[derive(Clone, Copy, Debug)]
struct Pair {
    left: u32,
    point: Vec2,
    dir: Vec2,
}

/// A segment: its control points' differences (for tangents, accurate however short the segment
/// is beside its coordinates) and the polynomial a + b u + c u^2 + d u^3 (for points).
#[derive(Clone, Copy, Debug)]
struct Cubic {
    a: Vec2,
    b: Vec2,
    c: Vec2,
    d: Vec2,
    end: Vec2,
    /// B1 - B0, B2 - B1, B3 - B2.
    deltas: [Vec2; 3],
    /// B1 - B0, B2 - B0, B3 - B0 and B3 - B2, B3 - B1, B3 - B0: the end tangents' fallbacks.
    starts: [Vec2; 3],
    ends: [Vec2; 3],
    /// Below this squared length F' (or F'') counts as vanished: 1e-12 of the largest squared
    /// difference (made once: every step asks).
    vanished: f32,
    /// The differences (`deltas`, `starts`, `ends`) are kept times 2^k (see [`unit_exponent`]).
    k: i32,
    segment: u32,
}

impl Cubic {
    fn new(p: &[[f32; 2]; 4], segment: u32) -> Self {
        let [p0, p1, p2, p3] = p.map(Vec2::from_array);
        let (deltas, starts, ends) =
            ([p1 - p0, p2 - p1, p3 - p2], [p1 - p0, p2 - p0, p3 - p0], [p3 - p2, p3 - p1, p3 - p0]);
        let largest = deltas.iter().chain(&starts).chain(&ends).map(|v| v.abs().max_element()).fold(0.0, f32::max);
        let k = unit_exponent(largest);
        let [deltas, starts, ends] = [deltas, starts, ends].map(|vs| vs.map(|v| scaled(v, k)));
        Cubic {
            a: p0,
            b: 3.0 * (p1 - p0),
            c: 3.0 * (p2 - 2.0 * p1 + p0),
            d: p3 - 3.0 * p2 + 3.0 * p1 - p0,
            end: p3,
            deltas,
            starts,
            ends,
            vanished: deltas[0].length_squared().max(deltas[1].length_squared()).max(deltas[2].length_squared())
                * 1e-12,
            k,
            segment,
        }
    }
    /// |v| without leaving f32's range in its square (see [`unit_exponent`]).
    fn length(&self, v: Vec2) -> f32 {
        scaled(Vec2::new(scaled(v, self.k).length(), 0.0), -self.k).x
    }
    fn point(&self, u: f32) -> Vec2 {
        if u >= 1.0 {
            return self.end;
        }
        self.a + u * (self.b + u * (self.c + u * self.d))
    }
    /// The unit tangent direction at u. At the ends the first control point that differs from
    /// the end one gives it exactly (so a zero-speed end, B1 = B0 as tension 0 makes, takes the
    /// direction it leaves or arrives in); inside, F' from the differences, or where F' vanishes
    /// (a cusp) that of F''.
    fn direction(&self, u: f32) -> Option<Vec2> {
        let pick = |candidates: &[Vec2; 3]| candidates.iter().find(|v| **v != Vec2::ZERO).map(|v| v.normalize());
        if u <= 0.0 {
            return pick(&self.starts);
        }
        if u >= 1.0 {
            return pick(&self.ends);
        }
        let [d0, d1, d2] = self.deltas;
        let v = 1.0 - u;
        let velocity = (v * v) * d0 + (2.0 * u * v) * d1 + (u * u) * d2;
        if velocity.length_squared() > self.vanished {
            return Some(velocity.normalize());
        }
        let second = v * (d1 - d0) + u * (d2 - d1);
        if second.length_squared() > self.vanished {
            return Some(second.normalize());
        }
        pick(&self.starts)
    }
    fn is_point(&self) -> bool {
        self.starts[2] == Vec2::ZERO && self.deltas[0] == Vec2::ZERO && self.deltas[2] == Vec2::ZERO
    }
}

/// The power of two k that brings `largest` (a segment's largest |difference|) to [0.5, 1)
/// where squares of such differences would leave f32's normal range (`largest` past 2^±40),
/// else 0. Directions and lengths are computed on differences times 2^k: exactly the unscaled
/// ones where those stay in range (scaling by a power of two commutes with every rounding), and
/// the same decisions at every scale, from 1e-30 to 1e30 (the GPU pass does the same with
/// `frexp` and `ldexp`).
fn unit_exponent(largest: f32) -> i32 {
    const WINDOW: std::ops::RangeInclusive<f32> = 9.094947e-13..=1.0995116e12; // 2^-40..=2^40
    if !largest.is_normal() || WINDOW.contains(&largest) {
        return 0;
    }
    // largest = f * 2^e with f in [0.5, 1), as frexp has it.
    let e = ((largest.to_bits() >> 23) & 0xff) as i32 - 126;
    -e
}

/// `v` times 2^k, exactly (in two steps, so that neither factor leaves f32's normal range).
fn scaled(v: Vec2, k: i32) -> Vec2 {
    let power = |k: i32| f32::from_bits(((k + 127) as u32) << 23);
    v * power(k / 2) * power(k - k / 2)
}

fn left(d: Vec2) -> Vec2 {
    Vec2::new(-d.y, d.x)
}

impl Stroker {
    /// A stroker for `options` (validated).
    pub fn new(options: &StrokeOptions) -> Result<Self> {
        options.validate()?;
        let h = options.width * 0.5;
        let t = options.tolerance;
        // h (1 - cos(theta / 2)) = T / 2 for the offset's share, at most a quarter turn a step.
        let theta = if t * 0.5 < h { 2.0 * (1.0 - 0.5 * t / h).acos() } else { std::f32::consts::FRAC_PI_2 };
        let theta = theta.min(std::f32::consts::FRAC_PI_4);
        let round = if t < h { 2.0 * (1.0 - t / h).acos() } else { std::f32::consts::FRAC_PI_2 };
        Ok(Stroker {
            h,
            join: options.join,
            miter_limit: options.miter_limit,
            start_cap: options.start_cap,
            end_cap: options.end_cap,
            wang_scale: 1.0 / (4.0 * t),
            cos_half_turn: (theta * 0.5).cos(),
            round_step: round.clamp(1e-3, std::f32::consts::FRAC_PI_2),
            join_sine: (0.25 * t / h).min(0.01),
            stack: Vec::new(),
        })
    }

    /// The f32 constants the GPU stroke pass (src/gpu/stroke/mesh.rs) mirrors, so its counts
    /// are these: h, Wang's scale, cos of the half turn, the round step, the join sine.
    pub(crate) fn constants(&self) -> [f32; 5] {
        [self.h, self.wang_scale, self.cos_half_turn, self.round_step, self.join_sine]
    }

    /// Appends the stroke of one run of consecutive Bézier segments (each B0..B3, the next
    /// starting where one ends) to `mesh`; `first_segment` numbers its first segment and `curve`
    /// its curve in the vertices. Returns its tangent directions at both ends.
    pub fn add_run(
        &mut self,
        mesh: &mut StrokeMesh,
        segments: &[[[f32; 2]; 4]],
        first_segment: u32,
        curve: u32,
        start: RunStart,
        end: RunEnd,
    ) -> RunDirections {
        let mut first: Option<Pair> = None;
        let mut last: Option<Pair> = None;
        let mut last_cubic = None;
        for (i, p) in segments.iter().enumerate() {
            let cubic = Cubic::new(p, first_segment + i as u32);
            if cubic.is_point() {
                continue;
            }
            let Some(d0) = cubic.direction(0.0) else { continue };
            let pair = match last {
                Some(prev) if self.continues(prev.dir, d0) => prev,
                Some(prev) => {
                    self.join(mesh, prev.point, prev.dir, d0, curve, cubic.segment, 0.0);
                    self.pair(mesh, cubic.a, d0, curve, cubic.segment, 0.0)
                }
                None => {
                    let pair = self.pair(mesh, cubic.a, d0, curve, cubic.segment, 0.0);
                    if let RunStart::After(Some(incoming)) = start
                        && !self.continues(Vec2::from_array(incoming), d0)
                    {
                        self.join(mesh, cubic.a, Vec2::from_array(incoming), d0, curve, cubic.segment, 0.0);
                    }
                    first = Some(pair);
                    pair
                }
            };
            last = Some(self.segment(mesh, &cubic, pair, curve));
            last_cubic = Some(cubic);
        }
        let (Some(first), Some(last)) = (first, last) else {
            // Nothing but points: a dot for open runs with round or square caps.
            if start == RunStart::Cap
                && end == RunEnd::Cap
                && let Some(p) = segments.first()
            {
                let (at, segment) = (Vec2::from_array(p[0]), first_segment);
                self.cap(mesh, at, Vec2::X, self.start_cap, curve, segment, 0.0);
                self.cap(mesh, at, -Vec2::X, self.end_cap, curve, segment, 0.0);
            }
            return RunDirections::default();
        };
        let cubic = last_cubic.expect("a segment was stroked");
        match end {
            RunEnd::Closed if self.continues(last.dir, first.dir) => {
                // Seamless: the last step ends on the first pair itself.
                let (old_left, old_right) = (last.left, last.left + 1);
                let n = mesh.indices.len();
                for index in &mut mesh.indices[n - 6..] {
                    if *index == old_left {
                        *index = first.left;
                    } else if *index == old_right {
                        *index = first.left + 1;
                    }
                }
                if last.left as usize + 2 == mesh.vertices.len() {
                    mesh.vertices.truncate(last.left as usize);
                }
            }
            RunEnd::Closed => self.join(mesh, last.point, last.dir, first.dir, curve, cubic.segment, 1.0),
            RunEnd::Cap => self.cap(mesh, last.point, last.dir, self.end_cap, curve, cubic.segment, 1.0),
            RunEnd::Join(Some(to)) if !self.continues(last.dir, Vec2::from_array(to)) => {
                self.join(mesh, last.point, last.dir, Vec2::from_array(to), curve, cubic.segment, 1.0)
            }
            RunEnd::Open | RunEnd::Join(_) => {}
        }
        if start == RunStart::Cap {
            let segment =
                first_segment + segments.iter().position(|p| !Cubic::new(p, 0).is_point()).unwrap_or(0) as u32;
            self.cap(mesh, first.point, -first.dir, self.start_cap, curve, segment, 0.0);
        }
        RunDirections { first: Some(first.dir.to_array()), last: Some(last.dir.to_array()) }
    }

    /// Whether going from direction `a` to `b` needs no join: within the tolerance's share.
    fn continues(&self, a: Vec2, b: Vec2) -> bool {
        a.dot(b) > 0.0 && a.perp_dot(b).abs() <= self.join_sine
    }

    /// The steps of one segment from `pair` (at u = 0) to u = 1; returns the pair at its end.
    fn segment(&mut self, mesh: &mut StrokeMesh, cubic: &Cubic, mut pair: Pair, curve: u32) -> Pair {
        let second = cubic.length(2.0 * cubic.c).max(cubic.length(2.0 * cubic.c + 6.0 * cubic.d));
        let n = (second * self.wang_scale).sqrt().ceil().clamp(1.0, 65536.0) as u32;
        let step = 1.0 / n as f32;
        let mut stack = std::mem::take(&mut self.stack);
        let mut u = 0.0f32;
        for j in 0..n {
            let target = if j + 1 == n { 1.0 } else { (j + 1) as f32 * step };
            stack.push((target, 0, None));
            // Each entry carries the direction at its end once known (a split knows its middle's),
            // so no direction is computed twice; the end's is only asked when the middle passes.
            while let Some((ub, depth, known)) = stack.pop() {
                let um = 0.5 * (u + ub);
                let Some(tm) = cubic.direction(um) else { continue };
                let first_half = pair.dir.dot(tm) >= self.cos_half_turn;
                if !first_half && depth < MAX_DEPTH {
                    stack.push((ub, depth + 1, known));
                    stack.push((um, depth + 1, Some(tm)));
                    continue;
                }
                let Some(tb) = known.or_else(|| cubic.direction(ub)) else { continue };
                let smooth = first_half && tm.dot(tb) >= self.cos_half_turn;
                if smooth || depth >= MAX_DEPTH {
                    let point = cubic.point(ub);
                    if smooth {
                        pair = self.step(mesh, pair, point, tb, curve, cubic.segment, ub);
                    } else {
                        // A cusp: the tangent turns within a sliver; a round join there.
                        pair = self.step(mesh, pair, point, pair.dir, curve, cubic.segment, ub);
                        self.round_join(mesh, point, pair.dir, tb, curve, cubic.segment, ub);
                        pair = self.pair(mesh, point, tb, curve, cubic.segment, ub);
                    }
                    u = ub;
                } else {
                    stack.push((ub, depth + 1, Some(tb)));
                    stack.push((um, depth + 1, Some(tm)));
                }
            }
        }
        self.stack = stack;
        pair
    }

    /// A new vertex pair at `point` across direction `dir`.
    fn pair(&self, mesh: &mut StrokeMesh, point: Vec2, dir: Vec2, curve: u32, segment: u32, u: f32) -> Pair {
        let left_index = mesh.vertices.len() as u32;
        let offset = left(dir) * self.h;
        let vertex = |p: Vec2, distance: f32| StrokeVertex { position: p.to_array(), distance, u, segment, curve };
        mesh.vertices.push(vertex(point + offset, self.h));
        mesh.vertices.push(vertex(point - offset, -self.h));
        Pair { left: left_index, point, dir }
    }

    /// A new pair and the quad from `from` to it.
    #[allow(clippy::too_many_arguments)]
    fn step(
        &self,
        mesh: &mut StrokeMesh,
        from: Pair,
        point: Vec2,
        dir: Vec2,
        curve: u32,
        segment: u32,
        u: f32,
    ) -> Pair {
        let to = self.pair(mesh, point, dir, curve, segment, u);
        let (l0, r0, l1, r1) = (from.left, from.left + 1, to.left, to.left + 1);
        mesh.indices.extend_from_slice(&[l0, r0, l1, r0, r1, l1]);
        to
    }

    /// The join at `at` from direction `d0` to `d1`, on the outer side.
    #[allow(clippy::too_many_arguments)]
    fn join(&self, mesh: &mut StrokeMesh, at: Vec2, d0: Vec2, d1: Vec2, curve: u32, segment: u32, u: f32) {
        match self.join {
            LineJoin::Round => self.round_join(mesh, at, d0, d1, curve, segment, u),
            LineJoin::Miter | LineJoin::Bevel => {
                let (sign, o0, o1) = self.outer(d0, d1);
                let base = mesh.vertices.len() as u32;
                let vertex =
                    |p: Vec2, distance: f32| StrokeVertex { position: p.to_array(), distance, u, segment, curve };
                mesh.vertices.push(vertex(at, 0.0));
                mesh.vertices.push(vertex(at + o0 * self.h, sign * self.h));
                mesh.vertices.push(vertex(at + o1 * self.h, sign * self.h));
                // Miter ratio 1 / cos(phi / 2), with cos(phi / 2) = sqrt((1 + cos phi) / 2).
                let cos_phi = d0.dot(d1);
                let half_cos = (0.5 * (1.0 + cos_phi)).max(0.0).sqrt();
                if self.join == LineJoin::Miter && half_cos * self.miter_limit >= 1.0 && half_cos > 0.0 {
                    let tip = at + (o0 + o1) * (self.h / (1.0 + cos_phi));
                    mesh.vertices.push(vertex(tip, sign * self.h));
                    mesh.indices.extend_from_slice(&[base, base + 1, base + 3, base, base + 3, base + 2]);
                } else {
                    mesh.indices.extend_from_slice(&[base, base + 1, base + 2]);
                }
            }
        }
    }

    /// The outer side of a turn from `d0` to `d1`: its sign of distance and its two normals.
    fn outer(&self, d0: Vec2, d1: Vec2) -> (f32, Vec2, Vec2) {
        // A left turn (counter-clockwise) opens on the right. A reversal's side is a tie that
        // rounding noise would break (near a cusp a direction is a small difference of large
        // terms: the GPU's f32 Béziers against the CPU's f64 ones turn it by some 1e-3): within
        // the join sine of one the left is taken, which strays less than T / 4 from either side.
        let sine = d0.perp_dot(d1);
        let left_turn = sine > 0.0 && !(d0.dot(d1) < 0.0 && sine <= self.join_sine);
        if left_turn { (-1.0, -left(d0), -left(d1)) } else { (1.0, left(d0), left(d1)) }
    }

    /// A fan on the outer side of the turn from `d0` to `d1` (through `d0`'s forward direction
    /// on a reversal).
    #[allow(clippy::too_many_arguments)]
    fn round_join(&self, mesh: &mut StrokeMesh, at: Vec2, d0: Vec2, d1: Vec2, curve: u32, segment: u32, u: f32) {
        let (sign, o0, _) = self.outer(d0, d1);
        let angle = d0.perp_dot(d1).abs().atan2(d0.dot(d1));
        // The outer normal turns as the direction does: counter-clockwise on a left turn.
        self.fan(mesh, at, o0, -sign * angle, sign * self.h, curve, segment, u);
    }

    /// A fan around `at` from `from` (a unit vector) through `angle` radians (counter-clockwise
    /// when positive), its rim at distance h, the rim's vertices carrying `distance`.
    #[allow(clippy::too_many_arguments)]
    fn fan(
        &self,
        mesh: &mut StrokeMesh,
        at: Vec2,
        from: Vec2,
        angle: f32,
        distance: f32,
        curve: u32,
        segment: u32,
        u: f32,
    ) {
        let m = (angle.abs() / self.round_step).ceil().max(1.0) as u32;
        let (s, c) = (angle / m as f32).sin_cos();
        let base = mesh.vertices.len() as u32;
        let vertex = |p: Vec2, distance: f32| StrokeVertex { position: p.to_array(), distance, u, segment, curve };
        mesh.vertices.push(vertex(at, 0.0));
        let mut r = from;
        for k in 0..=m {
            if k == m {
                r = Vec2::from_angle(angle).rotate(from);
            }
            mesh.vertices.push(vertex(at + r * self.h, distance));
            r = Vec2::new(c * r.x - s * r.y, s * r.x + c * r.y);
            if k > 0 {
                mesh.indices.extend_from_slice(&[base, base + k, base + k + 1]);
            }
        }
    }

    /// The cap at `at` facing `out` (the unit direction pointing away from the stroke).
    #[allow(clippy::too_many_arguments)]
    fn cap(&self, mesh: &mut StrokeMesh, at: Vec2, out: Vec2, cap: LineCap, curve: u32, segment: u32, u: f32) {
        match cap {
            LineCap::Butt => {}
            LineCap::Round => self.fan(mesh, at, left(out), -std::f32::consts::PI, self.h, curve, segment, u),
            LineCap::Square => {
                let (n, e) = (left(out) * self.h, out * self.h);
                let base = mesh.vertices.len() as u32;
                let vertex =
                    |p: Vec2, distance: f32| StrokeVertex { position: p.to_array(), distance, u, segment, curve };
                mesh.vertices.push(vertex(at + n, self.h));
                mesh.vertices.push(vertex(at - n, -self.h));
                mesh.vertices.push(vertex(at + n + e, self.h));
                mesh.vertices.push(vertex(at - n + e, -self.h));
                mesh.indices.extend_from_slice(&[base, base + 1, base + 2, base + 1, base + 3, base + 2]);
            }
        }
    }
}
