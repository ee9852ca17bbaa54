//! `cardinal-tess mesh`: curves in (CSV, JSON, NPZ), a tube mesh out (.glb, .ply, .obj), on the
//! CPU. The input streams chunk by chunk; a curve cut into pieces across chunks has its
//! samples gathered until it ends (one curve's samples and mesh are held whole), then is swept;
//! the mesh is written in parts of about a million vertices (whole curves), each a glTF
//! primitive. The output is written whole or not at all.

mod glb;
mod obj;
mod ply;

use std::io;
use std::path::{Path, PathBuf};
use std::time::Instant;

use cardinal_tess::tube::{Sample, Sweeper, TubeMesh, TubeOptions};
use cardinal_tess::{Dims, Ends, Error, TessellateOptions, cpu};

use crate::cli;
use crate::cli::formats::chunk::BytesRead;
use crate::cli::formats::{self, ChunkBudget, Format, Source};
use crate::cli::output_file::{self, Failed};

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
    /// Assembles or ends the file.
    fn finish(self: Box<Self>) -> io::Result<()>;
}

pub struct Args {
    pub input: Option<PathBuf>,
    pub output: PathBuf,
    pub from: Option<Format>,
    pub to: MeshFormat,
    pub options: TessellateOptions,
    pub ends: Ends,
    pub tube: TubeOptions,
    pub quiet: bool,
    /// Hidden: refuse .glb outputs past this many bytes (tests of the 2 GiB refusal).
    pub max_glb_bytes: u64,
    /// Centre-line bytes per input chunk (4 MiB; smaller in tests).
    pub chunk_bytes: u64,
    /// A part is written (and emptied) once it holds this many vertices (about a million).
    pub part_vertices: usize,
}

pub fn run(args: Args) -> Result<(), String> {
    let sweeper = Sweeper::new(&args.tube).map_err(|e| e.to_string())?;
    let line = args.tube.centre_line(&args.options);
    line.validate().map_err(|e| e.to_string())?;
    let source = Source::new(args.input.as_deref());
    let from = Format::choose(args.from, source.path.as_deref());
    let read = BytesRead::default();
    let budget = ChunkBudget { output_bytes: args.chunk_bytes, samples: args.options.samples, tangents: true };
    let mut reader = formats::open_reader(from, &source, args.ends, budget, &read)?;
    let started = Instant::now();
    let (mut curves, mut vertices, mut triangles, mut parts) = (0u64, 0u64, 0u64, 0u64);
    output_file::stream_to(Some(&args.output), |out, scratch| {
        let mut writer: Box<dyn MeshWriter> = match args.to {
            MeshFormat::Glb => Box::new(glb::Writer::new(out, scratch)?.with_max_bytes(args.max_glb_bytes)),
            MeshFormat::Ply => Box::new(ply::Writer::new(out, scratch)?),
            MeshFormat::Obj => Box::new(obj::Writer::new(out)?),
        };
        let mut mesh = TubeMesh::new();
        let mut samples: Vec<Sample> = Vec::new();
        while let Some(chunk) = reader.next_chunk().map_err(Failed::Other)? {
            let dims = chunk.batch.dims();
            if dims == Dims::D4 {
                return Err(Failed::Other(format!("{}: {}", source.name, Error::TubeNeeds3d(4))));
            }
            let mut t = cpu::tessellate_parallel(&chunk.batch, &line).map_err(|e| Failed::Other(e.to_string()))?;
            chunk.trim(&mut t);
            let d = dims.count();
            let lift = |v: &[f32]| [f64::from(v[0]), f64::from(v[1]), if d == 3 { f64::from(v[2]) } else { 0.0 }];
            let tangents = t.tangents().expect("tangents were asked for");
            for c in 0..chunk.batch.len() {
                if chunk.starts(c) {
                    samples.clear();
                }
                let (first, base) = (t.curve_offsets()[c], chunk.segment_base(c) as f64);
                for (k, (segment, u, p)) in t.curve_points(c).enumerate() {
                    let i = first + k;
                    let param = base + segment as f64 + f64::from(u);
                    samples.push(Sample { position: lift(p), tangent: lift(&tangents[i * d..(i + 1) * d]), param });
                }
                if !chunk.ends_here(c) {
                    continue;
                }
                let id = chunk.ids.get(c).copied().unwrap_or(curves as i64);
                sweeper.add_curve(&mut mesh, curves as usize, &samples, chunk.ends == Ends::Closed).map_err(|e| {
                    Failed::Other(match e {
                        Error::DegenerateTubeCurve { .. } => format!(
                            "{}: curve {id} has no direction (all its points are equal): a tube needs a curve that moves",
                            source.name
                        ),
                        e => format!("{}: curve {id}: {e}", source.name),
                    })
                })?;
                curves += 1;
                if mesh.vertex_count() >= args.part_vertices {
                    flush(&mut *writer, &mut mesh, (&mut vertices, &mut triangles, &mut parts))?;
                }
            }
        }
        if !mesh.is_empty() {
            flush(&mut *writer, &mut mesh, (&mut vertices, &mut triangles, &mut parts))?;
        }
        Ok(writer.finish()?)
    })?;
    if !args.quiet {
        let seconds = started.elapsed().as_secs_f64();
        eprintln!(
            "cardinal-tess: {} -> {} ({} vertices, {} triangles in {}, {} around) on the CPU in {:.3} s: {:.1} M vertices/s",
            cli::count(curves, "curve"),
            args.output.display(),
            vertices,
            triangles,
            cli::count(parts, "part"),
            sweeper.radial_count(),
            seconds,
            vertices as f64 / seconds.max(1e-9) / 1e6,
        );
    }
    Ok(())
}

fn flush(
    writer: &mut dyn MeshWriter,
    mesh: &mut TubeMesh,
    counts: (&mut u64, &mut u64, &mut u64),
) -> Result<(), Failed> {
    writer.write_part(mesh)?;
    *counts.0 += mesh.vertex_count() as u64;
    *counts.1 += mesh.triangle_count() as u64;
    *counts.2 += 1;
    mesh.clear();
    Ok(())
}
