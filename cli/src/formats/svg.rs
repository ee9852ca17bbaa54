//! SVG output: one polyline per curve (a polygon for closed curves), drawn by the shared writer
//! in `crate::svg` (y up, a fitted viewBox, 2D only). The polylines stream into a scratch file,
//! since the viewBox that comes first is known only at the end. Coordinates are the shortest
//! text of each f32, so they read back exactly.

use std::io::{self, Write};
use std::path::Path;

use cardinal_tess::{Ends, Tessellation};

use crate::formats::{ChunkWriter, InputChunk};
use crate::output_file::{TempFile, bad_data};
use crate::svg::{self, Bounds, View};

pub struct Writer<'a> {
    out: &'a mut dyn Write,
    body: TempFile,
    bounds: Bounds,
}

impl<'a> Writer<'a> {
    pub fn new(out: &'a mut dyn Write, scratch: &Path) -> io::Result<Self> {
        let body = TempFile::new(scratch)?;
        Ok(Writer { out, body, bounds: Bounds::default() })
    }
}

impl ChunkWriter for Writer<'_> {
    fn write_chunk(&mut self, input: &InputChunk, t: &Tessellation) -> io::Result<()> {
        svg::require_2d(t.dims()).map_err(bad_data)?;
        let offsets = t.curve_offsets();
        for c in 0..input.ids.len() {
            let coords = &t.positions()[2 * offsets[c]..2 * offsets[c + 1]];
            self.bounds.add_coords(coords);
            // A curve cut into pieces is one polyline over its chunks.
            let body = self.body.writer();
            if input.starts(c) {
                svg::polyline_start(body, input.ends == Ends::Closed, None)?;
            }
            svg::polyline_points(body, coords, input.starts(c))?;
            if input.ends_here(c) {
                svg::polyline_end(body)?;
            }
        }
        Ok(())
    }

    fn finish(mut self: Box<Self>) -> io::Result<()> {
        let view = self.bounds.fit();
        view.begin(self.out)?;
        self.body.copy_to(self.out)?;
        View::end(self.out)
    }
}
