//! SVG output: one polyline per curve (a polygon for closed curves) in a viewBox fitted to every
//! point, y up. The polylines stream into a scratch file, since the viewBox that comes first is
//! known only at the end. Coordinates are the shortest text of each f32, so they read back exactly.

use std::io::{self, Write};
use std::path::Path;

use cardinal_tess::{Ends, Tessellation};

use crate::cli::formats::{ChunkWriter, InputChunk};
use crate::cli::output_file::TempFile;

pub struct Writer<'a> {
    out: &'a mut dyn Write,
    body: TempFile,
    min: [f32; 2],
    max: [f32; 2],
}

impl<'a> Writer<'a> {
    pub fn new(out: &'a mut dyn Write, scratch: &Path) -> io::Result<Self> {
        let body = TempFile::new(scratch, "svg-body")?;
        Ok(Writer { out, body, min: [f32::INFINITY; 2], max: [f32::NEG_INFINITY; 2] })
    }
}

impl ChunkWriter for Writer<'_> {
    fn write_chunk(&mut self, input: &InputChunk, t: &Tessellation) -> io::Result<()> {
        let body = self.body.writer();
        for (c, ends) in input.batch.ends().iter().enumerate() {
            let shape = if *ends == Ends::Closed { "polygon" } else { "polyline" };
            write!(body, r#"<{shape} points=""#)?;
            for (k, (_, _, p)) in t.curve_points(c).enumerate() {
                self.min = [self.min[0].min(p[0]), self.min[1].min(p[1])];
                self.max = [self.max[0].max(p[0]), self.max[1].max(p[1])];
                write!(body, "{}{},{}", if k == 0 { "" } else { " " }, p[0], -p[1])?;
            }
            writeln!(body, r#""/>"#)?;
        }
        Ok(())
    }

    fn finish(mut self: Box<Self>) -> io::Result<()> {
        let (min, max) = if self.min[0] > self.max[0] { ([0.0; 2], [1.0; 2]) } else { (self.min, self.max) };
        let size = [(max[0] - min[0]).max(1e-6), (max[1] - min[1]).max(1e-6)];
        let margin = 0.02 * size[0].max(size[1]);
        let (x0, y0, w, h) = (min[0] - margin, -max[1] - margin, size[0] + 2.0 * margin, size[1] + 2.0 * margin);
        let width = 1000.0;
        let height = (width * h / w).round();
        let out = &mut *self.out;
        writeln!(
            out,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="{x0} {y0} {w} {h}">"#
        )?;
        writeln!(out, r#"<rect x="{x0}" y="{y0}" width="{w}" height="{h}" fill="white"/>"#)?;
        let stroke = 0.0015 * w.max(h);
        writeln!(out, r##"<g fill="none" stroke="#1f5fa8" stroke-width="{stroke}" stroke-linejoin="round">"##)?;
        self.body.copy_to(out)?;
        writeln!(out, "</g>\n</svg>")
    }
}
