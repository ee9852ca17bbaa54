//! `cardinal-tess tessellate`: curves in (CSV, JSON, NPZ), points out (CSV, JSON, NPZ, SVG),
//! streamed in chunks of curves (a long curve in pieces cut at segment boundaries).

use std::path::PathBuf;

use cardinal_tess::gpu::JobSize;
use cardinal_tess::{Ends, TessellateOptions};

use crate::backend::{Backend, Runner};
use crate::formats::chunk::BytesRead;
use crate::formats::resplit::OutputBounded;
use crate::formats::{self, ChunkBudget, Format, Source};
use crate::output_file::{self, Failed};
use crate::pipeline;
use crate::progress::Progress;

pub struct Args {
    pub input: Option<PathBuf>,
    pub output: Option<PathBuf>,
    pub from: Option<Format>,
    pub to: Option<Format>,
    pub options: TessellateOptions,
    pub ends: Ends,
    pub backend: Backend,
    pub quiet: bool,
    /// Output bytes per chunk (ChunkBudget::DEFAULT_OUTPUT_BYTES unless a test asks for less).
    pub chunk_bytes: u64,
}

/// The GeoJSON formats in and out when the job reads or writes GeoJSON (the output defaults to
/// the input's kind).
pub fn geojson_formats(args: &Args) -> Option<(Format, Format)> {
    let from = Format::choose(args.from, Source::new(args.input.as_deref()).path.as_deref());
    let path = args.output.as_deref().filter(|p| p.as_os_str() != "-");
    let named = args.to.or_else(|| Format::from_extension(path?));
    let to = named.unwrap_or(if crate::geojson::is_geojson(from) { from } else { Format::Csv });
    (crate::geojson::is_geojson(from) || crate::geojson::is_geojson(to)).then_some((from, to))
}

/// Refuses flags that do not fit the formats: GeoJSON only to GeoJSON, --tangents not in it,
/// --precision and --keep-degenerate only in it.
pub fn check_geojson_flags(
    geo: Option<(Format, Format)>,
    tangents: bool,
    precision: Option<u32>,
    keep_degenerate: bool,
) -> Result<(), String> {
    let Some((from, to)) = geo else {
        return match (precision, keep_degenerate) {
            (Some(_), _) => Err("--precision rounds GeoJSON output only".to_string()),
            (_, true) => Err("--keep-degenerate applies to GeoJSON input only".to_string()),
            _ => Ok(()),
        };
    };
    use crate::geojson::is_geojson;
    if !is_geojson(to) {
        return Err("tessellate writes GeoJSON input as GeoJSON (--to geojson or geojsonseq), keeping its f64 positions and members".to_string());
    }
    if !is_geojson(from) {
        return Err(crate::geojson::ONLY_FROM_GEOJSON.to_string());
    }
    if tangents {
        return Err("GeoJSON has no place for --tangents".to_string());
    }
    Ok(())
}

pub fn run(args: Args) -> Result<(), String> {
    let source = Source::new(args.input.as_deref());
    let from = Format::choose(args.from, source.path.as_deref());
    let to = Format::choose(args.to, args.output.as_deref().filter(|p| p.as_os_str() != "-"));
    let budget =
        ChunkBudget { output_bytes: args.chunk_bytes, samples: args.options.samples, tangents: args.options.tangents };
    let read = BytesRead::default();
    let reader = formats::open_reader(from, &source, args.ends, budget, &read)?;
    // In tolerance and spacing modes the counts follow the points: chunks past about twice the
    // budget (counted as 4D points, the largest) are cut again by their output.
    let point_bytes = 16 * if args.options.tangents { 2 } else { 1 };
    let max_points = args.chunk_bytes.saturating_mul(2) / point_bytes;
    let reader = Box::new(OutputBounded::new(reader, args.options, max_points));
    // A regular file's size (a pipe's says nothing) tells `auto` whether a GPU would pay.
    let file = source.path.as_ref().and_then(|p| std::fs::metadata(p).ok()).filter(|m| m.is_file());
    let size = file.map_or(JobSize::Unknown, |m| JobSize::InputBytes(m.len()));
    let runner = Runner::open(args.backend, args.quiet, size)?;
    let backend = runner.describe();
    let mut progress = Progress::new(args.quiet, source.len());
    let mut summary = None;
    output_file::stream_to(args.output.as_deref(), |out, scratch| {
        let writer = formats::open_writer(to, out, scratch, args.options.tangents)?;
        summary = Some(pipeline::run(reader, runner, args.options, writer, &read, &mut progress)?);
        Ok::<(), Failed>(())
    })?;
    // A warning, so even with --quiet: the bound does not hold on those segments.
    if let (Some(s), Some(t)) = (&summary, args.options.tolerance)
        && s.clamped > 0
    {
        // 1e-30 as `1e-30`, not thirty decimal places.
        let t = if (1e-4..1e6).contains(&t) { t.to_string() } else { format!("{t:e}") };
        eprintln!(
            "cardinal-tess: tolerance {t} needs more than {} samples on {}: clamped there, so those may stray further",
            TessellateOptions::MAX_SAMPLES,
            crate::count(s.clamped, "segment")
        );
    }
    if let (Some(s), false) = (summary, args.quiet) {
        eprintln!(
            "cardinal-tess: {} -> {} on the {backend}",
            crate::count(s.curves, "curve"),
            crate::count(s.points, "point")
        );
    }
    Ok(())
}
