//! The adaptive section of `cardinal-tess bench` (issue 12): at the same guaranteed tolerance T,
//! the points tolerance mode emits against the one uniform S that guarantees the same bound, and
//! the throughput of both modes on the GPU and the CPU.
//!
//! Why S = max n_i: a chord over a step h strays at most M h^2 / 8 from the curve, so segment i is
//! within T with any S >= n_i (src/cpu/tolerance.rs); one S for every segment must cover the
//! segment that needs the most, and any smaller S leaves that one over the bound.

use std::time::Instant;

use cardinal_tess::gpu::GpuPoints;
use cardinal_tess::internals::layout::Layout;
use cardinal_tess::{CurveBatch, Dims, Ends, TessellateOptions, cpu};

use super::{Gpu, KernelTimer, median, timed};
use crate::stdout::say;

/// Tolerances as fractions of each batch's bounding-box diagonal; the demo batch is timed at the
/// first even when its points exceed `--max-points` (the targets' row), the rest only within it.
pub(super) const FRACTIONS: [f64; 3] = [1e-3, 1e-4, 1e-5];
/// The targets of issue 12: adaptive emits at least this many times fewer points than uniform on
/// the demo batch, and its GPU kernel writes at least this fraction of uniform's points/s.
const POINTS_TARGET: f64 = 2.0;
const GPU_RATE_TARGET: f64 = 0.5;
/// The random-walk batch: fixed, so its counts are the same in the quick and the full run.
const WALK_CURVES: usize = 2000;
const WALK_POINTS: usize = 32;
const WALK_SEED: u64 = 0x9e37_79b9_7f4a_7c15;

/// `curves` random walks of `points` points each (the walk of `examples/make_curves.rs`: a start
/// within 50 of the origin, steps of up to 2 each way plus a drift of 1 along x), from a fixed-seed
/// xorshift, the same on every machine.
pub(super) fn random_walks(dims: Dims, curves: usize, points: usize, seed: u64) -> CurveBatch {
    // xorshift's state must not be 0 (it would stay 0).
    let mut state = seed.max(1);
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 40) as f32 / (1u64 << 24) as f32 - 0.5
    };
    let d = dims.count();
    let mut batch = CurveBatch::new(dims);
    let mut coords = vec![0.0f32; points * d];
    for _ in 0..curves {
        let mut p = [0.0f32; 4];
        p[..d].iter_mut().for_each(|v| *v = 100.0 * next());
        for point in coords.chunks_exact_mut(d) {
            point.copy_from_slice(&p[..d]);
            for (k, v) in p[..d].iter_mut().enumerate() {
                *v += 4.0 * next() + if k == 0 { 1.0 } else { 0.0 };
            }
        }
        batch.push_curve_flat(&coords, Ends::Reflect).expect("random walks are valid curves");
    }
    batch
}

/// The diagonal of the box around all of `batch`'s control points (in f64).
pub(super) fn diagonal(batch: &CurveBatch) -> f64 {
    let d = batch.dims().count();
    let (mut lo, mut hi) = ([f64::INFINITY; 4], [f64::NEG_INFINITY; 4]);
    for p in batch.coords().chunks_exact(d) {
        for (c, &v) in p.iter().enumerate() {
            lo[c] = lo[c].min(f64::from(v));
            hi[c] = hi[c].max(f64::from(v));
        }
    }
    (0..d).map(|c| (hi[c] - lo[c]).max(0.0).powi(2)).sum::<f64>().sqrt()
}

/// The point counts of one batch at one tolerance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Counts {
    pub segments: usize,
    /// Points in tolerance mode: the sum of the n_i plus one end point per open curve.
    pub adaptive_points: usize,
    /// The one S that guarantees the same bound on every segment: the largest n_i.
    pub uniform_samples: u32,
    /// Points in uniform mode with `uniform_samples`: segments * S plus the open curves' ends.
    pub uniform_points: usize,
    /// Segments clamped to 65536 samples (the bound does not hold on them in either mode).
    pub clamped: usize,
}

impl Counts {
    /// How many times fewer points adaptive emits.
    pub fn ratio(&self) -> f64 {
        self.uniform_points as f64 / self.adaptive_points as f64
    }
}

/// Both modes' counts for `batch` at `tolerance`, from the layouts the tessellation itself uses.
pub(super) fn counts(batch: &CurveBatch, tolerance: f32) -> Result<Counts, String> {
    let err = |e: cardinal_tess::Error| e.to_string();
    let adaptive = Layout::new(batch, &TessellateOptions::DEFAULT.with_tolerance(tolerance)).map_err(err)?;
    let n = adaptive.segment_samples().ok_or("tolerance mode gave no per-segment counts")?;
    let uniform_samples = n.iter().copied().max().unwrap_or(1);
    let uniform = Layout::new(batch, &TessellateOptions::DEFAULT.with_samples(uniform_samples)).map_err(err)?;
    Ok(Counts {
        segments: n.len(),
        adaptive_points: adaptive.point_count(),
        uniform_samples,
        uniform_points: uniform.point_count(),
        clamped: adaptive.clamped_segments(),
    })
}

/// One batch at one tolerance: its counts, and (when timed) both modes' medians.
pub(super) struct Row {
    batch: &'static str,
    curves: usize,
    diagonal: f64,
    fraction: f64,
    tolerance: f32,
    counts: Counts,
    /// [adaptive, uniform]; None where the row was not timed (over `--max-points`).
    times: Option<[Times; 2]>,
}

/// Median seconds of one mode; GPU figures are None without an adapter.
#[derive(Clone, Copy)]
struct Times {
    gpu_kernel_s: Option<f64>,
    gpu_end_to_end_s: Option<f64>,
    cpu_1t_s: f64,
    cpu_all_s: f64,
}

/// The medians of one batch in one mode: the CPU and GPU kernels into a reused output from
/// prepared inputs (as the main matrix; on the GPU, tolerance mode's count, scan, evaluate and
/// index passes of one record), and the GPU end to end (tolerance mode's counts read back).
fn time_mode(batch: &CurveBatch, options: &TessellateOptions, gpu: Option<&mut Gpu>) -> Result<Times, String> {
    let err = |e: cardinal_tess::Error| e.to_string();
    let prepared = cpu::Prepared::new(batch, options).map_err(err)?;
    let mut out = vec![0.0f32; prepared.point_count() * batch.dims().count()];
    prepared.evaluate_into(&mut out, None, false).map_err(err)?;
    let mut kernel = |parallel| Ok(timed(|| prepared.evaluate_into(&mut out, None, parallel)));
    let (cpu_1t_s, cpu_all_s) = (median(|| kernel(false))?, median(|| kernel(true))?);
    let (mut gpu_kernel_s, mut gpu_end_to_end_s) = (None, None);
    if let Some(Gpu { context, headless, tessellator, .. }) = gpu {
        let (device, queue) = (context.device(), context.queue());
        let points = prepared.point_count();
        let output = GpuPoints::new(device, batch.dims(), points as u32).map_err(err)?;
        // Adaptive batches count, scan and index on the GPU in the same pass (no readback).
        let prepared = tessellator.prepare_points(device, queue, batch, options, &output).map_err(err)?;
        let timer = KernelTimer::new(device);
        let record = |pass: &mut wgpu::ComputePass<'_>| prepared.record_in_pass(pass).map_err(err);
        gpu_kernel_s = Some(median(|| timer.measure(context, record))?);
        gpu_end_to_end_s = Some(median(|| {
            let start = Instant::now();
            headless.tessellate(batch, options).map_err(err)?;
            Ok(start.elapsed())
        })?);
    }
    Ok(Times { gpu_kernel_s, gpu_end_to_end_s, cpu_1t_s, cpu_all_s })
}

/// "M points/s" of `points` in `seconds`, or "-".
fn rate(points: usize, seconds: Option<f64>) -> String {
    seconds.map_or("-".to_string(), |s| format!("{:.1}", points as f64 / s / 1e6))
}

/// adaptive's points/s over uniform's, where both were measured.
fn rate_ratio(row: &Row, seconds: impl Fn(&Times) -> Option<f64>) -> Option<f64> {
    let [a, u] = row.times.as_ref()?;
    Some((row.counts.adaptive_points as f64 / seconds(a)?) / (row.counts.uniform_points as f64 / seconds(u)?))
}

/// Runs the section: counts at every tolerance, times on the demo batch at the first and
/// wherever the uniform points fit `max_points`, then the targets. Returns the rows for the JSON.
pub(super) fn run(max_points: usize, mut gpu: Option<&mut Gpu>) -> Result<Vec<Row>, String> {
    let batches: [(&'static str, CurveBatch); 2] = [
        ("demo", crate::demo::sample_batch()),
        ("random walks", random_walks(Dims::D2, WALK_CURVES, WALK_POINTS, WALK_SEED)),
    ];
    say!(
        "adaptive (tolerance T) against uniform at the same bound: uniform S = the largest n_i, the one S that \
         guarantees T on every segment; T as a fraction of the batch's bounding-box diagonal"
    )?;
    say!(
        "batches: demo (the demo's sample batch, 2D) and random walks ({WALK_CURVES} 2D curves of {WALK_POINTS} \
         points, seeded); M points/s, medians as above"
    )?;
    say!(
        "{:<12} {:>7} {:>9} {:>12} {:>9} {:>9} {:>10} {:>9} {:>8} | {:<8} {:>10} {:>10} {:>10} {:>10}",
        "batch",
        "diag",
        "T / diag",
        "T",
        "segments",
        "adaptive",
        "uniform S",
        "uniform",
        "fewer",
        "mode",
        "GPU kernel",
        "GPU e2e",
        "CPU 1t",
        "CPU all"
    )?;
    let mut rows = Vec::new();
    for (name, batch) in &batches {
        let diagonal = diagonal(batch);
        for (i, &fraction) in FRACTIONS.iter().enumerate() {
            let tolerance = (fraction * diagonal) as f32;
            let counts = counts(batch, tolerance)?;
            // The targets' row always; the rest when they fit (the quick CI matrix stays quick).
            let times = if (*name == "demo" && i == 0) || counts.uniform_points <= max_points {
                let adaptive = TessellateOptions::DEFAULT.with_tolerance(tolerance);
                let uniform = TessellateOptions::DEFAULT.with_samples(counts.uniform_samples);
                Some([
                    time_mode(batch, &adaptive, gpu.as_deref_mut())?,
                    time_mode(batch, &uniform, gpu.as_deref_mut())?,
                ])
            } else {
                None
            };
            let row = Row { batch: name, curves: batch.len(), diagonal, fraction, tolerance, counts, times };
            print_row(&row)?;
            rows.push(row);
        }
    }
    // Each target at every tolerance of the demo batch it was measured at; met where met at all.
    let targets = Targets::of(&rows);
    let list = |figure: fn(&Target) -> Option<f64>, unit: &str| {
        let parts: Vec<String> =
            targets.0.iter().filter_map(|t| figure(t).map(|v| format!("{v:.2}{unit} at {:e}", t.fraction))).collect();
        parts.join(", ")
    };
    say!(
        "target: adaptive at least {POINTS_TARGET}x fewer points than uniform on the demo batch: {} of the \
         diagonal; {}",
        list(|t| Some(t.points_ratio), "x"),
        met(targets.0.iter().all(|t| t.points_ratio >= POINTS_TARGET))
    )?;
    let gpu: Vec<f64> = targets.0.iter().filter_map(|t| t.gpu_kernel_rate_ratio).collect();
    if gpu.is_empty() {
        say!("target: adaptive GPU kernel against uniform's points/s: no GPU adapter to compare")?;
    } else {
        say!(
            "target: adaptive GPU kernel at least {GPU_RATE_TARGET} of uniform's points/s on the demo batch: {} of \
             the diagonal; {}",
            list(|t| t.gpu_kernel_rate_ratio, ""),
            met(gpu.iter().all(|&r| r >= GPU_RATE_TARGET))
        )?;
    }
    Ok(rows)
}

fn met(yes: bool) -> &'static str {
    if yes { "met" } else { "not met" }
}

/// The counts on the row's first line, then a line per mode with its rates (or "not timed").
fn print_row(row: &Row) -> Result<(), String> {
    let c = &row.counts;
    let clamped = if c.clamped > 0 { format!(" ({} clamped)", c.clamped) } else { String::new() };
    let head = format!(
        "{:<12} {:>7.1} {:>9.0e} {:>12.4e} {:>9} {:>9} {:>10} {:>9} {:>7.2}x{clamped}",
        row.batch,
        row.diagonal,
        row.fraction,
        row.tolerance,
        c.segments,
        c.adaptive_points,
        c.uniform_samples,
        c.uniform_points,
        c.ratio()
    );
    let Some(times) = &row.times else {
        return say!("{head} | not timed (uniform points over --max-points)");
    };
    let pad = " ".repeat(head.chars().count());
    for (mode, (t, points)) in
        ["adaptive", "uniform"].iter().zip(times.iter().zip([c.adaptive_points, c.uniform_points]))
    {
        say!(
            "{} | {:<8} {:>10} {:>10} {:>10} {:>10}",
            if *mode == "adaptive" { &head } else { &pad },
            mode,
            rate(points, t.gpu_kernel_s),
            rate(points, t.gpu_end_to_end_s),
            rate(points, Some(t.cpu_1t_s)),
            rate(points, Some(t.cpu_all_s)),
        )?;
    }
    let ratio = |f: fn(&Times) -> Option<f64>| rate_ratio(row, f).map_or("-".to_string(), |r| format!("{r:.2}"));
    say!(
        "{pad} | {:<8} {:>10} {:>10} {:>10} {:>10}  (adaptive / uniform points/s)",
        "ratio",
        ratio(|t| t.gpu_kernel_s),
        ratio(|t| t.gpu_end_to_end_s),
        ratio(|t| Some(t.cpu_1t_s)),
        ratio(|t| Some(t.cpu_all_s)),
    )
}

/// A row in the JSON: its counts, and both modes' seconds where timed (absent, not null, where
/// not: a run with a GPU has no null).
impl serde::Serialize for Row {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let c = &self.counts;
        let mut row = serializer.serialize_struct("Row", 20)?;
        row.serialize_field("batch", self.batch)?;
        row.serialize_field("curves", &self.curves)?;
        row.serialize_field("segments", &c.segments)?;
        row.serialize_field("diagonal", &self.diagonal)?;
        row.serialize_field("tolerance_of_diagonal", &self.fraction)?;
        row.serialize_field("tolerance", &self.tolerance)?;
        row.serialize_field("adaptive_points", &c.adaptive_points)?;
        row.serialize_field("uniform_samples", &c.uniform_samples)?;
        row.serialize_field("uniform_points", &c.uniform_points)?;
        row.serialize_field("points_ratio", &c.ratio())?;
        row.serialize_field("clamped_segments", &c.clamped)?;
        if let Some([a, u]) = &self.times {
            // serde wants `&'static str` keys: one set per mode.
            const KEYS: [[&str; 4]; 2] = [
                ["adaptive_gpu_kernel_s", "adaptive_gpu_end_to_end_s", "adaptive_cpu_1t_s", "adaptive_cpu_all_s"],
                ["uniform_gpu_kernel_s", "uniform_gpu_end_to_end_s", "uniform_cpu_1t_s", "uniform_cpu_all_s"],
            ];
            for ([kernel, e2e, one, all], t) in KEYS.into_iter().zip([a, u]) {
                if let (Some(kernel_s), Some(e2e_s)) = (t.gpu_kernel_s, t.gpu_end_to_end_s) {
                    row.serialize_field(kernel, &kernel_s)?;
                    row.serialize_field(e2e, &e2e_s)?;
                }
                row.serialize_field(one, &t.cpu_1t_s)?;
                row.serialize_field(all, &t.cpu_all_s)?;
            }
        }
        row.end()
    }
}

/// The targets on the demo batch, one per tolerance: the measured figures (the GPU's only where
/// timed with an adapter).
pub(super) struct Targets(Vec<Target>);

pub(super) struct Target {
    fraction: f64,
    points_ratio: f64,
    gpu_kernel_rate_ratio: Option<f64>,
}

impl Targets {
    pub fn of(rows: &[Row]) -> Self {
        let demo = rows.iter().filter(|r| r.batch == "demo");
        Targets(
            demo.map(|r| Target {
                fraction: r.fraction,
                points_ratio: r.counts.ratio(),
                gpu_kernel_rate_ratio: rate_ratio(r, |t| t.gpu_kernel_s),
            })
            .collect(),
        )
    }
}

/// `{"points_ratio_target": 2, "gpu_kernel_rate_ratio_target": 0.5, "demo": [..]}`, a figure
/// absent (not null) where not measured.
impl serde::Serialize for Targets {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut t = serializer.serialize_struct("Targets", 3)?;
        t.serialize_field("points_ratio_target", &POINTS_TARGET)?;
        t.serialize_field("gpu_kernel_rate_ratio_target", &GPU_RATE_TARGET)?;
        t.serialize_field("demo", &self.0)?;
        t.end()
    }
}

impl serde::Serialize for Target {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut t = serializer.serialize_struct("Target", 3)?;
        t.serialize_field("tolerance_of_diagonal", &self.fraction)?;
        t.serialize_field("points_ratio", &self.points_ratio)?;
        if let Some(r) = self.gpu_kernel_rate_ratio {
            t.serialize_field("gpu_kernel_rate_ratio", &r)?;
        }
        t.end()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn random_walks_are_seeded_and_sized() {
        let a = random_walks(Dims::D2, 10, 32, 7);
        assert_eq!(a, random_walks(Dims::D2, 10, 32, 7), "the same seed gives the same batch");
        assert_ne!(a.coords(), random_walks(Dims::D2, 10, 32, 8).coords());
        assert_eq!((a.len(), a.point_count()), (10, 320));
        assert_eq!(random_walks(Dims::D3, 3, 5, 0).coords().len(), 3 * 5 * 3, "seed 0 still walks");
    }

    #[test]
    fn diagonal_of_the_box() {
        let batch =
            CurveBatch::from_curves([[[0.0f32, 0.0], [3.0, 1.0]], [[1.0, 4.0], [2.0, 2.0]]], Ends::Reflect).unwrap();
        assert_eq!(diagonal(&batch), 5.0);
    }

    /// The uniform S is the largest n_i, and both point counts are what the tessellations emit.
    #[test]
    fn uniform_s_is_the_largest_count_and_the_counts_are_the_outputs() {
        let mut batch = random_walks(Dims::D2, 20, 12, 3);
        batch.push_curve(&[[0.0f32, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]], Ends::Closed).unwrap();
        for t in [0.5f32, 0.05, 0.005] {
            let c = counts(&batch, t).unwrap();
            let adaptive = cpu::tessellate(&batch, &TessellateOptions::DEFAULT.with_tolerance(t)).unwrap();
            let n = adaptive.segment_samples().unwrap();
            assert_eq!(c.uniform_samples, *n.iter().max().unwrap());
            assert_eq!(c.segments, n.len());
            assert_eq!(c.adaptive_points, adaptive.len());
            assert_eq!(c.adaptive_points, n.iter().map(|&n| n as usize).sum::<usize>() + 20, "20 open curves");
            let uniform = cpu::tessellate(&batch, &TessellateOptions::DEFAULT.with_samples(c.uniform_samples)).unwrap();
            assert_eq!(c.uniform_points, uniform.len());
            assert_eq!(c.uniform_points, c.segments * c.uniform_samples as usize + 20);
            assert!(c.uniform_points >= c.adaptive_points && c.clamped == 0);
            assert_eq!(c.ratio(), c.uniform_points as f64 / c.adaptive_points as f64);
        }
    }

    /// A straight batch needs one sample a segment in both modes: the same points.
    #[test]
    fn a_straight_batch_gains_nothing() {
        let batch = CurveBatch::from_curves([[[0.0f32, 0.0], [1.0, 0.0], [2.0, 0.0]]], Ends::Reflect).unwrap();
        let c = counts(&batch, 1e-3).unwrap();
        assert_eq!((c.uniform_samples, c.adaptive_points, c.uniform_points), (1, 3, 3));
    }
}
