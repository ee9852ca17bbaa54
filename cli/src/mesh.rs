//! `cardinal-tess mesh`: curves in (CSV, JSON, NPZ), a tube mesh out (.glb, .ply, .obj), on the
//! CPU. The input streams chunk by chunk and each curve piece is swept as it comes ([`tube`]);
//! the mesh is written in parts of about a million vertices, each a glTF primitive (whole
//! curves, but for a curve whose mesh alone would take a part past twice that: it goes on in
//! the next part, its boundary ring repeated). With --width, 2D curves become flat strokes
//! instead ([`flat`]), piece by piece. The output is written whole or not at all.

mod flat;
mod glb;
mod obj;
mod ply;
mod tube;

use std::io;
use std::path::{Path, PathBuf};
use std::time::Instant;

use cardinal_tess::stroke::StrokeOptions;
use cardinal_tess::tube::{Sweeper, TubeMesh, TubeOptions};
use cardinal_tess::{Ends, TessellateOptions};

use crate::formats::chunk::BytesRead;
use crate::formats::{self, ChunkBudget, Format, Source};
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

    /// Inside a tube: writes the part once it holds twice its size (a tube's mesh stays whole
    /// in its part unless it is that long).
    pub fn inside_curve(&mut self) -> Result<(), Failed> {
        if self.mesh.vertex_count() >= 2 * self.part_vertices { self.flush() } else { Ok(()) }
    }

    /// The vertices a part holds before it is written.
    pub fn part_vertices(&self) -> usize {
        self.part_vertices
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
    let sweeper;
    let (budget, mut maker) = match &args.shape {
        Shape::Tube(tube) => {
            sweeper = Sweeper::new(tube).map_err(|e| e.to_string())?;
            let line = tube.centre_line(&args.options);
            line.validate().map_err(|e| e.to_string())?;
            let budget = ChunkBudget { output_bytes: args.chunk_bytes, samples: args.options.samples, tangents: true };
            (budget, Maker::Tube(tube::Tubes::new(&sweeper, line)))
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
            Maker::Tube(tubes) => format!("{} around", tubes.radial_count()),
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

/// What makes each chunk's mesh (one a run: its size is no cost).
#[allow(clippy::large_enum_variant)]
enum Maker<'s> {
    Tube(tube::Tubes<'s>),
    Stroke(flat::Flat),
}
