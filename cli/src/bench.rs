//! `cardinal-tess bench`: GPU against CPU on this machine, against the limit of filling the same
//! bytes in host memory; then tolerance mode against uniform mode at the same bound (the
//! `adaptive` module); then stroke mesh vertices/s on the GPU and the CPU (the `stroke` module)
//! and tube mesh vertices/s (the `tube` module).
//! Seconds per run are medians of several runs after a warm-up.

use crate::stdout::say;
use std::io::Write;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use cardinal_tess::gpu::{
    AUTO_MIN_CONTROL_POINTS, AutoChoice, GpuContext, GpuPoints, GpuTessellator, JobSize, Tessellator,
};
use cardinal_tess::{CurveBatch, Dims, Ends, TessellateOptions, cpu};

use crate::output_file;
use store_limit::StoreLimit;

mod adaptive;
mod mesh_row;
mod store_limit;
mod stroke;
mod tube;

/// Output points the matrix aims at (each case rounds to whole curves of 129 points).
const SIZES: [usize; 6] = [1_000, 10_000, 100_000, 1_000_000, 4_000_000, 16_000_000];
/// Runs per measurement after one warm-up: at least 5, more for quick cases (about 0.3 s each).
const MIN_RUNS: usize = 5;
const MAX_RUNS: usize = 41;
const SAMPLES: u32 = 16;
/// Control points per curve: 8 segments, 8 * 16 + 1 = 129 output points.
const CURVE_POINTS: usize = 9;

pub struct Args {
    pub json: Option<PathBuf>,
    pub svg: Option<PathBuf>,
    /// Largest case, in output points.
    pub max_points: usize,
}

/// One row of the matrix; GPU figures are `None` without an adapter.
struct Case {
    dims: usize,
    points: usize,
    bytes: usize,
    gpu_kernel_s: Option<f64>,
    /// The store-limit kernel: the same bytes in the same layout, no arithmetic (its best shape).
    gpu_store_limit_s: Option<f64>,
    gpu_end_to_end_s: Option<f64>,
    cpu_1t_s: f64,
    cpu_all_s: f64,
    fill_1t_s: f64,
    fill_all_s: f64,
    /// Where `--backend auto` runs this job: "GPU" or "CPU".
    auto: &'static str,
}

/// Median seconds of several calls after one warm-up (the machine is shared and noisy).
fn median(mut f: impl FnMut() -> Result<Duration, String>) -> Result<f64, String> {
    let warm_up = f()?.as_secs_f64();
    let runs = ((0.3 / warm_up.max(1e-9)) as usize).clamp(MIN_RUNS, MAX_RUNS) | 1;
    let mut times = (0..runs).map(|_| f().map(|d| d.as_secs_f64())).collect::<Result<Vec<f64>, String>>()?;
    times.sort_by(f64::total_cmp);
    Ok(times[runs / 2])
}

fn timed<T>(f: impl FnOnce() -> T) -> Duration {
    let start = Instant::now();
    std::hint::black_box(f());
    start.elapsed()
}

/// Output points of one curve of [`batch`].
const POINTS_PER_CURVE: usize = CURVE_POINTS * SAMPLES as usize - SAMPLES as usize + 1;

/// The headless path's end to end is timed as the CLI streams a job: in chunks of at most this
/// many output points (the CLI's are 16 MiB), the next started before the last is read back,
/// so that no case holds more than a few chunks (the whole 16 M-point case read back at once
/// took 2.3 GB).
const END_TO_END_CHUNK_POINTS: usize = 1 << 20;

/// The largest `--max-points` whose run stays under 512 MiB on a software adapter (.ci/memory);
/// past it the mesh sections' largest meshes take more, and the run says so first.
const BOUNDED_MAX_POINTS: usize = 2_000_000;

/// The kernels of a case past this many output points are timed on a part of its curves run
/// over again (the 16 M-point case: a quarter, four times).
const KERNEL_CHUNK_POINTS: usize = 1 << 22;

/// Curves `curves` of a batch of open wavy curves of `CURVE_POINTS` points.
fn batch_of_curves(dims: Dims, curves: std::ops::Range<usize>) -> CurveBatch {
    let d = dims.count();
    let mut batch = CurveBatch::new(dims);
    let mut coords = vec![0.0f32; CURVE_POINTS * d];
    for c in curves {
        for (i, v) in coords.iter_mut().enumerate() {
            *v = ((c * 31 + i * 17) % 97) as f32 * 0.25 + (i / d) as f32;
        }
        batch.push_curve_flat(&coords, Ends::Reflect).expect("valid curve");
    }
    batch
}

/// Writing `out` (host memory already touched), on one thread or all cores: the limit.
fn fill(out: &mut [f32], all_cores: bool) -> Duration {
    timed(|| {
        if all_cores {
            use rayon::prelude::*;
            out.par_chunks_mut(1 << 16).for_each(|c| c.fill(1.0));
        } else {
            out.fill(1.0);
        }
    })
}

/// GPU time of one tessellation already prepared: pass timestamps where the adapter has them,
/// else submit to done.
struct KernelTimer {
    queries: Option<(wgpu::QuerySet, wgpu::Buffer, wgpu::Buffer)>,
}

impl KernelTimer {
    fn new(device: &wgpu::Device) -> Self {
        let queries = device.features().contains(wgpu::Features::TIMESTAMP_QUERY).then(|| {
            let set = device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("cardinal-tess bench timestamps"),
                ty: wgpu::QueryType::Timestamp,
                count: 2,
            });
            let buffer = |usage| {
                device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("cardinal-tess bench timestamps"),
                    size: 16,
                    usage,
                    mapped_at_creation: false,
                })
            };
            use wgpu::BufferUsages as U;
            (set, buffer(U::QUERY_RESOLVE | U::COPY_SRC), buffer(U::MAP_READ | U::COPY_DST))
        });
        KernelTimer { queries }
    }

    /// GPU time of the compute pass that `record` fills.
    fn measure(
        &self,
        context: &GpuContext,
        record: impl FnOnce(&mut wgpu::ComputePass<'_>) -> Result<(), String>,
    ) -> Result<Duration, String> {
        let (device, queue) = (context.device(), context.queue());
        let mut encoder = device.create_command_encoder(&Default::default());
        let timestamp_writes = self.queries.as_ref().map(|(set, _, _)| wgpu::ComputePassTimestampWrites {
            query_set: set,
            beginning_of_pass_write_index: Some(0),
            end_of_pass_write_index: Some(1),
        });
        {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("cardinal-tess bench kernel"),
                timestamp_writes,
            });
            record(&mut pass)?;
        }
        if let Some((set, resolve, read)) = &self.queries {
            encoder.resolve_query_set(set, 0..2, resolve, 0);
            encoder.copy_buffer_to_buffer(resolve, 0, read, 0, 16);
        }
        let start = Instant::now();
        queue.submit([encoder.finish()]);
        device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| e.to_string())?;
        let wall = start.elapsed();
        let Some((_, _, read)) = &self.queries else { return Ok(wall) };
        let bytes = cardinal_tess::internals::read_mapped(device, read).map_err(|e| e.to_string())?;
        let ticks: [u64; 2] = bytemuck::pod_read_unaligned(&bytes[..16]);
        let nanos = ticks[1].saturating_sub(ticks[0]) as f64 * f64::from(queue.get_timestamp_period());
        Ok(Duration::from_secs_f64(nanos * 1e-9))
    }
}

/// Shapes of the store-limit kernel tried in every case (invocations per workgroup, vectors per
/// invocation as a multiple of the tessellate kernel's block of 16 points); the fastest is reported.
const STORE_LIMIT_SHAPES: [(u32, u32); 4] = [(64, 1), (256, 1), (64, 4), (256, 4)];

/// The GPU side of the benchmark: the headless path, the engine, and the store-limit kernels.
struct Gpu {
    context: GpuContext,
    headless: GpuTessellator,
    tessellator: Tessellator,
    /// Per dimension (2D, 3D), the store-limit pipelines of [`STORE_LIMIT_SHAPES`].
    store_limits: Vec<[StoreLimit; 4]>,
}

impl Gpu {
    fn new() -> Result<Self, String> {
        let err = |e: cardinal_tess::Error| e.to_string();
        let context = GpuContext::new().map_err(err)?;
        let headless = GpuTessellator::new(&context).map_err(err)?;
        let tessellator = Tessellator::new(context.device()).map_err(err)?;
        let mut store_limits = Vec::new();
        for dims in [2u32, 3] {
            // A block is 16 points: 4 * dims vectors.
            let shape =
                |(workgroup, blocks): (u32, u32)| StoreLimit::new(context.device(), workgroup, blocks * 4 * dims);
            store_limits.push([
                shape(STORE_LIMIT_SHAPES[0])?,
                shape(STORE_LIMIT_SHAPES[1])?,
                shape(STORE_LIMIT_SHAPES[2])?,
                shape(STORE_LIMIT_SHAPES[3])?,
            ]);
        }
        Ok(Gpu { context, headless, tessellator, store_limits })
    }
}

/// Runs one case; `auto_gpu` says whether `auto` has a hardware GPU to choose.
fn run_case(dims: Dims, target: usize, gpu: Option<&mut Gpu>, auto_gpu: bool) -> Result<Case, String> {
    let curves = target.div_ceil(POINTS_PER_CURVE).max(1);
    // The kernels run on a chunk of the curves, `repeats` times over (the same work, a
    // fraction of the memory: a 16 M-point output held twice took the bench past 512 MiB).
    let repeats = (1..=curves).find(|&r| curves % r == 0 && curves / r * POINTS_PER_CURVE <= KERNEL_CHUNK_POINTS);
    let repeats = repeats.unwrap_or(curves);
    let batch = batch_of_curves(dims, 0..curves / repeats);
    let small = JobSize::ControlPoints((batch.point_count() * repeats) as u64).is_small();
    let auto = if auto_gpu && !small { "GPU" } else { "CPU" };
    let options = TessellateOptions::DEFAULT.with_samples(SAMPLES);
    let err = |e: cardinal_tess::Error| e.to_string();
    // The CPU path's kernel, like the GPU's: layout and windows prepared once, output reused.
    let cpu_prepared = cpu::Prepared::new(&batch, &options).map_err(err)?;
    let points = cpu_prepared.point_count() * repeats;
    let floats = points * dims.count();
    let mut out = vec![1.0f32; floats / repeats];
    cpu_prepared.evaluate_into(&mut out, None, false).map_err(err)?;
    let mut cpu_kernel =
        |parallel| Ok(timed(|| (0..repeats).try_for_each(|_| cpu_prepared.evaluate_into(&mut out, None, parallel))));
    let (cpu_1t_s, cpu_all_s) = (median(|| cpu_kernel(false))?, median(|| cpu_kernel(true))?);
    let mut fills = |all_cores| Ok((0..repeats).map(|_| fill(&mut out, all_cores)).sum());
    let (fill_1t_s, fill_all_s) = (median(|| fills(false))?, median(|| fills(true))?);
    // Freed before the GPU's turn: one output in memory at a time.
    drop((out, cpu_prepared));
    let (mut gpu_kernel_s, mut gpu_store_limit_s, mut gpu_end_to_end_s) = (None, None, None);
    if let Some(Gpu { context, headless, tessellator, store_limits }) = gpu {
        let (device, queue) = (context.device(), context.queue());
        let capacity = (points / repeats) as u32;
        let output = GpuPoints::new(device, dims, capacity).map_err(err)?;
        let prepared = tessellator.prepare_points(device, queue, &batch, &options, &output).map_err(err)?;
        let timer = KernelTimer::new(device);
        let kernel = |pass: &mut wgpu::ComputePass<'_>| {
            (0..repeats).try_for_each(|_| prepared.record_in_pass(pass)).map_err(err)
        };
        gpu_kernel_s = Some(median(|| timer.measure(context, kernel))?);
        // Into the same buffer the kernel writes, so both see the same memory.
        let mut fastest = f64::INFINITY;
        for limit in &store_limits[dims.count() - 2] {
            let run = limit.bind(device, queue, output.buffer(), output.size());
            let record = |pass: &mut wgpu::ComputePass<'_>| {
                (0..repeats).for_each(|_| limit.record(pass, &run));
                Ok(())
            };
            fastest = fastest.min(median(|| timer.measure(context, record))?);
        }
        gpu_store_limit_s = Some(fastest);
        drop((output, prepared));
        let chunks = chunks_of(dims, curves);
        gpu_end_to_end_s = Some(median(|| {
            let start = Instant::now();
            let mut on_gpu = None;
            for chunk in &chunks {
                let started = headless.start(chunk, &options).map_err(err)?;
                if let Some(previous) = on_gpu.replace(started) {
                    headless.finish(previous).map_err(err)?;
                }
            }
            if let Some(last) = on_gpu {
                headless.finish(last).map_err(err)?;
            }
            Ok(start.elapsed())
        })?);
    }
    Ok(Case {
        dims: dims.count(),
        points,
        bytes: floats * 4,
        gpu_kernel_s,
        gpu_store_limit_s,
        gpu_end_to_end_s,
        cpu_1t_s,
        cpu_all_s,
        fill_1t_s,
        fill_all_s,
        auto,
    })
}

/// The `curves` curves of [`batch_of_curves`] in chunks of whole curves of at most
/// [`END_TO_END_CHUNK_POINTS`] output points.
fn chunks_of(dims: Dims, curves: usize) -> Vec<CurveBatch> {
    let per_chunk = (END_TO_END_CHUNK_POINTS / POINTS_PER_CURVE).max(1);
    (0..curves).step_by(per_chunk).map(|first| batch_of_curves(dims, first..(first + per_chunk).min(curves))).collect()
}

/// "M points/s (GB/s)" for `points` in `seconds`.
fn rate(points: usize, bytes: usize, seconds: Option<f64>) -> String {
    match seconds {
        Some(s) => format!("{:>7.1} ({:>5.2})", points as f64 / s / 1e6, bytes as f64 / s / 1e9),
        None => format!("{:>15}", "-"),
    }
}

pub fn run(args: Args) -> Result<(), String> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut gpu = match Gpu::new() {
        Ok(gpu) => Some(gpu),
        Err(e) => {
            eprintln!("cardinal-tess: {e}; benchmarking the CPU only");
            None
        }
    };
    let adapter = gpu.as_ref().map_or("none".to_string(), |g| {
        let info = g.context.adapter_info();
        format!("{} ({:?}, {:?})", info.name, info.backend, info.device_type)
    });
    let kernel_timing = match &gpu {
        Some(g) if g.context.device().features().contains(wgpu::Features::TIMESTAMP_QUERY) => "pass timestamps",
        Some(_) => "submit to done",
        None => "-",
    };
    say!("adapter: {adapter}; cores: {cores}; S = {SAMPLES}, curves of {CURVE_POINTS} points")?;
    let (auto_gpu, auto_why) = match AutoChoice::for_job(JobSize::Unknown) {
        AutoChoice::Gpu(a) => {
            (true, format!("the GPU {} from {AUTO_MIN_CONTROL_POINTS} control points", a.get_info().name))
        }
        AutoChoice::Cpu(why) => (false, why),
    };
    say!("--backend auto: {auto_why} (column auto: where it runs each case)")?;
    if args.max_points > BOUNDED_MAX_POINTS {
        say!(
            "memory: --max-points {} times stroke and tube meshes of millions of vertices, each held on the CPU and \
             then on the GPU (a software adapter's GPU memory is this process's): about 690 MiB at the default on \
             lavapipe; --max-points {BOUNDED_MAX_POINTS} stays under 512 MiB",
            args.max_points
        )?;
    }
    say!(
        "medians of {MIN_RUNS} to {MAX_RUNS} runs after a warm-up; M points/s (GB/s written); GPU kernel by {kernel_timing}"
    )?;
    say!(
        "kernels (GPU, CPU) write a reused output from prepared inputs; GPU store limit writes the same bytes in the \
         same 16-byte vectors with no arithmetic (fastest shape); GPU end to end uploads, dispatches and reads back, \
         in chunks of {} points as the CLI streams",
        END_TO_END_CHUNK_POINTS
    )?;
    say!(
        "{:>4} {:>10} {:>15} {:>15} {:>15} {:>15} {:>15} {:>15} {:>15} {:>5}",
        "dims",
        "points",
        "GPU kernel",
        "GPU store limit",
        "GPU end to end",
        "CPU 1 thread",
        "CPU all cores",
        "fill 1 thread",
        "fill all cores",
        "auto"
    )?;
    let mut cases = Vec::new();
    for dims in [Dims::D2, Dims::D3] {
        for &target in SIZES.iter().filter(|&&s| s <= args.max_points) {
            let c = run_case(dims, target, gpu.as_mut(), auto_gpu)?;
            say!(
                "{:>4} {:>10} {} {} {} {} {} {} {} {:>5}",
                format!("{}D", c.dims),
                c.points,
                rate(c.points, c.bytes, c.gpu_kernel_s),
                rate(c.points, c.bytes, c.gpu_store_limit_s),
                rate(c.points, c.bytes, c.gpu_end_to_end_s),
                rate(c.points, c.bytes, Some(c.cpu_1t_s)),
                rate(c.points, c.bytes, Some(c.cpu_all_s)),
                rate(c.points, c.bytes, Some(c.fill_1t_s)),
                rate(c.points, c.bytes, Some(c.fill_all_s)),
                c.auto,
            )?;
            cases.push(c);
        }
    }
    for dims in [2, 3] {
        let overtakes = cases
            .iter()
            .filter(|c| c.dims == dims)
            .find(|c| c.gpu_end_to_end_s.is_some_and(|g| g < c.cpu_1t_s.min(c.cpu_all_s)));
        match (overtakes, &gpu) {
            (Some(c), _) => say!("{dims}D: the GPU end to end overtakes the CPU from {} points", c.points)?,
            (None, Some(_)) => say!("{dims}D: the GPU end to end never overtakes the CPU here")?,
            (None, None) => say!("{dims}D: no GPU adapter to compare")?,
        }
    }
    let adaptive = adaptive::run(args.max_points, gpu.as_mut())?;
    let strokes = stroke::run(args.max_points, gpu.as_mut())?;
    let tubes = tube::run(args.max_points, gpu.as_mut())?;
    if let Some(path) = &args.json {
        let sections = Sections { adaptive: &adaptive, strokes: &strokes, tubes: &tubes };
        output_file::write_atomically(path, |w| write_json(&adapter, cores, &cases, &sections, w))?;
        say!("wrote {}", path.display())?;
    }
    if let Some(path) = &args.svg {
        output_file::write_atomically(path, |w| write_svg(&adapter, &cases, w))?;
        say!("wrote {}", path.display())?;
    }
    Ok(())
}

/// The sections after the matrix, for the JSON.
struct Sections<'a> {
    adaptive: &'a [adaptive::Row],
    strokes: &'a [mesh_row::MeshRow],
    tubes: &'a [mesh_row::MeshRow],
}

/// The JSON of a run: `{"adapter": .., "cores": .., "cases": [..], "adaptive": [..],
/// "adaptive_targets": {..}, "strokes": [..], "tubes": [..]}`, through serde_json.
fn write_json(
    adapter: &str,
    cores: usize,
    cases: &[Case],
    sections: &Sections<'_>,
    out: &mut dyn Write,
) -> std::io::Result<()> {
    let Sections { adaptive, strokes, tubes } = sections;
    use serde::ser::{SerializeStruct, Serializer};
    let mut serializer = serde_json::Serializer::with_formatter(&mut *out, OneCasePerLine);
    let mut report = serializer.serialize_struct("Report", 7)?;
    report.serialize_field("adapter", adapter)?;
    report.serialize_field("cores", &cores)?;
    report.serialize_field("cases", cases)?;
    report.serialize_field("adaptive", adaptive)?;
    report.serialize_field("adaptive_targets", &adaptive::Targets::of(adaptive))?;
    report.serialize_field("strokes", strokes)?;
    report.serialize_field("tubes", tubes)?;
    report.end()?;
    writeln!(out)
}

/// A case's keys in order; a figure that was not measured (no GPU) is null.
impl serde::Serialize for Case {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut case = serializer.serialize_struct("Case", 11)?;
        case.serialize_field("dims", &self.dims)?;
        case.serialize_field("points", &self.points)?;
        case.serialize_field("bytes", &self.bytes)?;
        case.serialize_field("gpu_kernel_s", &self.gpu_kernel_s)?;
        case.serialize_field("gpu_store_limit_s", &self.gpu_store_limit_s)?;
        case.serialize_field("gpu_end_to_end_s", &self.gpu_end_to_end_s)?;
        case.serialize_field("cpu_1t_s", &self.cpu_1t_s)?;
        case.serialize_field("cpu_all_s", &self.cpu_all_s)?;
        case.serialize_field("fill_1t_s", &self.fill_1t_s)?;
        case.serialize_field("fill_all_s", &self.fill_all_s)?;
        case.serialize_field("auto", &self.auto)?;
        case.end()
    }
}

/// serde_json's layout for the bench file: `"key": value, ..` on one line, the cases array one
/// case per line, so that runs diff line by line.
struct OneCasePerLine;

impl serde_json::ser::Formatter for OneCasePerLine {
    fn begin_array_value<W: ?Sized + Write>(&mut self, w: &mut W, first: bool) -> std::io::Result<()> {
        w.write_all(if first { b"\n  " } else { b",\n  " })
    }
    fn end_array<W: ?Sized + Write>(&mut self, w: &mut W) -> std::io::Result<()> {
        w.write_all(b"\n]")
    }
    fn begin_object_key<W: ?Sized + Write>(&mut self, w: &mut W, first: bool) -> std::io::Result<()> {
        w.write_all(if first { b"" } else { b", " })
    }
    fn begin_object_value<W: ?Sized + Write>(&mut self, w: &mut W) -> std::io::Result<()> {
        w.write_all(b": ")
    }
}

/// Throughput (points/s) against size, log-log, one panel per dimension, one line per path;
/// the all-core fill limit dashed.
fn write_svg(adapter: &str, cases: &[Case], out: &mut dyn Write) -> std::io::Result<()> {
    type Path = (&'static str, &'static str, &'static str, fn(&Case) -> Option<f64>);
    let paths: [Path; 7] = [
        ("GPU kernel", "#d62728", "", |c| c.gpu_kernel_s),
        ("GPU store limit", "#9467bd", "4,2", |c| c.gpu_store_limit_s),
        ("GPU end to end", "#ff9896", "", |c| c.gpu_end_to_end_s),
        ("CPU 1 thread", "#1f77b4", "", |c| Some(c.cpu_1t_s)),
        ("CPU all cores", "#2ca02c", "", |c| Some(c.cpu_all_s)),
        ("fill 1 thread", "#7f7f7f", "2,3", |c| Some(c.fill_1t_s)),
        ("fill all cores (limit)", "#000000", "6,4", |c| Some(c.fill_all_s)),
    ];
    let rates: Vec<f64> =
        cases.iter().flat_map(|c| paths.iter().filter_map(move |p| p.3(c).map(|s| c.points as f64 / s))).collect();
    let (lo, hi) = rates.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &r| (lo.min(r), hi.max(r)));
    let (y_lo, y_hi) = (lo.max(1.0).log10().floor(), hi.max(10.0).log10().ceil());
    let (x_lo, x_hi) = (3.0f64, 7.5f64);
    let (panel_w, panel_h, left, top) = (560.0, 360.0, 70.0, 50.0);
    writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{}" height="{}" font-family="sans-serif" font-size="12">"#,
        2.0 * (panel_w + left) + 20.0,
        panel_h + top + 150.0
    )?;
    writeln!(out, r#"<rect width="100%" height="100%" fill="white"/>"#)?;
    writeln!(
        out,
        r#"<text x="10" y="20" font-size="14">cardinal-tess bench: throughput against output size on {}</text>"#,
        adapter.replace('&', "&amp;").replace('<', "&lt;")
    )?;
    for (panel, dims) in [2usize, 3].into_iter().enumerate() {
        let x0 = left + panel as f64 * (panel_w + left);
        let sx = |points: f64| x0 + (points.log10() - x_lo) / (x_hi - x_lo) * panel_w;
        let sy = |rate: f64| top + panel_h - (rate.log10() - y_lo) / (y_hi - y_lo) * panel_h;
        writeln!(out, r#"<rect x="{x0}" y="{top}" width="{panel_w}" height="{panel_h}" fill="none" stroke="gray"/>"#)?;
        writeln!(out, r#"<text x="{x0}" y="{}" font-size="14">{dims}D</text>"#, top - 8.0)?;
        for e in (x_lo as i32)..=(x_hi as i32) {
            let x = sx(10f64.powi(e));
            writeln!(out, r#"<text x="{x}" y="{}" text-anchor="middle">1e{e}</text>"#, top + panel_h + 16.0)?;
        }
        for e in (y_lo as i32)..=(y_hi as i32) {
            let y = sy(10f64.powi(e));
            writeln!(out, r#"<line x1="{x0}" y1="{y}" x2="{}" y2="{y}" stroke="gainsboro"/>"#, x0 + panel_w)?;
            writeln!(out, r#"<text x="{}" y="{}" text-anchor="end">1e{e}</text>"#, x0 - 4.0, y + 4.0)?;
        }
        writeln!(
            out,
            r#"<text x="{}" y="{}" text-anchor="middle">output points</text>"#,
            x0 + panel_w / 2.0,
            top + panel_h + 32.0
        )?;
        writeln!(
            out,
            r#"<text x="{}" y="{}" transform="rotate(-90 {} {})" text-anchor="middle">points/s</text>"#,
            x0 - 48.0,
            top + panel_h / 2.0,
            x0 - 48.0,
            top + panel_h / 2.0
        )?;
        for (name, color, dash, seconds) in paths {
            let line: Vec<String> = cases
                .iter()
                .filter(|c| c.dims == dims)
                .filter_map(|c| {
                    seconds(c).map(|s| format!("{:.1},{:.1}", sx(c.points as f64), sy(c.points as f64 / s)))
                })
                .collect();
            if !line.is_empty() {
                writeln!(
                    out,
                    r#"<polyline fill="none" stroke="{color}" stroke-width="2" stroke-dasharray="{dash}" points="{}"><title>{name}</title></polyline>"#,
                    line.join(" ")
                )?;
            }
        }
    }
    for (i, (name, color, dash, _)) in paths.iter().enumerate() {
        let (x, y) = (left + (i % 3) as f64 * 250.0, top + panel_h + 60.0 + (i / 3) as f64 * 22.0);
        writeln!(
            out,
            r#"<line x1="{x}" y1="{y}" x2="{}" y2="{y}" stroke="{color}" stroke-width="2" stroke-dasharray="{dash}"/>"#,
            x + 30.0
        )?;
        writeln!(out, r#"<text x="{}" y="{}">{name}</text>"#, x + 36.0, y + 4.0)?;
    }
    writeln!(out, "</svg>")
}
