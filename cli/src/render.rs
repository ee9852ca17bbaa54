//! `cardinal-tess render`: curves in (CSV, JSON, NPZ), an antialiased PNG out. The input
//! streams chunk by chunk (long curves in pieces, joined across the cuts): each chunk is
//! converted exactly to Béziers, mapped to pixels, stroked on the CPU and drawn on the GPU
//! through a render pipeline with 4x MSAA, one mesh upload in flight at a time, so memory stays
//! bounded. Images past `BAND_PIXELS` are drawn in bands of whole rows, each with its own MSAA
//! target, re-reading the input per band. Without --view the input is also read once for its
//! bounds; stdin read more than once is spooled to an unnamed scratch file.

use std::io::{Seek, Write};
use std::path::{Path, PathBuf};

use cardinal_tess::bezier::to_bezier;
use cardinal_tess::gpu::GpuContext;
use cardinal_tess::gpu::{Image, StrokeCanvas};
use cardinal_tess::stroke::{StrokeMesh, StrokeOptions};
use cardinal_tess::{Dims, Ends, TessellateOptions};

use crate::formats::chunk::BytesRead;
use crate::formats::{self, ChunkBudget, ChunkReader, Format, Source};
use crate::output_file;
use crate::strokes::{self, StrokeRuns, StrokeStyle};

pub struct Args {
    pub input: Option<PathBuf>,
    pub output: PathBuf,
    pub from: Option<Format>,
    pub options: TessellateOptions,
    pub ends: Ends,
    pub width: f32,
    pub size: Option<[u32; 2]>,
    pub view: Option<[f64; 4]>,
    pub style: StrokeStyle,
    pub tolerance: f32,
    pub color: [f32; 4],
    pub background: [f32; 4],
    pub quiet: bool,
}

/// The widest side `--size` takes (and so the default width's cap); the pixel count is also
/// capped by [`StrokeCanvas::MAX_PIXELS`].
pub const MAX_SIDE: u32 = 16384;
/// The image width without --size.
const DEFAULT_WIDTH: u32 = 1024;

/// `WxH`, each side 1..=16384 and at most 2^25 pixels in all.
pub fn parse_size(text: &str) -> Result<[u32; 2], String> {
    let bad = || format!("`{text}` is not a size WxH (such as 1024x768)");
    let (w, h) = text.split_once(['x', 'X']).ok_or_else(bad)?;
    let (w, h): (u32, u32) = (w.trim().parse().map_err(|_| bad())?, h.trim().parse().map_err(|_| bad())?);
    if !(1..=MAX_SIDE).contains(&w) || !(1..=MAX_SIDE).contains(&h) {
        return Err(format!("size {w}x{h}: each side must be 1..={MAX_SIDE} pixels"));
    }
    if u64::from(w) * u64::from(h) > StrokeCanvas::MAX_PIXELS {
        return Err(format!("size {w}x{h} is more than {} pixels", StrokeCanvas::MAX_PIXELS));
    }
    Ok([w, h])
}

/// `X0,Y0,X1,Y1`, finite, with x1 > x0 and y1 > y0.
pub fn parse_view(text: &str) -> Result<[f64; 4], String> {
    let values: Vec<f64> = text
        .split(',')
        .map(|v| v.trim().parse::<f64>().ok().filter(|v| v.is_finite()))
        .collect::<Option<_>>()
        .ok_or_else(|| format!("`{text}` is not a view X0,Y0,X1,Y1 of four finite numbers"))?;
    let [x0, y0, x1, y1] = values[..] else {
        return Err(format!("`{text}` is not a view X0,Y0,X1,Y1 of four finite numbers"));
    };
    if !(x1 > x0 && y1 > y0) {
        return Err(format!("view {text}: x1 must exceed x0 and y1 exceed y0"));
    }
    if !((x1 - x0).is_finite() && (y1 - y0).is_finite()) {
        return Err(format!("view {text}: its width x1 - x0 and height y1 - y0 must be finite (below {:e})", f64::MAX));
    }
    Ok([x0, y0, x1, y1])
}

/// A CSS hex colour: `#rgb`, `#rrggbb` or `#rrggbbaa` (the `#` optional), as RGBA in 0..=1.
pub fn parse_color(text: &str) -> Result<[f32; 4], String> {
    let bad = || format!("`{text}` is not a colour #rrggbb (CSS hex, such as #1f77b4)");
    let hex = text.strip_prefix('#').unwrap_or(text);
    if !hex.bytes().all(|b| b.is_ascii_hexdigit()) {
        return Err(bad());
    }
    let digit = |i: usize| u8::from_str_radix(&hex[i..i + 1], 16).map_err(|_| bad());
    let byte = |i: usize| u8::from_str_radix(&hex[i..i + 2], 16).map_err(|_| bad());
    let rgba = match hex.len() {
        3 => [digit(0)? * 17, digit(1)? * 17, digit(2)? * 17, 255],
        6 => [byte(0)?, byte(2)?, byte(4)?, 255],
        8 => [byte(0)?, byte(2)?, byte(4)?, byte(6)?],
        _ => return Err(bad()),
    };
    Ok(rgba.map(|v| f32::from(v) / 255.0))
}

/// The finest `--tolerance` render takes, in pixels: the image stores 8 bits of coverage from 4
/// samples a pixel, so an outline closer than this to the true one changes no pixel; finer ones
/// only multiply the triangles (a 4-point hairpin makes 200 000 at 1e-6 and 34 million at 1e-7).
pub const MIN_TOLERANCE: f32 = 1e-3;

/// render's `--tolerance`: pixels, at least [`MIN_TOLERANCE`].
pub fn parse_tolerance(text: &str) -> Result<f32, String> {
    let v = parse_pixels(text)?;
    if v < MIN_TOLERANCE {
        return Err(format!(
            "{text} pixels is finer than an image shows (4 samples a pixel, 8 bits each): give at least \
             {MIN_TOLERANCE} (the default is 0.1)"
        ));
    }
    Ok(v)
}

/// A stroke width or tolerance in pixels: finite, above 0.
pub fn parse_pixels(text: &str) -> Result<f32, String> {
    let v = crate::numbers::parse_f32(text)?;
    if !(v.is_finite() && v > 0.0) {
        return Err(format!("{text} is not a finite number of pixels above 0"));
    }
    Ok(v)
}

/// A mesh is drawn (and emptied) once it holds this many vertices.
const MESH_VERTICES: usize = 1 << 18;

/// Input chunks of about this many output bytes: small, since each chunk's mesh is made whole.
const CHUNK_BYTES: u64 = 4 << 20;

fn open(from: Format, source: &Source, ends: Ends, read: &BytesRead) -> Result<Box<dyn ChunkReader>, String> {
    let budget = ChunkBudget { output_bytes: CHUNK_BYTES, samples: 16, tangents: false };
    formats::open_reader(from, source, ends, budget, read)
}

fn check_2d(dims: Dims, source: &Source) -> Result<(), String> {
    strokes::check_2d(dims, source, "render draws 2D curves")
}

/// The bounds (x0, y0, x1, y1) of every curve: of its Bézier control points, which hold it.
fn bounds(mut reader: Box<dyn ChunkReader>, args: &Args, source: &Source) -> Result<Option<[f64; 4]>, String> {
    let mut b: Option<[f64; 4]> = None;
    while let Some(chunk) = reader.next_chunk()? {
        check_2d(chunk.batch.dims(), source)?;
        let beziers = to_bezier(&chunk.batch, &args.options).map_err(|e| e.to_string())?;
        for s in 0..beziers.len() {
            for p in beziers.segment(s).expect("in range") {
                let (x, y) = (f64::from(p[0]), f64::from(p[1]));
                let r = b.get_or_insert([x, y, x, y]);
                *r = [r[0].min(x), r[1].min(y), r[2].max(x), r[3].max(y)];
            }
        }
        // A curve of one point still has its point.
        for p in chunk.batch.coords().chunks_exact(2) {
            let (x, y) = (f64::from(p[0]), f64::from(p[1]));
            let r = b.get_or_insert([x, y, x, y]);
            *r = [r[0].min(x), r[1].min(y), r[2].max(x), r[3].max(y)];
        }
    }
    Ok(b)
}

/// The view and the image size: the flags, else the bounds plus a 5% margin (and the stroke's
/// half width), widened to the image's aspect; the height fits the view's aspect without --size.
fn frame(args: &Args, bounds: Option<[f64; 4]>) -> Result<([f64; 4], [u32; 2]), String> {
    if let Some(view) = args.view {
        let size = args.size.unwrap_or_else(|| {
            let h = (f64::from(DEFAULT_WIDTH) * (view[3] - view[1]) / (view[2] - view[0])).round();
            [DEFAULT_WIDTH, h.clamp(1.0, f64::from(MAX_SIDE)) as u32]
        });
        return Ok((view, size));
    }
    let [x0, y0, x1, y1] = bounds.unwrap_or([-1.0, -1.0, 1.0, 1.0]);
    let extent = (x1 - x0).max(y1 - y0);
    let extent = if extent > 0.0 { extent } else { 2.0 * x0.abs().max(y0.abs()).max(1.0) };
    let margin = 0.05 * extent;
    let (mut w, mut h) = ((x1 - x0) + 2.0 * margin, (y1 - y0) + 2.0 * margin);
    let size = match args.size {
        Some(size) => size,
        None => {
            let height = (f64::from(DEFAULT_WIDTH) * h / w).round().clamp(1.0, f64::from(MAX_SIDE));
            [DEFAULT_WIDTH, height as u32]
        }
    };
    // The stroke's half width in pixels, as data units, on top of the margin.
    let pad = f64::from(args.width) * 0.5 * (w / f64::from(size[0])).max(h / f64::from(size[1]));
    w += 2.0 * pad;
    h += 2.0 * pad;
    // Widen one side to the image's aspect, centred.
    let aspect = f64::from(size[0]) / f64::from(size[1]);
    if w / h < aspect {
        w = h * aspect
    } else {
        h = w / aspect
    }
    let (cx, cy) = ((x0 + x1) * 0.5, (y0 + y1) * 0.5);
    let view = [cx - w * 0.5, cy - h * 0.5, cx + w * 0.5, cy + h * 0.5];
    if !(view.iter().all(|v| v.is_finite()) && view[2] > view[0] && view[3] > view[1]) {
        return Err("the curves' bounds give no view: pass --view".to_string());
    }
    Ok((view, size))
}

/// Copies stdin to an unnamed scratch file, for the second reading.
fn spool_stdin() -> Result<std::fs::File, String> {
    let dir = std::env::temp_dir();
    let path = dir.join(format!("cardinal-tess-render-{}.tmp", std::process::id()));
    let mut file = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .create_new(true)
        .open(&path)
        .map_err(|e| format!("cannot make a scratch file in {}: {e}", dir.display()))?;
    let _ = std::fs::remove_file(&path);
    std::io::copy(&mut std::io::stdin().lock(), &mut file).map_err(|e| format!("cannot read stdin: {e}"))?;
    file.flush().and_then(|_| file.rewind()).map_err(|e| format!("cannot spool stdin: {e}"))?;
    Ok(file)
}

/// Pixels of one band at most: the image is drawn in bands of whole rows, each through its own
/// 4x MSAA target (64 MiB at this size), so memory stays bounded however large the image; an
/// image of more than one band re-reads the input per band.
const BAND_PIXELS: u64 = 1 << 22;

/// Rows per band of an image of `size`.
fn band_rows(size: [u32; 2]) -> u32 {
    (BAND_PIXELS / u64::from(size[0])).clamp(1, u64::from(size[1])) as u32
}

pub fn run(args: Args) -> Result<(), String> {
    let stroke = args.style.options(args.width, args.tolerance);
    stroke.validate().map_err(|e| e.to_string())?;
    let mut source = Source::new(args.input.as_deref());
    let from = Format::choose(args.from, source.path.as_deref());
    // With --view the frame is known before reading; without, the bounds come first.
    let early = match args.view {
        Some(_) => Some(frame(&args, None)?),
        None => None,
    };
    let rereads = early.is_none_or(|(_, size)| band_rows(size) < size[1]);
    // Read more than once (bounds, bands), stdin is spooled to a scratch file (at /dev/fd/N).
    let spooled = match (rereads, &source.path) {
        (true, None) => Some(spool_stdin()?),
        _ => None,
    };
    if let Some(file) = &spooled {
        use std::os::fd::AsRawFd;
        let name = source.name.clone();
        source = Source::new(Some(Path::new(&format!("/dev/fd/{}", file.as_raw_fd()))));
        source.name = name;
    }
    let read = BytesRead::default();
    let (view, size) = match early {
        Some(frame) => frame,
        None => {
            let b = bounds(open(from, &source, args.ends, &read)?, &args, &source)?;
            frame(&args, b)?
        }
    };
    let context = GpuContext::new().map_err(|e| format!("render draws on the GPU: {e}"))?;
    let (device, queue) = (context.device(), context.queue());
    let rows = band_rows(size);
    let mut rgba = Vec::new();
    let (mut curves, mut triangles) = (0u64, 0u64);
    for top in (0..size[1]).step_by(rows as usize) {
        if let Some(file) = &spooled {
            let mut file = file;
            file.rewind().map_err(|e| format!("cannot reread stdin's copy: {e}"))?;
        }
        let band = [size[0], rows.min(size[1] - top)];
        let mut canvas = StrokeCanvas::new(device, queue, band, args.background, args.color).map_err(|e| match e {
            cardinal_tess::Error::ImageSize { max, .. } => format!(
                "a {}x{} image is larger than this GPU draws in one piece ({max} pixels a side, {} pixels in all): pass a smaller --size",
                size[0],
                size[1],
                StrokeCanvas::MAX_PIXELS
            ),
            e => e.to_string(),
        })?;
        let reader = open(from, &source, args.ends, &read)?;
        let (c, t) = draw_band(reader, &args, &source, &stroke, (view, size, top), &context, &mut canvas)?;
        // Every band draws every curve: count them once.
        if top == 0 {
            (curves, triangles) = (c, t);
        }
        let pixels = canvas.finish(device, queue).map_err(|e| e.to_string())?.rgba;
        if top == 0 {
            // The first band's rows moved, not copied (the only band of most images).
            rgba = pixels;
            rgba.reserve_exact(size[0] as usize * size[1] as usize * 4 - rgba.len());
        } else {
            rgba.extend_from_slice(&pixels);
        }
    }
    let image = Image { width: size[0], height: size[1], rgba };
    output_file::write_atomically(&args.output, |w| {
        let mut encoder = png::Encoder::new(w, image.width, image.height);
        encoder.set_color(png::ColorType::Rgba);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header().map_err(std::io::Error::other)?;
        writer.write_image_data(&image.rgba).map_err(std::io::Error::other)?;
        writer.finish().map_err(std::io::Error::other)
    })?;
    if !args.quiet {
        let info = context.adapter_info();
        eprintln!(
            "cardinal-tess: {} -> {} ({}x{}, {} triangles) on the GPU {} ({:?})",
            crate::count(curves, "curve"),
            args.output.display(),
            size[0],
            size[1],
            triangles,
            info.name,
            info.backend
        );
    }
    Ok(())
}

/// Streams `reader`'s curves through the stroker into `canvas`, the band of the `(view, size,
/// top)` frame from row `top`; returns the curves and triangles drawn.
fn draw_band(
    mut reader: Box<dyn ChunkReader>,
    args: &Args,
    source: &Source,
    stroke: &StrokeOptions,
    (view, size, top): ([f64; 4], [u32; 2], u32),
    context: &GpuContext,
    canvas: &mut StrokeCanvas,
) -> Result<(u64, u64), String> {
    let (device, queue) = (context.device(), context.queue());
    let (sx, sy) = (f64::from(size[0]) / (view[2] - view[0]), f64::from(size[1]) / (view[3] - view[1]));
    // Pixels of the band: rows from `top`, shifted in f64 (exact for whole rows) before rounding.
    let top = f64::from(top);
    let to_pixels =
        |p: [f32; 2]| [((f64::from(p[0]) - view[0]) * sx) as f32, ((view[3] - f64::from(p[1])) * sy - top) as f32];
    // The whole image's rectangle in the band's pixels (every band strokes what the image shows,
    // so each counts the same triangles).
    let image = [0.0, -top as f32, size[0] as f32, size[1] as f32 - top as f32];
    let mut runs = StrokeRuns::new(stroke)?.clipped_to(image, stroke);
    let mut mesh = StrokeMesh::new();
    let (mut curves, mut triangles) = (0u64, 0u64);
    while let Some(chunk) = reader.next_chunk()? {
        check_2d(chunk.batch.dims(), source)?;
        let mut beziers = to_bezier(&chunk.batch, &args.options).map_err(|e| e.to_string())?;
        beziers.map_2d(to_pixels);
        mesh.clear();
        for c in 0..chunk.batch.len() {
            let ends_here = runs.add(&mut mesh, &chunk, &beziers, c, c as u32);
            curves += u64::from(ends_here);
            // Drawn in parts of about 6 MiB of vertices, whatever the chunk holds: with one draw in
            // flight at a time (StrokeCanvas::draw waits for the last), that bounds the mesh's memory.
            if mesh.vertices.len() >= MESH_VERTICES {
                triangles += mesh.triangle_count() as u64;
                canvas.draw(device, queue, &mesh).map_err(|e| e.to_string())?;
                mesh.clear();
            }
        }
        triangles += mesh.triangle_count() as u64;
        canvas.draw(device, queue, &mesh).map_err(|e| e.to_string())?;
    }
    Ok((curves, triangles))
}
