//! The one SVG writer of curve pictures (`tessellate --to svg`, `bezier --to svg`, the demo).
//! Every picture: y up (data coordinates inside a group flipped by `scale(1 -1)`), a viewBox
//! fitted to its points by [`Bounds::fit`], `width` and `height`, a white background, numbers as
//! the shortest f32 text and never `-0`, and never a non-finite number: such a value is an error.
//! SVG is a 2D picture, so 3D and 4D data is refused ([`require_2d`]) rather than projected.

use std::io::{self, Write};

use cardinal_tess::Dims;

use crate::output_file::bad_data;

/// The colour of single-colour pictures.
pub const STROKE: &str = "#1f5fa8";

/// The error for data that is not 2D, naming its dimension.
pub fn require_2d(dims: Dims) -> Result<(), String> {
    match dims {
        Dims::D2 => Ok(()),
        other => Err(format!(
            "SVG draws 2D curves, but the input is {}D ({} components per point): write CSV, JSON or NPZ instead",
            other.count(),
            other.count()
        )),
    }
}

/// `v` without the sign of a zero, so that `-0` never appears.
fn unsigned_zero(v: f64) -> f64 {
    v + 0.0
}

/// Writes `x,y`: the shortest text of each f32, `-0` as `0`; a non-finite value is an error.
pub fn xy(out: &mut dyn Write, x: f32, y: f32) -> io::Result<()> {
    if !(x.is_finite() && y.is_finite()) {
        return Err(bad_data(
            "internal error: a point to draw is not finite, and SVG cannot hold it; please report this",
        ));
    }
    write!(out, "{},{}", x + 0.0, y + 0.0)
}

/// Writes one curve's 2D points `coords` (x, y, x, y, ..) as a polyline, or a polygon when
/// `closed` (drawn back to its start); `stroke` overrides the picture's colour.
pub fn polyline(out: &mut dyn Write, coords: &[f32], closed: bool, stroke: Option<&str>) -> io::Result<()> {
    polyline_start(out, closed, stroke)?;
    polyline_points(out, coords, true)?;
    polyline_end(out)
}

/// The start of a polyline (or polygon) whose points follow, in one or more pieces.
pub fn polyline_start(out: &mut dyn Write, closed: bool, stroke: Option<&str>) -> io::Result<()> {
    let shape = if closed { "polygon" } else { "polyline" };
    write!(out, "<{shape}")?;
    if let Some(color) = stroke {
        write!(out, r#" stroke="{color}""#)?;
    }
    out.write_all(br#" points=""#)
}

/// Points of a polyline begun by [`polyline_start`]; `first` for its first piece.
pub fn polyline_points(out: &mut dyn Write, coords: &[f32], first: bool) -> io::Result<()> {
    for (k, p) in coords.chunks_exact(2).enumerate() {
        if k > 0 || !first {
            out.write_all(b" ")?;
        }
        xy(out, p[0], p[1])?;
    }
    Ok(())
}

/// The end of a polyline begun by [`polyline_start`].
pub fn polyline_end(out: &mut dyn Write) -> io::Result<()> {
    out.write_all(b"\"/>\n")
}

/// The box around a picture's points, in data coordinates (in f64: the size of a box spanning
/// the f32 range does not overflow).
#[derive(Clone, Copy)]
pub struct Bounds {
    min: [f64; 2],
    max: [f64; 2],
}

impl Default for Bounds {
    fn default() -> Self {
        Bounds { min: [f64::INFINITY; 2], max: [f64::NEG_INFINITY; 2] }
    }
}

impl Bounds {
    /// Takes in one point; non-finite ones are left out (writing them is the error).
    pub fn add(&mut self, x: f32, y: f32) {
        if x.is_finite() && y.is_finite() {
            let (x, y) = (f64::from(x), f64::from(y));
            self.min = [self.min[0].min(x), self.min[1].min(y)];
            self.max = [self.max[0].max(x), self.max[1].max(y)];
        }
    }

    /// Takes in flat 2D points (x, y, x, y, ..).
    pub fn add_coords(&mut self, coords: &[f32]) {
        coords.chunks_exact(2).for_each(|p| self.add(p[0], p[1]));
    }

    /// The longer side of the box (1 when it is empty or a point): the scale of the picture.
    pub fn extent(&self) -> f64 {
        let longer = (self.max[0] - self.min[0]).max(self.max[1] - self.min[1]);
        if longer > 0.0 { longer } else { 1.0 }
    }

    /// The view of the points with a 2 % margin; the unit square when there are none.
    pub fn fit(&self) -> View {
        let (min, max) = if self.min[0] > self.max[0] { ([0.0; 2], [1.0; 2]) } else { (self.min, self.max) };
        let size = [max[0] - min[0], max[1] - min[1]];
        let longer = Bounds { min, max }.extent();
        let margin = 0.02 * longer;
        let (w, h) = (size[0] + 2.0 * margin, size[1] + 2.0 * margin);
        // The flipped group draws data y at -y: the top of the view is -(max y).
        View { x0: min[0] - margin, y0: -(max[1] + margin), w, h, unit: longer + 2.0 * margin }
    }
}

/// Where a picture's data sits on the page: the viewBox, in the flipped coordinates, and the
/// length that strokes, dots and text scale with.
pub struct View {
    x0: f64,
    y0: f64,
    w: f64,
    h: f64,
    unit: f64,
}

impl View {
    /// Opens the picture: the `<svg>` element with its size (the longer side 1000 px), the
    /// background, and the y-up group with the default stroke; [`View::end`] closes it.
    pub fn begin(&self, out: &mut dyn Write) -> io::Result<()> {
        let (x0, y0, w, h) = (unsigned_zero(self.x0), unsigned_zero(self.y0), self.w, self.h);
        let px = |side: f64| (1000.0 * side / w.max(h)).round().max(1.0);
        writeln!(
            out,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{}" height="{}" viewBox="{x0} {y0} {w} {h}">"#,
            px(w),
            px(h)
        )?;
        writeln!(out, r#"<rect x="{x0}" y="{y0}" width="{w}" height="{h}" fill="white"/>"#)?;
        writeln!(
            out,
            r#"<g transform="scale(1 -1)" fill="none" stroke="{STROKE}" stroke-width="{}" stroke-linejoin="round">"#,
            self.length(0.0015)
        )
    }

    /// Closes the picture [`View::begin`] opened.
    pub fn end(out: &mut dyn Write) -> io::Result<()> {
        writeln!(out, "</g>\n</svg>")
    }

    /// A small filled dot at (x, y).
    pub fn dot(&self, out: &mut dyn Write, x: f32, y: f32, color: &str) -> io::Result<()> {
        let (cx, cy) = (x + 0.0, y + 0.0);
        writeln!(out, r#"<circle cx="{cx}" cy="{cy}" r="{}" fill="{color}" stroke="none"/>"#, self.length(0.004))
    }

    /// Text (markup, already escaped) with its baseline starting at (x, y), upright.
    pub fn text(&self, out: &mut dyn Write, x: f32, y: f32, markup: &str) -> io::Result<()> {
        // The text's own flip undoes the group's: (x, -y) flipped twice lands at (x, y), upright.
        let (x, y) = (x + 0.0, -y + 0.0);
        writeln!(
            out,
            r#"<text x="{x}" y="{y}" transform="scale(1 -1)" fill="black" stroke="none" font-family="sans-serif" font-size="{}">{markup}</text>"#,
            self.length(0.025)
        )
    }

    /// `fraction` of the picture's size, for strokes, dots and text (as f32: short text).
    fn length(&self, fraction: f64) -> f32 {
        (fraction * self.unit) as f32
    }
}
