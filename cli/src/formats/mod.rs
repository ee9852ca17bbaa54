//! The data formats of `tessellate`: which one a path or flag names, and the readers and
//! writers behind them. Readers hand out chunks of curves (long ones in pieces) so that any input runs in
//! bounded memory; writers take one tessellated chunk at a time, in input order.

pub mod chunk;
pub mod csv;
pub mod json;
pub mod npy;
pub mod npz;
pub mod resplit;
pub mod svg;
pub mod text;
pub mod zip_store;

use std::io::{self, Read, Write};
use std::path::{Path, PathBuf};

use cardinal_tess::{Ends, Tessellation};

pub use chunk::{ChunkBudget, InputChunk};

/// A file format, named by `--from` / `--to` or by the path's extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// `curve,x,y[,z[,w]]` (or tessellate's CSV output) in, `curve,segment,u,x,y[,z[,w]]` out.
    Csv,
    /// An array of curves, each an array of points or `{"curve": id, "points": [...]}`.
    Json,
    /// NumPy `.npz`: `points` (N, D) and `offsets` (one per curve plus one).
    Npz,
    /// Output only, 2D only: a polyline (tessellate) or path (bezier) per curve, y up.
    Svg,
    /// GeoJSON (RFC 7946): lines and polygon rings as curves; written by tessellate from
    /// GeoJSON input, the same features smoothed.
    Geojson,
    /// GeoJSON Text Sequence (RFC 8142): a feature per line, as GeoJSON.
    Geojsonseq,
}

impl Format {
    /// The format `flag` names, else the one `path`'s extension names, else CSV (stdin, stdout
    /// or an unknown extension).
    pub fn choose(flag: Option<Format>, path: Option<&Path>) -> Format {
        flag.or_else(|| Format::from_extension(path?)).unwrap_or(Format::Csv)
    }

    /// The format `path`'s extension names, if any.
    pub fn from_extension(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        Some(match ext.as_str() {
            "csv" => Format::Csv,
            "json" => Format::Json,
            "npz" => Format::Npz,
            "svg" => Format::Svg,
            "geojson" => Format::Geojson,
            "geojsons" | "geojsonl" => Format::Geojsonseq,
            _ => return None,
        })
    }
}

/// Where input comes from: a file, or stdin for `None` and `-`.
pub struct Source {
    pub path: Option<PathBuf>,
    /// The name used in messages: the path, or `stdin`.
    pub name: String,
}

impl Source {
    pub fn new(path: Option<&Path>) -> Source {
        let path = path.filter(|p| p.as_os_str() != "-").map(Path::to_path_buf);
        let name = path.as_ref().map_or("stdin".to_string(), |p| p.display().to_string());
        Source { path, name }
    }

    /// The input's size in bytes, when it is a file (for progress).
    pub fn len(&self) -> Option<u64> {
        std::fs::metadata(self.path.as_ref()?).ok().map(|m| m.len())
    }

    /// Opens the input for reading, counting the bytes read into `progress`.
    pub fn open(&self, progress: &chunk::BytesRead) -> Result<Box<dyn Read + Send>, String> {
        let inner: Box<dyn Read + Send> = match &self.path {
            Some(path) => Box::new(std::fs::File::open(path).map_err(|e| format!("cannot read {}: {e}", self.name))?),
            None => Box::new(io::stdin()),
        };
        Ok(Box::new(chunk::Counting { inner, count: progress.clone() }))
    }
}

/// Reads chunks of curves (long ones cut into pieces at segment boundaries), in input order.
pub trait ChunkReader: Send {
    /// The next chunk, or `None` at the end. Errors are one sentence naming the input, line and curve.
    fn next_chunk(&mut self) -> Result<Option<InputChunk>, String>;
}

/// Opens a reader of `format` over `source`; every curve gets `ends`.
pub fn open_reader(
    format: Format,
    source: &Source,
    ends: Ends,
    budget: ChunkBudget,
    progress: &chunk::BytesRead,
) -> Result<Box<dyn ChunkReader>, String> {
    Ok(match format {
        Format::Csv => Box::new(csv::Reader::new(source.open(progress)?, &source.name, ends, budget)),
        Format::Json => Box::new(json::reader(source.open(progress)?, &source.name, ends, budget)),
        Format::Npz => Box::new(npz::reader(source, ends, budget, progress)?),
        Format::Svg => return Err("SVG is an output format only: read CSV, JSON or NPZ".to_string()),
        Format::Geojson => crate::geojson::reader(source, false, ends, budget, progress)?,
        Format::Geojsonseq => crate::geojson::reader(source, true, ends, budget, progress)?,
    })
}

/// Writes tessellated chunks, in input order, then finishes the file.
pub trait ChunkWriter {
    /// Writes the tessellation `t` of `input`, whose ids name the curves.
    fn write_chunk(&mut self, input: &InputChunk, t: &Tessellation) -> io::Result<()>;
    /// Writes whatever the format keeps for the end (footers, assembled archives).
    fn finish(self: Box<Self>) -> io::Result<()>;
}

/// A writer of `format` into `out`; formats that assemble their file at the end keep their
/// parts in temporary files in `scratch`.
pub fn open_writer<'a>(
    format: Format,
    out: &'a mut dyn Write,
    scratch: &Path,
    tangents: bool,
) -> io::Result<Box<dyn ChunkWriter + 'a>> {
    Ok(match format {
        Format::Csv => Box::new(csv::Writer::new(out, tangents)),
        Format::Json => Box::new(json::Writer::new(out, scratch)),
        Format::Npz => Box::new(npz::Writer::new(out, scratch, tangents)?),
        Format::Svg => Box::new(svg::Writer::new(out, scratch)?),
        Format::Geojson | Format::Geojsonseq => return Err(io::Error::other(crate::geojson::ONLY_FROM_GEOJSON)),
    })
}

/// Formats output points `0..points` as text on all cores, in pieces written in order, so that
/// text for only a few pieces is held at once. `fill` writes the text of one range of points.
pub fn write_parallel(
    out: &mut dyn Write,
    points: usize,
    fill: impl Fn(std::ops::Range<usize>, &mut Vec<u8>) -> io::Result<()> + Sync,
) -> io::Result<()> {
    use rayon::prelude::*;
    const PIECE: usize = 1 << 14;
    let pieces_at_once = 4 * rayon::current_num_threads();
    let mut texts: Vec<Vec<u8>> = vec![Vec::new(); pieces_at_once];
    let mut start = 0;
    while start < points {
        let ranges: Vec<_> = (0..pieces_at_once)
            .map(|k| (start + k * PIECE).min(points)..(start + (k + 1) * PIECE).min(points))
            .collect();
        texts.par_iter_mut().zip(ranges).try_for_each(|(text, range)| {
            text.clear();
            fill(range, text)
        })?;
        for text in &texts {
            out.write_all(text)?;
        }
        start += pieces_at_once * PIECE;
    }
    Ok(())
}

#[cfg(test)]
mod tests;

/// The end of the sentence for a coordinate beyond the library's range: "is outside the
/// accepted range ±1e30".
pub fn out_of_range() -> String {
    format!("is outside the accepted range ±{:e}", cardinal_tess::MAX_COORDINATE)
}

/// Text from the input, cut to 60 characters and escaped, for a one-line message.
pub fn quote(text: &str) -> String {
    let mut cut: String = text.chars().take(60).collect::<String>().escape_debug().collect();
    if text.chars().nth(60).is_some() {
        cut.push_str("...");
    }
    cut
}
