//! `cardinal-tess mesh`: curves in (CSV, JSON, NPZ), a tube mesh out (.glb, .ply, .obj), on the
//! CPU. The input streams chunk by chunk; a curve cut into pieces across chunks has its
//! samples gathered until it ends (one curve's samples and mesh are held whole), then is swept;
//! the mesh is written in parts of about a million vertices (whole curves), each a glTF
//! primitive. With --width, 2D curves become flat strokes instead ([`flat`]), piece by piece.
//! The output is written whole or not at all.

mod flat;
mod glb;
mod obj;
mod ply;

use std::io;
use std::path::{Path, PathBuf};
use std::time::Instant;

use cardinal_tess::stroke::StrokeOptions;
use cardinal_tess::tube::{Sample, Sweeper, TubeMesh, TubeOptions};
use cardinal_tess::{Dims, Ends, Error, TessellateOptions, cpu};

use crate::formats::chunk::BytesRead;
use crate::formats::{self, ChunkBudget, Format, InputChunk, Source};
use crate::output_file::{self, Failed};

/// The mesh file formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum MeshFormat {
    /// glTF 2.0 binary.
    Glb,
    /// PLY, binary little endian.
    Ply,
    /// Wavefront OBJ (text).
    Obj,
}

impl MeshFormat {
    /// --to, else the output's extension; `None` when neither names one.
    pub fn choose(to: Option<MeshFormat>, output: &Path) -> Option<MeshFormat> {
        to.or_else(|| match output.extension()?.to_str()?.to_ascii_lowercase().as_str() {
            "glb" => Some(MeshFormat::Glb),
            "ply" => Some(MeshFormat::Ply),
            "obj" => Some(MeshFormat::Obj),
            _ => None,
        })
    }
}

/// Writes a mesh in parts, then finishes the file.
pub trait MeshWriter {
    /// Writes one part (its indices count from its own first vertex).
    fn write_part(&mut self, mesh: &TubeMesh) -> io::Result<()>;
    /// Refuses, before they are made, `vertices` and `indices` more than the parts written
    /// that would take the file past its limit (.glb's 32-bit sizes); the others take any.
    fn make_room(&self, _vertices: u64, _indices: u64) -> io::Result<()> {
        Ok(())
    }
    /// Assembles or ends the file.
    fn finish(self: Box<Self>) -> io::Result<()>;
}

/// What the curves become.
pub enum Shape {
    /// Tubes around 3D (or lifted 2D) curves.
    Tube(TubeOptions),
    /// Flat strokes of 2D curves in z = 0 (see [`flat`]).
    Stroke(StrokeOptions),
}

impl Shape {
    pub fn validate(&self) -> cardinal_tess::Result<()> {
        match self {
            Shape::Tube(tube) => tube.validate(),
            Shape::Stroke(stroke) => stroke.validate(),
        }
    }
}

pub struct Args {
    pub input: Option<PathBuf>,
    pub output: PathBuf,
    pub from: Option<Format>,
    pub to: MeshFormat,
    pub options: TessellateOptions,
    pub ends: Ends,
    pub shape: Shape,
    pub quiet: bool,
    /// Hidden: refuse .glb outputs past this many bytes (tests of the 2 GiB refusal).
    pub max_glb_bytes: u64,
    /// Centre-line bytes per input chunk (4 MiB; smaller in tests).
    pub chunk_bytes: u64,
    /// A part is written (and emptied) once it holds this many vertices (about a million).
    pub part_vertices: usize,
}

/// The mesh's parts on their way to the file, and the counts for the summary.
pub struct Parts<'w> {
    writer: Box<dyn MeshWriter + 'w>,
    /// The part being filled (its indices count from its first vertex).
    pub mesh: TubeMesh,
    part_vertices: usize,
    curves: u64,
    vertices: u64,
    triangles: u64,
    parts: u64,
}

impl Parts<'_> {
    /// After a curve or a piece of one (`ended`: the curve's last) joined the part: counts a
    /// finished curve, and writes the part once it is full.
    pub fn piece_done(&mut self, ended: bool) -> Result<(), Failed> {
        self.curves += u64::from(ended);
        if self.mesh.vertex_count() >= self.part_vertices { self.flush() } else { Ok(()) }
    }

    /// Refuses a curve of `vertices` and `indices` the file could not take, with the part held,
    /// before its mesh is made (see [`MeshWriter::make_room`]).
    pub fn make_room(&self, vertices: u64, indices: u64) -> Result<(), Failed> {
        let (held_vertices, held_indices) = (self.mesh.vertex_count() as u64, self.mesh.indices.len() as u64);
        Ok(self.writer.make_room(held_vertices + vertices, held_indices + indices)?)
    }

    /// Curves finished so far (numbering the next in messages).
    pub fn curves(&self) -> u64 {
        self.curves
    }

    /// Writes the part held, if any.
    pub fn flush(&mut self) -> Result<(), Failed> {
        if self.mesh.is_empty() {
            return Ok(());
        }
        self.writer.write_part(&self.mesh)?;
        self.vertices += self.mesh.vertex_count() as u64;
        self.triangles += self.mesh.triangle_count() as u64;
        self.parts += 1;
        self.mesh.clear();
        Ok(())
    }
}

pub fn run(args: Args) -> Result<(), String> {
    // Options are checked before anything is read or written.
    let (budget, mut maker) = match &args.shape {
        Shape::Tube(tube) => {
            let sweeper = Sweeper::new(tube).map_err(|e| e.to_string())?;
            let line = tube.centre_line(&args.options);
            line.validate().map_err(|e| e.to_string())?;
            let budget = ChunkBudget { output_bytes: args.chunk_bytes, samples: args.options.samples, tangents: true };
            (budget, Maker::Tube(Tubes { sweeper, line, samples: Vec::new() }))
        }
        Shape::Stroke(stroke) => {
            // As render's: the stroke samples for its tolerance, 16 a segment is the estimate.
            let budget = ChunkBudget { output_bytes: args.chunk_bytes, samples: 16, tangents: false };
            (budget, Maker::Stroke(flat::Flat::new(stroke)?))
        }
    };
    let source = Source::new(args.input.as_deref());
    let from = Format::choose(args.from, source.path.as_deref());
    let read = BytesRead::default();
    let mut reader = formats::open_reader(from, &source, args.ends, budget, &read)?;
    let started = Instant::now();
    let mut counts = [0u64; 4];
    output_file::stream_to(Some(&args.output), |out, scratch| {
        let writer: Box<dyn MeshWriter> = match args.to {
            MeshFormat::Glb => Box::new(glb::Writer::new(out, scratch)?.with_max_bytes(args.max_glb_bytes)),
            MeshFormat::Ply => Box::new(ply::Writer::new(out, scratch)?),
            MeshFormat::Obj => Box::new(obj::Writer::new(out)?),
        };
        let mut parts = Parts {
            writer,
            mesh: TubeMesh::new(),
            part_vertices: args.part_vertices,
            curves: 0,
            vertices: 0,
            triangles: 0,
            parts: 0,
        };
        while let Some(chunk) = reader.next_chunk().map_err(Failed::Other)? {
            match &mut maker {
                Maker::Tube(tubes) => tubes.sweep_chunk(&chunk, &source, &mut parts)?,
                Maker::Stroke(flat) => flat.stroke_chunk(&args.options, &chunk, &source, &mut parts)?,
            }
        }
        parts.flush()?;
        counts = [parts.curves, parts.vertices, parts.triangles, parts.parts];
        Ok(parts.writer.finish()?)
    })?;
    if !args.quiet {
        let [curves, vertices, triangles, parts] = counts;
        let seconds = started.elapsed().as_secs_f64();
        let shape = match &maker {
            Maker::Tube(tubes) => format!("{} around", tubes.sweeper.radial_count()),
            Maker::Stroke(_) => "flat strokes".to_string(),
        };
        eprintln!(
            "cardinal-tess: {} -> {} ({} vertices, {} triangles in {}, {shape}) on the CPU in {:.3} s: {:.1} M vertices/s",
            crate::count(curves, "curve"),
            args.output.display(),
            vertices,
            triangles,
            crate::count(parts, "part"),
            seconds,
            vertices as f64 / seconds.max(1e-9) / 1e6,
        );
    }
    Ok(())
}

/// What makes each chunk's mesh.
enum Maker {
    Tube(Tubes),
    Stroke(flat::Flat),
}

/// The sweeper, the centre line's tessellation options and the samples of the curve being
/// gathered (a curve cut across chunks is swept once whole).
struct Tubes {
    sweeper: Sweeper,
    line: TessellateOptions,
    samples: Vec<Sample>,
}

impl Tubes {
    /// Sweeps the curves of `chunk` that end in it into `parts`.
    fn sweep_chunk(&mut self, chunk: &InputChunk, source: &Source, parts: &mut Parts) -> Result<(), Failed> {
        let dims = chunk.batch.dims();
        if dims == Dims::D4 {
            return Err(Failed::Other(format!("{}: {}", source.name, Error::TubeNeeds3d(4))));
        }
        let mut t = cpu::tessellate_parallel(&chunk.batch, &self.line).map_err(|e| Failed::Other(e.to_string()))?;
        chunk.trim(&mut t);
        let d = dims.count();
        let lift = |v: &[f32]| [f64::from(v[0]), f64::from(v[1]), if d == 3 { f64::from(v[2]) } else { 0.0 }];
        let tangents = t.tangents().expect("tangents were asked for");
        for c in 0..chunk.batch.len() {
            if chunk.starts(c) {
                self.samples.clear();
            }
            let (first, base) = (t.curve_offsets()[c], chunk.segment_base(c) as f64);
            for (k, (segment, u, p)) in t.curve_points(c).enumerate() {
                let i = first + k;
                let param = base + segment as f64 + f64::from(u);
                self.samples.push(Sample { position: lift(p), tangent: lift(&tangents[i * d..(i + 1) * d]), param });
            }
            // A curve's mesh is made whole: refuse it as soon as its samples so far are too many
            // for the file, before they or the mesh grow further.
            let closed = chunk.ends == Ends::Closed;
            let (vertices, indices) = self.sweeper.counts(self.samples.len(), closed);
            parts.make_room(vertices as u64, indices as u64)?;
            if !chunk.ends_here(c) {
                continue;
            }
            let curve = parts.curves();
            let id = chunk.ids.get(c).copied().unwrap_or(curve as i64);
            self.sweeper.add_curve(&mut parts.mesh, curve as usize, &self.samples, chunk.ends == Ends::Closed).map_err(|e| {
                    Failed::Other(match e {
                        Error::DegenerateTubeCurve { .. } => format!(
                            "{}: curve {id} has no direction (all its points are equal): a tube needs a curve that moves",
                            source.name
                        ),
                        e => format!("{}: curve {id}: {e}", source.name),
                    })
                })?;
            parts.piece_done(true)?;
        }
        Ok(())
    }
}
