//! `cardinal-tess bezier`: every segment as its exact cubic Bézier, in CSV or as an SVG path.

use std::io::Write;
use std::path::PathBuf;

use cardinal_tess::bezier::{Beziers, to_bezier};
use cardinal_tess::{Ends, TessellateOptions};

use crate::cli;
use crate::cli::formats::{self, Format, Source};
use crate::cli::output_file;
use crate::cli::svg::{self, Bounds, View};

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
pub fn run(args: Args) -> Result<(), String> {
    let source = Source::new(args.input.as_deref());
    let input = formats::read_all(Format::choose(args.from, source.path.as_deref()), &source, args.ends)?;
    let beziers = to_bezier(&input.batch, &args.options).map_err(|e| e.to_string())?;
    let svg = args.to == Format::Svg;
    if svg {
        svg::require_2d(beziers.dims())?;
    }
    output_file::write_to(args.output.as_deref(), |w| {
        if svg { write_svg(&beziers, input.batch.ends(), w) } else { write_csv(&beziers, &input.ids, w) }
    })?;
    if !args.quiet {
        let (curves, segments) =
            (cli::count(input.ids.len() as u64, "curve"), cli::count(beziers.len() as u64, "segment"));
        eprintln!("cardinal-tess: {curves} -> {segments} as cubic Béziers on the CPU");
    }
    Ok(())
}

/// `curve,segment,x0,y0[,z0[,w0]],..,x3,y3[,z3[,w3]]`, floats as the shortest round-trip text.
fn write_csv(beziers: &Beziers, ids: &[i64], out: &mut dyn Write) -> std::io::Result<()> {
    let names = &["x", "y", "z", "w"][..beziers.dims().count()];
    let header: Vec<String> = (0..4).flat_map(|b| names.iter().map(move |n| format!("{n}{b}"))).collect();
    writeln!(out, "curve,segment,{}", header.join(","))?;
    for (c, id) in ids.iter().enumerate() {
        let segments = beziers.curve_segments()[c]..beziers.curve_segments()[c + 1];
        for (i, s) in segments.clone().enumerate() {
            write!(out, "{id},{i}")?;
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

/// One `<path>` of `M` and `C` commands per curve (closed curves end with `Z`), in the data's own
/// coordinates, through the shared SVG writer (y up, the viewBox fitted to the control points,
/// which hold the curve).
fn write_svg(beziers: &Beziers, ends: &[Ends], out: &mut dyn Write) -> std::io::Result<()> {
    let mut bounds = Bounds::default();
    for s in 0..beziers.len() {
        beziers.segment(s).into_iter().flatten().for_each(|p| bounds.add(p[0], p[1]));
    }
    bounds.fit().begin(out)?;
    for (c, &e) in ends.iter().enumerate() {
        let segments = beziers.curve_segments()[c]..beziers.curve_segments()[c + 1];
        out.write_all(br#"<path d=""#)?;
        for (i, s) in segments.enumerate() {
            let Some([b0, b1, b2, b3]) = beziers.segment(s) else { continue };
            if i == 0 {
                out.write_all(b"M")?;
                svg::xy(out, b0[0], b0[1])?;
            }
            for (k, b) in [b1, b2, b3].into_iter().enumerate() {
                out.write_all(if k == 0 { b"C" } else { b"," })?;
                svg::xy(out, b[0], b[1])?;
            }
        }
        let close = if e == Ends::Closed { "Z" } else { "" };
        writeln!(out, r#"{close}"/>"#)?;
    }
    View::end(out)
}
