//! The `cardinal-tess` command line: thin, it parses, calls the library and reports.

mod backend;
mod bench;
mod bezier;
mod demo;
mod formats;
mod geojson;
mod info;
mod mesh;
mod numbers;
mod output_file;
mod output_format;
mod pipeline;
mod progress;
mod render;
mod stdout;
mod strokes;
mod svg;
mod tessellate;

/// `1 curve`, `2 curves`: a count and its noun, for messages.
pub fn count(n: impl Into<u64>, noun: &str) -> String {
    let n = n.into();
    if n == 1 { format!("1 {noun}") } else { format!("{n} {noun}s") }
}

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, CommandFactory, FromArgMatches, Parser, Subcommand};

use backend::Backend;
use cardinal_tess::{Ends, Parameterization, TessellateOptions};
use formats::{ChunkBudget, Format};

/// Tessellate Cardinal (Catmull-Rom) splines on the GPU, checked against a CPU reference.
#[derive(Parser)]
#[command(name = "cardinal-tess", version)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

/// The shape of the curves: tension, ends and parameterization.
#[derive(Args)]
struct CurveArgs {
    /// Tension k in [0, 1]: the tangent at P_i is k (P_{i+1} - P_{i-1}); 0.5 is Catmull-Rom.
    #[arg(long, default_value_t = 0.5, value_parser = parse_unit::<true>)]
    tension: f32,
    /// End mode of every curve: reflect, clamp, phantom or closed.
    #[arg(long, default_value = "reflect")]
    ends: Ends,
    /// Knot parameterization: uniform (alpha 0), centripetal (0.5) or chordal (1).
    #[arg(long, default_value = "uniform", conflicts_with = "alpha")]
    param: Parameterization,
    /// Knot parameterization exponent alpha in [0, 1] (instead of --param).
    #[arg(long, value_parser = parse_unit::<false>)]
    alpha: Option<f32>,
}

impl CurveArgs {
    fn options(&self) -> TessellateOptions {
        TessellateOptions::DEFAULT.with_tension(self.tension).with_alpha(self.alpha.unwrap_or(self.param.alpha()))
    }
}

#[derive(Subcommand)]
enum Command {
    /// The main job: a bundled sample batch on the GPU, checked against the CPU, drawn as SVG.
    Demo {
        /// Where to write the picture.
        #[arg(short, long, default_value = "demo.svg", value_parser = output_file::parse_output_path)]
        output: PathBuf,
    },
    /// Tessellate curves from CSV, JSON or NPZ into CSV, JSON, NPZ or SVG (2D), streaming any size.
    ///
    /// Formats follow the extension (stdin and stdout are CSV) unless --from / --to name one.
    /// CSV: `curve,x,y[,z[,w]]` (or this command's own CSV output) in, `curve,segment,u,x,y[,z[,w]]`
    /// out. JSON: an array of curves,
    /// each an array of points or {"curve": id, "points": [[x, y], ..]}. NPZ: `points` (N, D) and
    /// `offsets` (one per curve plus one) in; `points`, `offsets`, `curve`, `segment`, `u` out.
    Tessellate {
        /// Input file; `-` or nothing reads stdin.
        input: Option<PathBuf>,
        /// Output file; `-` or nothing writes stdout.
        #[arg(short, long, value_parser = output_file::parse_output_path)]
        output: Option<PathBuf>,
        /// Input format (instead of the input's extension): csv, json, npz, geojson or
        /// geojsonseq.
        #[arg(long, value_enum, value_parser = parse_input_format)]
        from: Option<Format>,
        /// Output format (instead of the output's extension).
        #[arg(long, value_enum)]
        to: Option<Format>,
        /// No progress bar and no summary on stderr: only errors.
        #[arg(short, long)]
        quiet: bool,
        /// Output bytes per streamed chunk (tuning and tests; chunks hold whole curves).
        #[arg(long, hide = true, default_value_t = ChunkBudget::DEFAULT_OUTPUT_BYTES,
              value_parser = clap::value_parser!(u64).range(1..))]
        chunk_bytes: u64,
        #[command(flatten)]
        curve: CurveArgs,
        /// Samples per segment, 1..=65536.
        #[arg(long, default_value_t = 16, value_parser = clap::value_parser!(u32).range(1..=65536))]
        samples: u32,
        /// Adaptive sampling instead of --samples: each segment gets the samples that keep the
        /// polyline within this distance of the curve (in the curve's units).
        #[arg(long, conflicts_with = "samples", value_parser = parse_tolerance)]
        tolerance: Option<f32>,
        /// Equal arc-length spacing instead of --samples: a point every this much arc length
        /// along each curve from its first point (an open curve also ends with its end point).
        /// Runs on the GPU or the CPU like the other modes (counts may differ by one, see README).
        #[arg(long, conflicts_with_all = ["samples", "tolerance"], value_parser = parse_spacing)]
        spacing: Option<f32>,
        /// Also output dF/du (columns dx,dy[,dz[,dw]] after the position).
        #[arg(long)]
        tangents: bool,
        /// GeoJSON output: round coordinates to this many decimals (default: the shortest text
        /// that reads back as the same f64).
        #[arg(long, value_parser = clap::value_parser!(u32).range(0..=17))]
        precision: Option<u32>,
        /// GeoJSON: pass a line with too few distinct positions (2, or 3 for a ring) through
        /// unchanged instead of failing the job.
        #[arg(long)]
        keep_degenerate: bool,
        /// Where to run.
        #[arg(long, value_enum, default_value_t = Backend::Auto)]
        backend: Backend,
    },
    /// Convert every segment exactly to a cubic Bézier: CSV (`curve,segment,x0,y0,..,x3,y3`) or
    /// SVG (a path of `C` commands per curve, 2D only). Runs on the CPU.
    ///
    /// The output format follows OUTPUT's extension (stdout is CSV) unless --to names one.
    Bezier {
        /// Input CSV, JSON or NPZ; `-` or nothing reads stdin.
        input: Option<PathBuf>,
        /// Input format (instead of the input's extension): csv, json or npz.
        #[arg(long, value_enum, value_parser = parse_input_format)]
        from: Option<Format>,
        /// Output file; `-` or nothing writes stdout.
        #[arg(short, long, value_parser = output_file::parse_output_path)]
        output: Option<PathBuf>,
        /// Output format (instead of the output's extension): csv or svg.
        #[arg(long, value_enum, value_parser = parse_bezier_format)]
        to: Option<Format>,
        /// No summary on stderr: only errors.
        #[arg(short, long)]
        quiet: bool,
        #[command(flatten)]
        curve: CurveArgs,
        /// auto, cpu or gpu, as for tessellate: auto and cpu both run on the CPU, the only path
        /// for the Bézier form (a few multiply-adds per segment); gpu is refused (exit 2).
        #[arg(long, value_enum, default_value_t = Backend::Auto, hide_possible_values = true)]
        backend: Backend,
    },
    /// Draw curves as antialiased strokes (4x MSAA, on the GPU) into a PNG.
    ///
    /// The data point (x, y) lands at pixel ((x - x0) / (x1 - x0) * W, (y1 - y) / (y1 - y0) * H)
    /// for --view x0,y0,x1,y1 and --size WxH (y up; pixel (i, j) covers [i, i+1) x [j, j+1)).
    /// The input streams like tessellate's; 2D curves only.
    Render {
        /// Input file; `-` or nothing reads stdin.
        input: Option<PathBuf>,
        /// The PNG to write (written whole or not at all).
        #[arg(short, long, value_parser = output_file::parse_output_path)]
        output: PathBuf,
        /// Input format (instead of the input's extension): csv, json or npz.
        #[arg(long, value_enum, value_parser = parse_input_format)]
        from: Option<Format>,
        /// Stroke width in pixels.
        #[arg(long, default_value_t = 2.0, value_parser = render::parse_pixels)]
        width: f32,
        /// Image size WxH in pixels (default: 1024 wide, the height fitted to the view's aspect).
        #[arg(long, value_parser = render::parse_size)]
        size: Option<[u32; 2]>,
        /// The data rectangle shown, X0,Y0,X1,Y1 (default: every curve's bounds plus a margin,
        /// widened to the image's aspect).
        #[arg(long, value_parser = render::parse_view, allow_hyphen_values = true)]
        view: Option<[f64; 4]>,
        #[command(flatten)]
        style: strokes::StrokeStyle,
        /// How far the stroke's outline may stray from the true one, in pixels (at least 0.001).
        #[arg(long, default_value_t = 0.1, value_parser = render::parse_tolerance)]
        tolerance: f32,
        /// Stroke colour, CSS hex (#rrggbb, #rgb or #rrggbbaa).
        #[arg(long, default_value = "#000000", value_parser = render::parse_color)]
        color: [f32; 4],
        /// Background colour, CSS hex.
        #[arg(long, default_value = "#ffffff", value_parser = render::parse_color)]
        background: [f32; 4],
        /// No summary on stderr: only errors.
        #[arg(short, long)]
        quiet: bool,
        #[command(flatten)]
        curve: CurveArgs,
    },
    /// Sweep 3D curves into tubes and write the mesh: glTF 2.0 binary (.glb), PLY or OBJ.
    ///
    /// Runs on the CPU. Each curve is sampled as tessellate samples it (--samples, or in
    /// tolerance mode), with rotation-minimizing frames along it and a ring of vertices at
    /// distance --radius around each sample; closed curves are seamless, open ones capped with
    /// --caps. 2D curves lie in the plane z = 0 as round tubes, or with --width W as flat strokes
    /// (the stroke mesh `render` draws: --join, --cap, --miter-limit, within --tolerance) with
    /// +z normals. The format follows OUTPUT's extension unless --to names one; the file is
    /// written whole or not at all.
    Mesh {
        /// Input file; `-` or nothing reads stdin.
        input: Option<PathBuf>,
        /// The mesh file to write: .glb, .ply or .obj.
        #[arg(short, long, value_parser = output_file::parse_output_path)]
        output: PathBuf,
        /// Input format (instead of the input's extension): csv, json or npz.
        #[arg(long, value_enum, value_parser = parse_input_format)]
        from: Option<Format>,
        /// Output format (instead of the output's extension).
        #[arg(long, value_enum)]
        to: Option<mesh::MeshFormat>,
        /// The tube's radius, in the curves' units.
        #[arg(long, default_value_t = 1.0, value_parser = parse_radius)]
        radius: f32,
        /// Instead of a tube: 2D curves as flat strokes this wide (in the curves' units) in the
        /// plane z = 0, normals +z. TEXCOORD_0 (u, v): u = distance across / W + 1/2 (0 on the
        /// right edge, 1 on the left, seen along the curve), v = segment + u along the curve.
        #[arg(long, value_parser = parse_width,
              conflicts_with_all = ["radius", "radial", "caps", "along", "samples"])]
        width: Option<f32>,
        #[command(flatten)]
        style: strokes::StrokeStyle,
        /// Vertices around each ring, 3..=1024.
        #[arg(long, default_value_t = 8, value_parser = clap::value_parser!(u32).range(3..=1024))]
        radial: u32,
        /// Instead of --radial and --samples: the farthest a ring's chords and the centre line
        /// may stray, in the curves' units (chooses the vertices per ring, N, and the samples).
        /// With --width: the farthest the stroke's outline may stray (default W / 100).
        #[arg(long, conflicts_with_all = ["radial", "samples"], value_parser = parse_tolerance)]
        tolerance: Option<f32>,
        /// Both ends of open curves: none, flat or round (closed curves have none).
        #[arg(long, default_value = "none")]
        caps: cardinal_tess::tube::TubeCap,
        /// The texture coordinate along the tube: arc length, or segment index plus u.
        #[arg(long, value_enum, default_value_t = AlongArg::Length)]
        along: AlongArg,
        /// Samples per segment, 1..=65536.
        #[arg(long, default_value_t = 16, value_parser = clap::value_parser!(u32).range(1..=65536))]
        samples: u32,
        #[command(flatten)]
        curve: CurveArgs,
        /// No summary on stderr: only errors.
        #[arg(short, long)]
        quiet: bool,
        /// Refuse .glb outputs past this many bytes (tests of the 2 GiB limit).
        #[arg(long, hide = true, default_value_t = (1u64 << 31) - 1)]
        max_glb_bytes: u64,
        /// Centre-line bytes per streamed input chunk (tests of curves cut into pieces).
        #[arg(long, hide = true, default_value_t = 4 << 20, value_parser = clap::value_parser!(u64).range(1..))]
        chunk_bytes: u64,
        /// Vertices at which a part (a glTF primitive) is written (tests of many parts).
        #[arg(long, hide = true, default_value_t = 1 << 20, value_parser = clap::value_parser!(u64).range(1..))]
        part_vertices: u64,
    },
    /// List the GPU adapters, the one chosen and its limits.
    Info,
    /// Benchmark the GPU against the CPU and the memory-fill limit on this machine.
    Bench {
        /// Also write every figure as JSON.
        #[arg(long, value_parser = output_file::parse_output_path)]
        json: Option<PathBuf>,
        /// Also draw throughput against size as SVG.
        #[arg(long, value_parser = output_file::parse_output_path)]
        svg: Option<PathBuf>,
        /// Largest case, in output points (the full matrix goes to 16 million).
        #[arg(long, default_value_t = 16_000_000)]
        max_points: usize,
    },
}

/// A number in [0, 1]; `TENSION` picks the message's name.
fn parse_unit<const TENSION: bool>(text: &str) -> Result<f32, String> {
    let v = crate::numbers::parse_f32(text)?;
    let options =
        if TENSION { TessellateOptions::DEFAULT.with_tension(v) } else { TessellateOptions::DEFAULT.with_alpha(v) };
    options.validate().map_err(|e| e.to_string())?;
    Ok(v)
}

/// A tolerance: a finite number above 0.
fn parse_tolerance(text: &str) -> Result<f32, String> {
    let v = crate::numbers::parse_f32(text)?;
    TessellateOptions::DEFAULT.with_tolerance(v).validate().map_err(|e| e.to_string())?;
    Ok(v)
}

/// A flat stroke's width: a finite number above 0.
fn parse_width(text: &str) -> Result<f32, String> {
    let v = crate::numbers::parse_f32(text)?;
    cardinal_tess::stroke::StrokeOptions::DEFAULT.with_width(v).validate().map_err(|e| e.to_string())?;
    Ok(v)
}

/// A tube radius: a finite number above 0.
fn parse_radius(text: &str) -> Result<f32, String> {
    let v = crate::numbers::parse_f32(text)?;
    cardinal_tess::tube::TubeOptions::DEFAULT.with_radius(v).validate().map_err(|e| e.to_string())?;
    Ok(v)
}

/// The texture coordinate along a tube.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum AlongArg {
    /// Arc length from the curve's first point.
    Length,
    /// Segment index plus u.
    Segment,
}

/// A spacing: a finite number above 0.
fn parse_spacing(text: &str) -> Result<f32, String> {
    let v = crate::numbers::parse_f32(text)?;
    TessellateOptions::DEFAULT.with_spacing(v).validate().map_err(|e| e.to_string())?;
    Ok(v)
}

/// An input format: any but SVG, which is written only.
fn parse_input_format(text: &str) -> Result<Format, String> {
    match <Format as clap::ValueEnum>::from_str(text, true)? {
        Format::Svg => Err("SVG is an output format only: read csv, json or npz".to_string()),
        format => Ok(format),
    }
}

/// A format bezier writes: CSV or SVG.
fn parse_bezier_format(text: &str) -> Result<Format, String> {
    match <Format as clap::ValueEnum>::from_str(text, true)? {
        format @ (Format::Csv | Format::Svg) => Ok(format),
        _ => Err("bezier writes csv or svg".to_string()),
    }
}

/// Bezier's output format: --to, else OUTPUT's extension, else CSV; a usage error (exit 2) when
/// the extension names a format bezier does not write, or --backend asks for the GPU.
fn bezier_output(output: &Option<PathBuf>, to: Option<Format>, backend: Backend) -> Format {
    let usage = |message: &str| Cli::command().error(clap::error::ErrorKind::InvalidValue, message).exit();
    if backend == Backend::Gpu {
        usage("bezier runs on the CPU only (the Bézier form has no GPU path): use --backend auto or cpu");
    }
    match Format::choose(to, output.as_deref().filter(|p| p.as_os_str() != "-")) {
        format @ (Format::Csv | Format::Svg) => format,
        other => usage(&format!(
            "bezier writes CSV or SVG, not {} (name one with --to)",
            format!("{other:?}").to_uppercase()
        )),
    }
}

/// Each output flag of `command` with the extensions it writes and whether `--to` names the
/// format (checked before anything runs: [`output_format::Outputs::check`]).
fn outputs_of(command: &Command) -> output_format::Outputs<'_> {
    use output_format::Outputs;
    fn one<'a>(
        command: &'static str,
        path: Option<&'a Path>,
        extensions: &'static [&'static str],
        to: bool,
    ) -> Outputs<'a> {
        Outputs { command, flags: vec![(path, extensions, to)] }
    }
    match command {
        Command::Demo { output } => one("demo", Some(output), &["svg"], false),
        Command::Tessellate { output, to, .. } => {
            let extensions = &["csv", "json", "npz", "svg", "geojson", "geojsons", "geojsonl"];
            one("tessellate", output.as_deref(), extensions, to.is_some())
        }
        Command::Bezier { output, to, .. } => one("bezier", output.as_deref(), &["csv", "svg"], to.is_some()),
        Command::Render { output, .. } => one("render", Some(output), &["png"], false),
        Command::Mesh { output, to, .. } => one("mesh", Some(output), &["glb", "ply", "obj"], to.is_some()),
        Command::Info => Outputs { command: "info", flags: Vec::new() },
        Command::Bench { json, svg, .. } => Outputs {
            command: "bench",
            flags: vec![(json.as_deref(), &["json"], false), (svg.as_deref(), &["svg"], false)],
        },
    }
}

/// Stops with `message` as a usage error (exit 2) of `subcommand`, with its usage line.
fn usage_error(subcommand: &str, message: impl std::fmt::Display) -> ! {
    let mut cli = Cli::command();
    cli.build();
    match cli.find_subcommand_mut(subcommand) {
        Some(command) => command.error(clap::error::ErrorKind::InvalidValue, message).exit(),
        None => cli.error(clap::error::ErrorKind::InvalidValue, message).exit(),
    }
}

/// Stops with a usage error (exit 2) when an input's extension names SVG and --from names nothing.
fn check_input_format(input: &Option<PathBuf>, from: Option<Format>) {
    if from.is_none() && Format::choose(None, input.as_deref()) == Format::Svg {
        let message = "SVG is an output format only: read CSV, JSON or NPZ (or name one with --from)";
        Cli::command().error(clap::error::ErrorKind::InvalidValue, message).exit();
    }
}

/// `mesh`'s stroke style (--join, --cap, --miter-limit) shapes flat strokes only: given without
/// --width it would be ignored (and --cap is easily taken for the tube's --caps), so it is an
/// error (exit 2).
fn refuse_stroke_style_without_width(matches: &clap::ArgMatches) {
    let Some(mesh) = matches.subcommand_matches("mesh") else { return };
    for (id, flag) in [("join", "--join"), ("cap", "--cap"), ("miter_limit", "--miter-limit")] {
        if mesh.value_source(id) == Some(clap::parser::ValueSource::CommandLine) {
            let message = format!("{flag} shapes flat strokes and needs --width (a tube's ends are --caps)");
            Cli::command().error(clap::error::ErrorKind::ArgumentConflict, message).exit();
        }
    }
}

fn main() -> ExitCode {
    // Mesa's device-select layer prints noise about XDG_RUNTIME_DIR and picks nothing we use.
    if std::env::var_os("NODEVICE_SELECT").is_none() {
        // SAFETY: the process is single-threaded here; nothing reads the environment concurrently.
        unsafe { std::env::set_var("NODEVICE_SELECT", "1") };
    }
    let matches = Cli::command().get_matches();
    let cli = Cli::from_arg_matches(&matches).unwrap_or_else(|e| e.exit());
    output_file::remove_unfinished_files_on_interrupt();
    let command = cli.command.unwrap_or(Command::Demo { output: PathBuf::from("demo.svg") });
    let outputs = outputs_of(&command);
    if let Err(message) = outputs.check() {
        usage_error(outputs.command, message);
    }
    let result = match command {
        Command::Demo { output } => demo::run(&output),
        Command::Tessellate {
            input,
            output,
            from,
            to,
            quiet,
            chunk_bytes,
            curve,
            samples,
            tolerance,
            spacing,
            tangents,
            precision,
            keep_degenerate,
            backend,
        } => {
            check_input_format(&input, from);
            let mut options = curve.options().with_samples(samples).with_tangents(tangents);
            options.tolerance = tolerance;
            options.spacing = spacing;
            let ends = curve.ends;
            let args = tessellate::Args { input, output, from, to, options, ends, backend, quiet, chunk_bytes };
            let geo = tessellate::geojson_formats(&args);
            if let Err(message) = tessellate::check_geojson_flags(geo, tangents, precision, keep_degenerate) {
                usage_error("tessellate", message);
            }
            match geo {
                Some((from, to)) => geojson::run(&args, from, to, precision, keep_degenerate),
                None => tessellate::run(args),
            }
        }
        Command::Bezier { input, from, output, to, quiet, curve, backend } => {
            check_input_format(&input, from);
            let to = bezier_output(&output, to, backend);
            let (ends, options) = (curve.ends, curve.options());
            bezier::run(bezier::Args { input, from, output, to, ends, options, quiet })
        }
        Command::Render {
            input,
            output,
            from,
            width,
            size,
            view,
            style,
            tolerance,
            color,
            background,
            quiet,
            curve,
        } => {
            check_input_format(&input, from);
            // A tolerance too fine for the width is a bad flag: exit 2, as mesh's.
            if let Err(e) = style.options(width, tolerance).validate() {
                usage_error("render", e);
            }
            let (options, ends) = (curve.options(), curve.ends);
            render::run(render::Args {
                input,
                output,
                from,
                options,
                ends,
                width,
                size,
                view,
                style,
                tolerance,
                color,
                background,
                quiet,
            })
        }
        Command::Mesh {
            input,
            output,
            from,
            to,
            radius,
            width,
            style,
            radial,
            tolerance,
            caps,
            along,
            samples,
            curve,
            quiet,
            max_glb_bytes,
            chunk_bytes,
            part_vertices,
        } => {
            use cardinal_tess::tube::{Along, TubeOptions};
            check_input_format(&input, from);
            let Some(to) = mesh::MeshFormat::choose(to, &output) else {
                usage_error("mesh", "mesh writes .glb, .ply or .obj: name the output so, or pass --to");
            };
            if width.is_none() {
                refuse_stroke_style_without_width(&matches);
            }
            let along = match along {
                AlongArg::Length => Along::ArcLength,
                AlongArg::Segment => Along::SegmentU,
            };
            let shape = match width {
                Some(w) => mesh::Shape::Stroke(style.options(w, tolerance.unwrap_or(w / 100.0))),
                None => {
                    let mut tube = TubeOptions::DEFAULT
                        .with_radius(radius)
                        .with_radial_segments(radial)
                        .with_caps(caps)
                        .with_along(along);
                    if let Some(t) = tolerance {
                        tube = tube.with_tolerance(t);
                    }
                    mesh::Shape::Tube(tube)
                }
            };
            // A tolerance too fine for the radius is a bad flag: exit 2 like the others.
            if let Err(e) = shape.validate() {
                usage_error("mesh", e);
            }
            let (options, ends) = (curve.options().with_samples(samples), curve.ends);
            mesh::run(mesh::Args {
                input,
                output,
                from,
                to,
                options,
                ends,
                shape,
                quiet,
                max_glb_bytes,
                chunk_bytes,
                part_vertices: part_vertices as usize,
            })
        }
        Command::Info => info::run(),
        Command::Bench { json, svg, max_points } => bench::run(bench::Args { json, svg, max_points }),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            // One line: wgpu's validation errors, for one, span several.
            let message = message.split_whitespace().collect::<Vec<_>>().join(" ");
            eprintln!("cardinal-tess: {message}");
            ExitCode::from(1)
        }
    }
}
