//! GeoJSON's lines as chunks of curves, for the commands that take any input (`bezier`,
//! `render`, `mesh`): each LineString (and each part of a MultiLineString) a curve with the
//! run's `--ends`, each Polygon ring a closed curve, GeometryCollections recursively; Points
//! and null geometries have no curve. Positions become f32 (these commands' outputs are f32 or
//! pixels; `tessellate` keeps f64, see the module above). A chunk holds curves of one end mode,
//! so a file that mixes lines and polygons alternates chunks, in input order; every curve's id
//! is its feature's index.

use std::collections::VecDeque;

use cardinal_tess::{Dims, Ends};

use super::read::{Item, Items};
use super::{check_distinct, curve_of, feature_error, geometry_of};
use crate::formats::chunk::{BytesRead, ChunkBudget, ChunkBuilder, InputChunk};
use crate::formats::{ChunkReader, Source};

/// A reader of the GeoJSON text (or, with `sequence`, the GeoJSON Text Sequence) of `source`.
pub fn reader(
    source: &Source,
    sequence: bool,
    ends: Ends,
    budget: ChunkBudget,
    progress: &BytesRead,
) -> Result<Box<dyn ChunkReader>, String> {
    let items = Items::spawn(source.open(progress)?, &source.name, sequence);
    let name = source.name.clone();
    Ok(Box::new(Reader {
        items,
        name,
        ends,
        budget,
        builder: None,
        dims: None,
        ready: VecDeque::new(),
        features: 0,
        done: false,
    }))
}

struct Reader {
    items: Items,
    name: String,
    ends: Ends,
    budget: ChunkBudget,
    /// The builder of the run of curves under way: their end mode and dims, and it.
    builder: Option<(Ends, ChunkBuilder)>,
    /// The input's dimension, once a line has shown it.
    dims: Option<Dims>,
    /// Chunks finished, in order.
    ready: VecDeque<InputChunk>,
    features: u64,
    done: bool,
}

impl ChunkReader for Reader {
    fn next_chunk(&mut self) -> Result<Option<InputChunk>, String> {
        loop {
            if let Some(chunk) = self.ready.pop_front() {
                return Ok(Some(chunk));
            }
            if let Some((_, builder)) = &mut self.builder
                && let Some(chunk) = builder.take_ready().map_err(|e| format!("{}: {e}", self.name))?
            {
                return Ok(Some(chunk));
            }
            if self.done {
                return Ok(None);
            }
            match self.items.next()? {
                Some(Item::Feature(members) | Item::Whole(members)) => self.add(&members)?,
                Some(Item::Member { .. }) => {}
                None => {
                    self.done = true;
                    if !self.end_run()? {
                        // No curve at all: one empty chunk, so that writers learn the dimension.
                        self.ready.push_back(InputChunk::empty(Dims::D2, self.ends));
                    }
                }
            }
        }
    }
}

impl Reader {
    /// Adds a feature's (or a geometry's) lines as curves.
    fn add(&mut self, members: &super::read::Object) -> Result<(), String> {
        let index = self.features;
        self.features += 1;
        let name = self.name.clone();
        let named = |message: String| feature_error(&name, index, members, &message);
        let (geometry, _) = geometry_of(members, false).map_err(named)?;
        for (k, line) in geometry.lines().into_iter().enumerate() {
            let (ends, coords) = curve_of(line, self.ends);
            check_distinct(line, ends == Ends::Closed).map_err(|e| named(format!("line {k}: {e}")))?;
            let dims = if line.dims == 3 { Dims::D3 } else { Dims::D2 };
            if let Some(d) = self.dims.filter(|&d| d != dims) {
                return Err(named(format!(
                    "line {k} is {}D after {}D lines: this command takes one dimension (tessellate takes both)",
                    dims.count(),
                    d.count()
                )));
            }
            self.dims = Some(dims);
            if !matches!(&self.builder, Some((e, _)) if *e == ends) {
                self.end_run()?;
                self.builder = Some((ends, ChunkBuilder::new(dims, ends, self.budget)));
            }
            let (_, builder) = self.builder.as_mut().expect("made above");
            let coords: Vec<f32> = coords.iter().map(|&v| v as f32).collect();
            let push = |builder: &mut ChunkBuilder| -> Result<(), crate::formats::chunk::PushError> {
                builder.begin(index as i64);
                builder.extend(&coords)?;
                builder.end()
            };
            push(builder).map_err(|e| named(format!("line {k}: {e}")))?;
        }
        Ok(())
    }

    /// Ends the run under way, its chunks queued; false when there was none.
    fn end_run(&mut self) -> Result<bool, String> {
        let Some((_, mut builder)) = self.builder.take() else { return Ok(false) };
        builder.finish();
        while let Some(chunk) = builder.take_ready().map_err(|e| format!("{}: {e}", self.name))? {
            self.ready.push_back(chunk);
        }
        Ok(true)
    }
}
