//! `cardinal-tess bezier`: every segment as its exact cubic Bézier, in CSV or as an SVG path.

use std::io::Write;
use std::path::PathBuf;

use cardinal_tess::bezier::{Beziers, to_bezier};
use cardinal_tess::{Dims, Ends, TessellateOptions};

use crate::cli::formats::{self, Format, Source};
use crate::cli::output_file;

pub fn run(
    input: Option<PathBuf>,
    from: Option<Format>,
    output: Option<PathBuf>,
    ends: Ends,
    options: TessellateOptions,
) -> Result<(), String> {
    let source = Source::new(input.as_deref());
    let input = formats::read_all(Format::choose(from, source.path.as_deref()), &source, ends)?;
    let beziers = to_bezier(&input.batch, &options).map_err(|e| e.to_string())?;
    let svg = output.as_deref().is_some_and(|p| p.extension().is_some_and(|e| e.eq_ignore_ascii_case("svg")));
    if svg && beziers.dims() != Dims::D2 {
        return Err(format!(
            "an SVG path needs 2D curves; the input has {} components (write CSV instead)",
            beziers.dims().count()
        ));
    }
    output_file::write_to(output.as_deref(), |w| {
        if svg { write_svg(&beziers, input.batch.ends(), w) } else { write_csv(&beziers, &input.ids, w) }
    })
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
/// coordinates, with a viewBox fitted to the control points.
fn write_svg(beziers: &Beziers, ends: &[Ends], out: &mut dyn Write) -> std::io::Result<()> {
    let (mut min, mut max) = ([f32::INFINITY; 2], [f32::NEG_INFINITY; 2]);
    for s in 0..beziers.len() {
        for p in beziers.segment(s).into_iter().flatten() {
            min = [min[0].min(p[0]), min[1].min(p[1])];
            max = [max[0].max(p[0]), max[1].max(p[1])];
        }
    }
    if beziers.is_empty() {
        (min, max) = ([0.0; 2], [1.0; 2]);
    }
    let size = (max[0] - min[0]).max(max[1] - min[1]).max(1e-6);
    let margin = 0.02 * size;
    writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="{} {} {} {}">"#,
        min[0] - margin,
        min[1] - margin,
        max[0] - min[0] + 2.0 * margin,
        max[1] - min[1] + 2.0 * margin
    )?;
    writeln!(out, r#"<g fill="none" stroke="black" stroke-width="{}">"#, 0.002 * size)?;
    for (c, &e) in ends.iter().enumerate() {
        let segments = beziers.curve_segments()[c]..beziers.curve_segments()[c + 1];
        write!(out, r#"<path d=""#)?;
        for (i, s) in segments.enumerate() {
            let Some([b0, b1, b2, b3]) = beziers.segment(s) else { continue };
            if i == 0 {
                write!(out, "M{},{}", b0[0], b0[1])?;
            }
            write!(out, "C{},{},{},{},{},{}", b1[0], b1[1], b2[0], b2[1], b3[0], b3[1])?;
        }
        let close = if e == Ends::Closed { "Z" } else { "" };
        writeln!(out, r#"{close}"/>"#)?;
    }
    writeln!(out, "</g>\n</svg>")
}
