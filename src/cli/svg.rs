//! A picture of tessellated 2D curves (x, y of higher dimensions) as SVG polylines.

use std::io::Write;

use cardinal_tess::Tessellation;

/// One set of curves to draw, with a stroke colour and closedness per curve (a closed curve is
/// drawn back to its start).
pub struct Layer<'a> {
    pub curves: &'a Tessellation,
    pub style: &'a dyn Fn(usize) -> (&'static str, bool),
}

/// What else the picture shows, in data coordinates.
#[derive(Default)]
pub struct Annotations {
    /// Text anchored at (x, y).
    pub labels: Vec<(String, f32, f32)>,
    /// Small dots, with their colour.
    pub markers: Vec<([f32; 2], &'static str)>,
}

/// Draws the layers in a viewBox fitted to their points and the annotations (y up).
pub fn write(layers: &[Layer<'_>], notes: &Annotations, out: &mut dyn Write) -> std::io::Result<()> {
    let (mut min, mut max) = ([f32::INFINITY; 2], [f32::NEG_INFINITY; 2]);
    let mut extend = |p: &[f32]| {
        min = [min[0].min(p[0]), min[1].min(p[1])];
        max = [max[0].max(p[0]), max[1].max(p[1])];
    };
    for layer in layers {
        layer.curves.positions().chunks_exact(layer.curves.dims().count()).for_each(&mut extend);
    }
    notes.markers.iter().for_each(|(p, _)| extend(p));
    if min[0] > max[0] {
        (min, max) = ([0.0; 2], [1.0; 2]);
    }
    // Labels sit above their anchor: keep a text line's height above each in view.
    let line = 0.03 * (max[0] - min[0]).max(max[1] - min[1]);
    for &(_, x, y) in &notes.labels {
        min = [min[0].min(x), min[1].min(y)];
        max = [max[0].max(x), max[1].max(y + line)];
    }
    let size = [(max[0] - min[0]).max(1e-6), (max[1] - min[1]).max(1e-6)];
    let scale = size[0].max(size[1]);
    let margin = 0.02 * scale;
    let width = 1000.0;
    let height = width * (size[1] + 2.0 * margin) / (size[0] + 2.0 * margin);
    let (x0, y0, w, h) = (min[0] - margin, -max[1] - margin, size[0] + 2.0 * margin, size[1] + 2.0 * margin);
    writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height:.0}" viewBox="{x0} {y0} {w} {h}">"#
    )?;
    writeln!(out, r#"<rect x="{x0}" y="{y0}" width="100%" height="100%" fill="white"/>"#)?;
    writeln!(out, r#"<g fill="none" stroke-width="{}" stroke-linejoin="round">"#, 0.0012 * scale)?;
    for layer in layers {
        for c in 0..layer.curves.curve_count() {
            let (color, closed) = (layer.style)(c);
            let shape = if closed { "polygon" } else { "polyline" };
            write!(out, r#"<{shape} stroke="{color}" points=""#)?;
            for (_, _, p) in layer.curves.curve_points(c) {
                write!(out, "{:.2},{:.2} ", p[0], -p[1])?;
            }
            writeln!(out, r#""/>"#)?;
        }
    }
    writeln!(out, "</g>")?;
    for (p, color) in &notes.markers {
        writeln!(out, r#"<circle cx="{}" cy="{}" r="{}" fill="{color}"/>"#, p[0], -p[1], 0.004 * scale)?;
    }
    for (text, x, y) in &notes.labels {
        writeln!(
            out,
            r#"<text x="{x}" y="{}" font-family="sans-serif" font-size="{}">{text}</text>"#,
            -y,
            0.025 * scale
        )?;
    }
    writeln!(out, "</svg>")
}
