//! `cardinal-tess bezier`: every segment as its exact cubic Bézier, in CSV or as an SVG path.

use std::io::Write;
use std::path::PathBuf;

use cardinal_tess::bezier::{Beziers, to_bezier};
use cardinal_tess::{Dims, Ends, TessellateOptions};

use crate::formats::chunk::BytesRead;
use crate::formats::{self, ChunkBudget, Format, InputChunk, Source};
use crate::output_file::{self, Failed, TempFile};
use crate::svg::{self, Bounds, View};

pub struct Args {
    pub input: Option<PathBuf>,
    pub from: Option<Format>,
    pub output: Option<PathBuf>,
    /// CSV or SVG (main.rs refuses the others).
    pub to: Format,
    pub ends: Ends,
    pub options: TessellateOptions,
    pub quiet: bool,
}

/// Converts on the CPU: the Bézier form is a few multiply-adds per segment, with no GPU path.
/// Streams like `tessellate`: chunk by chunk (a long curve in pieces), in bounded memory.
pub fn run(args: Args) -> Result<(), String> {
    args.options.validate().map_err(|e| e.to_string())?;
    let source = Source::new(args.input.as_deref());
    let format = Format::choose(args.from, source.path.as_deref());
    // A segment's four control points weigh about what four samples do.
    let budget = ChunkBudget { output_bytes: ChunkBudget::DEFAULT_OUTPUT_BYTES, samples: 4, tangents: false };
    let mut reader = formats::open_reader(format, &source, args.ends, budget, &BytesRead::default())?;
    let (mut curves, mut segments) = (0u64, 0u64);
    output_file::stream_to(args.output.as_deref(), |out, scratch| {
        let mut writer: Box<dyn BezierWriter> =
            if args.to == Format::Svg { Box::new(SvgWriter::new(scratch)?) } else { Box::new(CsvWriter::default()) };
        while let Some(chunk) = reader.next_chunk().map_err(Failed::Other)? {
            let beziers = to_bezier(&chunk.batch, &args.options).map_err(|e| Failed::Other(e.to_string()))?;
            writer.write_chunk(out, &chunk, &beziers)?;
            curves += (chunk.ids.len() - usize::from(chunk.continues.is_some())) as u64;
            segments += beziers.len() as u64;
        }
        writer.finish(out)?;
        Ok(())
    })?;
    if !args.quiet {
        let (curves, segments) = (crate::count(curves, "curve"), crate::count(segments, "segment"));
        eprintln!("cardinal-tess: {curves} -> {segments} as cubic Béziers on the CPU");
    }
    Ok(())
}

/// Writes the Béziers of one chunk after another, in input order.
trait BezierWriter {
    fn write_chunk(&mut self, out: &mut dyn Write, chunk: &InputChunk, beziers: &Beziers) -> std::io::Result<()>;
    fn finish(&mut self, out: &mut dyn Write) -> std::io::Result<()>;
}

/// `curve,segment,x0,y0[,z0[,w0]],..,x3,y3[,z3[,w3]]`, floats as the shortest round-trip text.
#[derive(Default)]
struct CsvWriter {
    header_written: bool,
}

impl CsvWriter {
    fn header(&mut self, out: &mut dyn Write, dims: Dims) -> std::io::Result<()> {
        self.header_written = true;
        let names = &["x", "y", "z", "w"][..dims.count()];
        let header: Vec<String> = (0..4).flat_map(|b| names.iter().map(move |n| format!("{n}{b}"))).collect();
        writeln!(out, "curve,segment,{}", header.join(","))
    }
}

impl BezierWriter for CsvWriter {
    fn write_chunk(&mut self, out: &mut dyn Write, chunk: &InputChunk, beziers: &Beziers) -> std::io::Result<()> {
        if !self.header_written {
            self.header(out, beziers.dims())?;
        }
        for (c, id) in chunk.ids.iter().enumerate() {
            let segments = beziers.curve_segments()[c]..beziers.curve_segments()[c + 1];
            let base = chunk.segment_base(c);
            for (i, s) in segments.clone().enumerate() {
                write!(out, "{id},{}", i as u64 + base)?;
                for point in beziers.segment(s).into_iter().flatten() {
                    for v in point {
                        write!(out, ",{v}")?;
                    }
                }
                writeln!(out)?;
            }
        }
        Ok(())
    }

    fn finish(&mut self, out: &mut dyn Write) -> std::io::Result<()> {
        if !self.header_written {
            self.header(out, Dims::D2)?;
        }
        Ok(())
    }
}

/// One `<path>` of `M` and `C` commands per curve (closed curves end with `Z`), in the data's own
/// coordinates, through the shared SVG writer (y up, the viewBox fitted to the control points,
/// which hold the curve). The paths wait in a scratch file: the viewBox comes first.
struct SvgWriter {
    body: TempFile,
    bounds: Bounds,
}

impl SvgWriter {
    fn new(scratch: &std::path::Path) -> std::io::Result<Self> {
        Ok(SvgWriter { body: TempFile::new(scratch)?, bounds: Bounds::default() })
    }
}

impl BezierWriter for SvgWriter {
    fn write_chunk(&mut self, _: &mut dyn Write, chunk: &InputChunk, beziers: &Beziers) -> std::io::Result<()> {
        svg::require_2d(beziers.dims()).map_err(output_file::bad_data)?;
        let out = self.body.writer();
        for c in 0..chunk.ids.len() {
            let segments = beziers.curve_segments()[c]..beziers.curve_segments()[c + 1];
            if chunk.starts(c) {
                out.write_all(br#"<path d=""#)?;
            }
            for (i, s) in segments.enumerate() {
                let Some([b0, b1, b2, b3]) = beziers.segment(s) else { continue };
                [b0, b1, b2, b3].into_iter().for_each(|p| self.bounds.add(p[0], p[1]));
                if i == 0 && chunk.starts(c) {
                    out.write_all(b"M")?;
                    svg::xy(out, b0[0], b0[1])?;
                }
                for (k, b) in [b1, b2, b3].into_iter().enumerate() {
                    out.write_all(if k == 0 { b"C" } else { b"," })?;
                    svg::xy(out, b[0], b[1])?;
                }
            }
            if chunk.ends_here(c) {
                let close = if chunk.ends == Ends::Closed { "Z" } else { "" };
                writeln!(out, r#"{close}"/>"#)?;
            }
        }
        Ok(())
    }

    fn finish(&mut self, out: &mut dyn Write) -> std::io::Result<()> {
        self.bounds.fit().begin(out)?;
        self.body.copy_to(out)?;
        View::end(out)
    }
}
