//! A picture of tessellated 2D curves (x, y of higher dimensions) as SVG polylines.

use std::io::Write;

use cardinal_tess::Tessellation;

/// Draws each curve of `t` as a polyline in a viewBox fitted to the points (y up), with the
/// stroke colour and closedness `style(curve)` (a closed curve is drawn back to its start), and
/// `labels` (text, x, y in data coordinates).
pub fn write(
    t: &Tessellation,
    style: impl Fn(usize) -> (&'static str, bool),
    labels: &[(String, f32, f32)],
    out: &mut impl Write,
) -> std::io::Result<()> {
    let d = t.dims().count();
    let (mut min, mut max) = ([f32::INFINITY; 2], [f32::NEG_INFINITY; 2]);
    for p in t.positions().chunks_exact(d) {
        for c in 0..2 {
            min[c] = min[c].min(p[c]);
            max[c] = max[c].max(p[c]);
        }
    }
    if t.is_empty() {
        (min, max) = ([0.0; 2], [1.0; 2]);
    }
    // Labels sit above their anchor: keep a text line's height above each in view.
    let line = 0.03 * (max[0] - min[0]).max(max[1] - min[1]);
    for &(_, x, y) in labels {
        min = [min[0].min(x), min[1].min(y)];
        max = [max[0].max(x), max[1].max(y + line)];
    }
    let size = [(max[0] - min[0]).max(1e-6), (max[1] - min[1]).max(1e-6)];
    let margin = 0.02 * size[0].max(size[1]);
    let stroke = 0.0012 * size[0].max(size[1]);
    let width = 1000.0;
    let height = width * (size[1] + 2.0 * margin) / (size[0] + 2.0 * margin);
    writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height:.0}" viewBox="{} {} {} {}">"#,
        min[0] - margin,
        -max[1] - margin,
        size[0] + 2.0 * margin,
        size[1] + 2.0 * margin
    )?;
    writeln!(
        out,
        r#"<rect x="{}" y="{}" width="100%" height="100%" fill="white"/>"#,
        min[0] - margin,
        -max[1] - margin
    )?;
    writeln!(out, r#"<g fill="none" stroke-width="{stroke}" stroke-linejoin="round">"#)?;
    for c in 0..t.curve_count() {
        let (color, closed) = style(c);
        let shape = if closed { "polygon" } else { "polyline" };
        write!(out, r#"<{shape} stroke="{color}" points=""#)?;
        for (_, _, p) in t.curve_points(c) {
            write!(out, "{:.2},{:.2} ", p[0], -p[1])?;
        }
        writeln!(out, r#""/>"#)?;
    }
    writeln!(out, "</g>")?;
    let font = 0.025 * size[0].max(size[1]);
    for (text, x, y) in labels {
        writeln!(out, r#"<text x="{x}" y="{}" font-family="sans-serif" font-size="{font}">{text}</text>"#, -y)?;
    }
    writeln!(out, "</svg>")
}
