//! One curve's sweep, in order and piece by piece, so that a curve of any length is swept in
//! bounded memory: its samples walked (zero tangents resolved, rotation-minimizing frames, arc
//! length), a closed curve's seam measured beforehand ([`SeamMeasure`]), then its rings, quads,
//! seam and caps written ([`CurveSweep`]) into a mesh the caller may write out and empty
//! between pieces.

use super::frames::{V3, add, cross, dot, norm, perpendicular, rotate, scale, step, sub, unit};
use super::mesh::{Sample, Sweeper, TubeMesh};
use super::{Along, TubeCap};
use crate::error::{Error, Result};

/// A sample walked: position, unit tangent (a zero one resolved), rotation-minimizing reference
/// vector (before a closed curve's twist), arc length from the first sample, and param.
#[derive(Clone, Copy, Debug)]
struct Walked {
    x: V3,
    t: V3,
    r: V3,
    length: f64,
    param: f64,
}

/// Walks a curve's samples in order. A zero tangent takes the bisector of the nearest non-zero
/// ones before and after it (round a closed curve), or the one that exists: such samples wait
/// until the next non-zero tangent arrives (or the curve ends).
#[derive(Clone, Debug)]
struct Walk {
    /// The last non-zero unit tangent so far (a closed curve starts from its last one).
    before: Option<V3>,
    /// The first non-zero unit tangent, which a closed curve's trailing zero tangents look to.
    first_known: Option<V3>,
    closed: bool,
    /// Samples whose tangent is zero, waiting for the next non-zero one.
    pending: Vec<Sample>,
    last: Option<Walked>,
}

impl Walk {
    fn new(closed: bool, last_known: Option<V3>) -> Self {
        Walk { before: last_known, first_known: None, closed, pending: Vec::new(), last: None }
    }

    /// Walks `s`, or keeps it waiting; `out` gets every sample walked, in order (each once the
    /// next is walked, the last at [`Walk::finish`]).
    fn push(&mut self, s: &Sample, out: &mut impl FnMut(Walked)) {
        let Some(t) = unit(s.tangent) else {
            self.pending.push(*s);
            return;
        };
        self.first_known.get_or_insert(t);
        if !self.pending.is_empty() {
            let mut pending = std::mem::take(&mut self.pending);
            let between = self.before.map_or(t, |b| unit(add(t, b)).unwrap_or(b));
            for p in &pending {
                self.walk(p, between, out);
            }
            pending.clear();
            self.pending = pending;
        }
        self.walk(s, t, out);
        self.before = Some(t);
    }

    /// Walks the samples still waiting; false when no tangent was non-zero.
    fn finish(&mut self, out: &mut impl FnMut(Walked)) -> bool {
        let Some(first_known) = self.first_known else { return false };
        let b = self.before.unwrap_or(first_known);
        let after = self.closed.then_some(first_known);
        let t = after.map_or(b, |a| unit(add(a, b)).unwrap_or(b));
        for p in std::mem::take(&mut self.pending) {
            self.walk(&p, t, out);
        }
        if let Some(last) = self.last {
            out(last);
        }
        true
    }

    /// Walks `s` and hands out the sample before it: the caller's work on one overlaps the
    /// (latency-bound, sequential) frame step to the next.
    fn walk(&mut self, s: &Sample, t: V3, out: &mut impl FnMut(Walked)) {
        let (x, param) = (s.position, s.param);
        let w = match self.last {
            None => Walked { x, t, r: perpendicular(t), length: 0.0, param },
            Some(p) => Walked { x, t, r: step(p.x, p.t, p.r, x, t), length: p.length + norm(sub(x, p.x)), param },
        };
        if let Some(before) = self.last.replace(w) {
            out(before);
        }
    }
}

/// What a closed curve's sweep needs from the whole curve before its first ring: the frame's
/// leftover rotation at the seam, the curve's length, and (when its first tangent is zero) its
/// last non-zero tangent. Made by a [`SeamMeasure`].
#[derive(Clone, Copy, Debug)]
pub struct Seam {
    /// The frame carried once round comes back turned by `phi` about the first tangent.
    phi: f64,
    length: f64,
    last_known: Option<V3>,
}

/// Measures a closed curve's [`Seam`] from its samples, fed in order with [`SeamMeasure::push`],
/// pass after pass over the same samples while [`SeamMeasure::end_pass`] asks for another (a
/// second pass only when the first sample's tangent is zero: it waits on the curve's last).
#[derive(Debug, Default)]
pub struct SeamMeasure {
    stage: Stage,
}

// One measure a curve, on the stack: the walk's size is no cost worth a box.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Default)]
enum Stage {
    /// No sample seen yet.
    #[default]
    Fresh,
    /// A first pass whose first tangent is zero: only the last non-zero one is looked for.
    Scan(Option<V3>),
    Walking {
        walk: Walk,
        first: Option<Walked>,
        last_known: Option<V3>,
    },
    Done(Option<Seam>),
}

impl SeamMeasure {
    /// A measure before any sample.
    pub fn new() -> Self {
        Self::default()
    }

    /// Feeds the next samples of the pass under way.
    pub fn push(&mut self, samples: &[Sample]) {
        for s in samples {
            match &mut self.stage {
                Stage::Fresh => {
                    self.stage = match unit(s.tangent) {
                        Some(_) => Stage::Walking { walk: Walk::new(true, None), first: None, last_known: None },
                        None => Stage::Scan(None),
                    };
                    self.push(std::slice::from_ref(s));
                }
                Stage::Scan(last) => *last = unit(s.tangent).or(*last),
                Stage::Walking { walk, first, .. } => walk.push(s, &mut |w| {
                    first.get_or_insert(w);
                }),
                Stage::Done(_) => {}
            }
        }
    }

    /// Ends a pass over the curve's samples: true when another pass over the same samples is
    /// needed.
    pub fn end_pass(&mut self) -> bool {
        match std::mem::take(&mut self.stage) {
            Stage::Fresh => self.stage = Stage::Done(None),
            Stage::Scan(None) => self.stage = Stage::Done(None),
            Stage::Scan(last_known) => {
                self.stage = Stage::Walking { walk: Walk::new(true, last_known), first: None, last_known };
                return true;
            }
            Stage::Walking { mut walk, mut first, last_known } => {
                let known = walk.finish(&mut |w| {
                    first.get_or_insert(w);
                });
                self.stage = Stage::Done(match (known, first, walk.last) {
                    (true, Some(first), Some(last)) => {
                        // Carried on to the first sample again, the frame is off by phi about its tangent.
                        let back = step(last.x, last.t, last.r, first.x, first.t);
                        let phi = dot(first.t, cross(back, first.r)).atan2(dot(back, first.r));
                        Some(Seam { phi, length: closing_length(first.x, last.x, last.length), last_known })
                    }
                    _ => None,
                });
            }
            done @ Stage::Done(_) => self.stage = done,
        }
        false
    }

    /// The seam of a curve whose samples are all at hand (the passes made here); numbered
    /// `curve` in errors.
    pub fn of(samples: &[Sample], curve: usize) -> Result<Seam> {
        let mut measure = SeamMeasure::new();
        measure.push(samples);
        if measure.end_pass() {
            measure.push(samples);
            measure.end_pass();
        }
        measure.into_seam(curve)
    }

    /// The seam measured, after the last pass; [`Error::DegenerateTubeCurve`] (numbered
    /// `curve`) when no tangent was non-zero.
    pub fn into_seam(self, curve: usize) -> Result<Seam> {
        match self.stage {
            Stage::Done(Some(seam)) => Ok(seam),
            _ => Err(Error::DegenerateTubeCurve { curve }),
        }
    }
}

/// The arc length of a closed curve once round: to its last sample, then back to its first.
fn closing_length(first: V3, last: V3, last_length: f64) -> f64 {
    last_length + norm(sub(first, last))
}

/// A ring as swept: its centre, frame (a closed curve's twist applied), arc length, texture
/// coordinate along, and param.
#[derive(Clone, Copy, Debug)]
struct Ring {
    x: V3,
    t: V3,
    r: V3,
    length: f64,
    v: f64,
    param: f64,
}

/// One curve's tube, swept piece by piece: [`CurveSweep::push`] its samples in order (a closed
/// curve's first sample not repeated at the end), then [`CurveSweep::finish`] it. Made by
/// [`Sweeper::start_curve`]; the whole curve pushed at once makes what [`Sweeper::add_curve`]
/// makes.
///
/// Between pushes the caller may write the mesh out and empty it (a part of a file ends): the
/// sweep then starts the emptied mesh with its last ring again, so that every part holds whole
/// quads (and, for caps, ring 0 again). Nothing else may be added to the mesh meanwhile.
#[derive(Debug)]
pub struct CurveSweep<'s> {
    curve: usize,
    walk: Walk,
    rings: Rings<'s>,
    /// The first sample's position, and whether a later one lies elsewhere.
    origin: Option<V3>,
    moved: bool,
    /// The mesh's vertex count after this sweep last wrote to it.
    written: Option<usize>,
}

/// The rings written so far: the first and the last, and where they start in the mesh while
/// it still holds them.
#[derive(Debug)]
struct Rings<'s> {
    sweeper: &'s Sweeper,
    seam: Option<Seam>,
    first: Option<Ring>,
    last: Option<Ring>,
    first_at: Option<u32>,
    last_at: Option<u32>,
}

impl Sweeper {
    /// Starts the tube of one curve, numbered `curve` in errors, that arrives in pieces: open
    /// when `seam` is `None`, else closed with the [`Seam`] a [`SeamMeasure`] took of it.
    pub fn start_curve(&self, curve: usize, seam: Option<Seam>) -> CurveSweep<'_> {
        let walk = Walk::new(seam.is_some(), seam.and_then(|s| s.last_known));
        let rings = Rings { sweeper: self, seam, first: None, last: None, first_at: None, last_at: None };
        CurveSweep { curve, walk, rings, origin: None, moved: false, written: None }
    }
}

impl CurveSweep<'_> {
    /// Sweeps the curve's next `samples` into `mesh`: a ring for each (a sample whose tangent
    /// is zero waits for the next non-zero one) and the quads to the ring before.
    pub fn push(&mut self, mesh: &mut TubeMesh, samples: &[Sample]) -> Result<()> {
        self.check_mesh(mesh);
        let ring = self.rings.sweeper.radial_count() as usize + 1;
        let again = usize::from(self.rings.last.is_some() && self.rings.last_at.is_none());
        // At most the samples waiting and given (one is held back, the one before comes out),
        // and the last ring again.
        self.room(mesh, (self.walk.pending.len() + samples.len() + again) * ring)?;
        mesh.reserve(samples.len() * ring, samples.len() * 6 * (ring - 1));
        let Self { walk, rings, origin, moved, .. } = self;
        for s in samples {
            *moved |= *origin.get_or_insert(s.position) != s.position;
            walk.push(s, &mut |w| rings.add(mesh, w));
        }
        self.written = Some(mesh.vertex_count());
        Ok(())
    }

    /// Ends the curve: the rings still waiting, then a closed curve's seam (ring 0 again, with
    /// the along coordinate of a full turn) or an open one's caps.
    /// [`Error::DegenerateTubeCurve`] when its samples all lie at one point or all tangents
    /// are zero.
    pub fn finish(mut self, mesh: &mut TubeMesh) -> Result<()> {
        self.check_mesh(mesh);
        let sweeper = self.rings.sweeper;
        let ring = sweeper.radial_count() as usize + 1;
        let closed = self.rings.seam.is_some();
        let caps = if closed { TubeCap::None } else { sweeper.caps() };
        let again = usize::from(self.rings.last.is_some() && self.rings.last_at.is_none())
            + usize::from(caps != TubeCap::None && self.rings.first.is_some() && self.rings.first_at.is_none());
        // The samples waiting, the one held back, rings again and the seam.
        let rings = self.walk.pending.len() + 1 + again + usize::from(closed);
        self.room(mesh, rings * ring + sweeper.cap_counts(closed).0)?;
        let Self { walk, rings, moved, curve, .. } = &mut self;
        let known = walk.finish(&mut |w| rings.add(mesh, w));
        let (true, true, Some(first), Some(last)) = (known, *moved, rings.first, rings.last) else {
            return Err(Error::DegenerateTubeCurve { curve: *curve });
        };
        if closed {
            let v = match sweeper.along() {
                Along::ArcLength => closing_length(first.x, last.x, last.length),
                Along::SegmentU => last.param.floor() + 1.0,
            };
            let before = rings.last_in(mesh);
            let seam = sweeper.write_ring(mesh, first.x, first.t, first.r, v);
            sweeper.quads(mesh, before, seam);
            return Ok(());
        }
        if caps == TubeCap::None {
            return Ok(());
        }
        let (start, end) = (rings.first_in(mesh), rings.last_in(mesh));
        let start_cap = (first.x, scale(first.t, -1.0), first.r, first.t, first.v);
        let end_cap = (last.x, last.t, last.r, last.t, last.v);
        match caps {
            TubeCap::None => {}
            TubeCap::Flat => {
                sweeper.flat_cap(mesh, start, start_cap, false);
                sweeper.flat_cap(mesh, end, end_cap, true);
            }
            TubeCap::Round => {
                sweeper.round_cap(mesh, start, start_cap, false);
                sweeper.round_cap(mesh, end, end_cap, true);
            }
        }
        Ok(())
    }

    /// Forgets where the rings are when the mesh was written out and emptied since.
    fn check_mesh(&mut self, mesh: &TubeMesh) {
        if self.written != Some(mesh.vertex_count()) {
            (self.rings.first_at, self.rings.last_at) = (None, None);
        }
    }

    /// Refuses `vertices` more than `mesh` holds past `u32` indices.
    fn room(&self, mesh: &TubeMesh, vertices: usize) -> Result<()> {
        let total = (mesh.vertex_count() + vertices) as u64;
        if total > u64::from(u32::MAX) {
            return Err(Error::TubeTooLarge { vertices: total });
        }
        Ok(())
    }
}

impl Rings<'_> {
    /// Writes the ring of a walked sample and its quads to the ring before.
    fn add(&mut self, mesh: &mut TubeMesh, w: Walked) {
        let r = match self.seam {
            // The seam's leftover rotation, spread in proportion to arc length (ring 0 keeps its frame).
            Some(seam) if self.first.is_some() && seam.length > 0.0 => {
                rotate(w.r, w.t, seam.phi * w.length / seam.length)
            }
            _ => w.r,
        };
        let v = match self.sweeper.along() {
            Along::ArcLength => w.length,
            Along::SegmentU => w.param,
        };
        let ring = Ring { x: w.x, t: w.t, r, length: w.length, v, param: w.param };
        let before = self.last.is_some().then(|| self.last_in(mesh));
        let at = self.sweeper.write_ring(mesh, ring.x, ring.t, ring.r, ring.v);
        if let Some(before) = before {
            self.sweeper.quads(mesh, before, at);
        }
        if self.first.is_none() {
            (self.first, self.first_at) = (Some(ring), Some(at));
        }
        (self.last, self.last_at) = (Some(ring), Some(at));
    }

    /// Where the last ring starts in `mesh`, written again if the mesh no longer holds it.
    fn last_in(&mut self, mesh: &mut TubeMesh) -> u32 {
        let (at, ring) = (&mut self.last_at, self.last.expect("a ring was written"));
        *at.get_or_insert_with(|| self.sweeper.write_ring(mesh, ring.x, ring.t, ring.r, ring.v))
    }

    /// Where ring 0 starts in `mesh`, written again if the mesh no longer holds it.
    fn first_in(&mut self, mesh: &mut TubeMesh) -> u32 {
        let (at, ring) = (&mut self.first_at, self.first.expect("a ring was written"));
        *at.get_or_insert_with(|| self.sweeper.write_ring(mesh, ring.x, ring.t, ring.r, ring.v))
    }
}
