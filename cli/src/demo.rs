//! `cardinal-tess demo` (the main job): a bundled sample batch tessellated on the GPU, checked
//! against the CPU reference, timed against the CPU path, and drawn as SVG.

use crate::stdout::say;
use std::io::{self, Write};
use std::path::Path;
use std::time::{Duration, Instant};

use cardinal_tess::gpu::JobSize;
use cardinal_tess::{CurveBatch, Dims, Ends, Parameterization, TessellateOptions, Tessellation, cpu};

use crate::backend::{Backend, Runner};
use crate::svg::{Bounds, View};
use crate::{output_file, svg};

const CURVES_PER_MODE: usize = 600;
const PANEL: f32 = 1000.0;
const GAP: f32 = 120.0;
const COLORS: [&str; 4] = ["#1f77b4", "#2ca02c", "#d62728", "#9467bd"];

/// A deterministic generator (64-bit LCG) so the sample batch is the same on every machine.
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f32 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }
}

/// The bundled sample: four panels, one per end mode. Open curves follow a swirling flow field;
/// closed ones are small stars.
pub fn sample_batch() -> CurveBatch {
    let mut rng = Lcg(0x5eed);
    let mut batch = CurveBatch::new(Dims::D2);
    for (mode, ends) in Ends::ALL.into_iter().enumerate() {
        let origin = [(mode % 2) as f32 * (PANEL + GAP), -((mode / 2) as f32) * (PANEL + GAP)];
        let mut made = 0;
        while made < CURVES_PER_MODE {
            let mut p = [0.04 + 0.92 * rng.next(), 0.04 + 0.92 * rng.next()].map(|v| v * PANEL);
            let mut points: Vec<[f32; 2]> = Vec::new();
            if ends == Ends::Closed {
                let n = 5 + (rng.next() * 5.0) as usize;
                let r = 10.0 + 18.0 * rng.next();
                let turn = rng.next() * std::f32::consts::TAU;
                for i in 0..2 * n {
                    let a = turn + std::f32::consts::PI * i as f32 / n as f32;
                    let radius = if i % 2 == 0 { r } else { 0.45 * r };
                    points.push([p[0] + radius * a.cos(), p[1] + radius * a.sin()]);
                }
            } else {
                // Follow the flow until the curve has its points or would leave the panel.
                let n = 6 + (rng.next() * 5.0) as usize;
                while points.len() < n {
                    points.push(p);
                    let a = 2.2 * (p[0] / 170.0).sin() + 2.2 * (p[1] / 190.0).cos() + mode as f32;
                    p = [p[0] + 32.0 * a.cos(), p[1] + 32.0 * a.sin()];
                    if !p.iter().all(|v| (10.0..PANEL - 10.0).contains(v)) {
                        break;
                    }
                }
                if points.len() < Ends::Phantom.min_points() + 1 {
                    continue;
                }
            }
            let placed: Vec<[f32; 2]> = points.iter().map(|q| [origin[0] + q[0], origin[1] + q[1]]).collect();
            batch.push_curve(&placed, ends).expect("sample curves are valid");
            made += 1;
        }
    }
    batch
}

/// Median wall time of `runs` calls after one warm-up call, and the last result.
fn timed<T>(runs: usize, mut f: impl FnMut() -> T) -> (Duration, T) {
    let mut last = f();
    let mut times = Vec::with_capacity(runs);
    for _ in 0..runs {
        let start = Instant::now();
        last = f();
        times.push(start.elapsed());
    }
    times.sort();
    (times[runs / 2], last)
}

/// Largest |f32 - f64| over all coordinates.
fn max_error(got: &Tessellation, reference: &Tessellation<f64>) -> f64 {
    got.positions().iter().zip(reference.positions()).map(|(&a, &b)| (f64::from(a) - b).abs()).fold(0.0, f64::max)
}

/// Parameterizations compared in the last panel, with their colours.
const PARAMS: [(Parameterization, &str, &str); 3] = [
    (Parameterization::Uniform, "uniform", "#d62728"),
    (Parameterization::Centripetal, "centripetal", "#2ca02c"),
    (Parameterization::Chordal, "chordal", "#1f77b4"),
];

/// The classic comparison: control points spaced very unevenly, where the uniform curve makes a
/// loop or cusp and the chordal one swings wide, and only the centripetal one does neither.
fn parameterization_batch() -> CurveBatch {
    let top = -2.0 * (PANEL + GAP);
    let figures: [&[[f32; 2]]; 2] = [
        &[[0.0, 0.0], [300.0, 640.0], [360.0, 660.0], [800.0, 100.0]],
        &[[0.0, 60.0], [160.0, 640.0], [330.0, 560.0], [420.0, 690.0], [860.0, 120.0]],
    ];
    let mut batch = CurveBatch::new(Dims::D2);
    for (f, points) in figures.iter().enumerate() {
        let x = 60.0 + f as f32 * (PANEL + GAP);
        let placed: Vec<[f32; 2]> = points.iter().map(|p| [x + p[0], top + 100.0 + p[1]]).collect();
        batch.push_curve(&placed, Ends::Reflect).expect("valid figure");
    }
    batch
}

/// The tolerance the demo compares adaptive and uniform sampling at: a tenth of a unit in a
/// 1000-unit panel.
const DEMO_TOLERANCE: f32 = 0.1;

/// The adaptive panel's tolerance: coarse enough that its samples can be told apart as dots.
const PANEL_TOLERANCE: f32 = 0.5;
/// The adaptive panel's colours: adaptive samples, uniform samples.
const ADAPTIVE_COLORS: [&str; 2] = ["#ff7f0e", "#17becf"];

/// The adaptive panel's curve, in a third column beside the end-mode panels: `row` 0 (on top)
/// for adaptive sampling, 1 (below) for uniform. A meander of evenly spaced points (120 apart):
/// along its straight runs the curve moves at an even speed (F'' near 0: one sample a segment
/// keeps the bound); its U-turns (radius 120, a point every 60 degrees) need several.
fn adaptive_figure(row: usize) -> CurveBatch {
    #[rustfmt::skip]
    const MEANDER: [[f32; 2]; 32] = [
        [100.0, 110.0], [220.0, 110.0], [340.0, 110.0], [460.0, 110.0], [580.0, 110.0], [700.0, 110.0], [820.0, 110.0], [924.0, 170.0],
        [924.0, 290.0], [820.0, 350.0], [700.0, 350.0], [580.0, 350.0], [460.0, 350.0], [340.0, 350.0], [220.0, 350.0], [116.0, 410.0],
        [116.0, 530.0], [220.0, 590.0], [340.0, 590.0], [460.0, 590.0], [580.0, 590.0], [700.0, 590.0], [820.0, 590.0], [924.0, 650.0],
        [924.0, 770.0], [820.0, 830.0], [700.0, 830.0], [580.0, 830.0], [460.0, 830.0], [340.0, 830.0], [220.0, 830.0], [100.0, 830.0],
    ];
    let (x, y) = (2.0 * (PANEL + GAP), -(row as f32) * (PANEL + GAP));
    let placed: Vec<[f32; 2]> = MEANDER.iter().map(|p| [x + p[0], y + p[1]]).collect();
    CurveBatch::from_curves([placed], Ends::Reflect).expect("valid figure")
}

/// Points of `batch` in tolerance mode at `tolerance`, and in uniform mode with the S that gives
/// the same guarantee (the largest n_i).
pub fn adaptive_points(batch: &CurveBatch, tolerance: f32) -> Result<(usize, usize), String> {
    let options = TessellateOptions::DEFAULT.with_tolerance(tolerance);
    let adaptive = cpu::tessellate_parallel(batch, &options).map_err(|e| e.to_string())?;
    let uniform = TessellateOptions::DEFAULT.with_samples(adaptive.samples());
    let uniform = cpu::Prepared::new(batch, &uniform).map_err(|e| e.to_string())?.point_count();
    Ok((adaptive.len(), uniform))
}

pub fn run(svg_path: &Path) -> Result<(), String> {
    let batch = sample_batch();
    let options = TessellateOptions::DEFAULT;
    let reference = cpu::reference(&batch, &options).map_err(|e| e.to_string())?;
    let extent = batch.coords().iter().fold(1.0f32, |m, v| m.max(v.abs()));
    let runs = 5;
    let (cpu_time, on_cpu) = timed(runs, || cpu::tessellate(&batch, &options));
    let on_cpu = on_cpu.map_err(|e| e.to_string())?;

    say!(
        "cardinal-tess demo: {} curves ({CURVES_PER_MODE} per end mode: reflect, clamp, phantom, closed), 2D",
        batch.len()
    )?;
    say!("  tension k = {}, {} samples per segment", options.tension, options.samples)?;
    say!("  points: {} control -> {} tessellated", batch.point_count(), on_cpu.len())?;
    let mut runner = match Runner::open(Backend::Gpu, false, JobSize::Unknown) {
        Ok(mut gpu) => {
            say!("  adapter: {}", gpu.describe())?;
            let (gpu_time, result) = timed(runs, || gpu.run(&batch, &options));
            let error = max_error(&result.map_err(|e| e.to_string())?, &reference);
            say!("  GPU time: {:.3} ms (upload, dispatch, readback; median of {runs} after a warm-up)", ms(gpu_time))?;
            say!("  CPU time: {:.3} ms (f32, one thread; median of {runs})", ms(cpu_time))?;
            say!(
                "  max error GPU vs f64 reference: {error:.3e} ({:.2e} of the extent {extent})",
                error / f64::from(extent)
            )?;
            check_error("GPU", error, extent)?;
            gpu
        }
        Err(e) => {
            say!("  adapter: none ({e}); ran on the CPU only")?;
            say!("  CPU time: {:.3} ms (f32, one thread; median of {runs})", ms(cpu_time))?;
            Runner::Cpu(None)
        }
    };
    say!("  max error CPU f32 vs f64 reference: {:.3e}", max_error(&on_cpu, &reference))?;
    let picture = runner.run(&batch, &options).map_err(|e| e.to_string())?;
    let (adaptive, uniform) = adaptive_points(&batch, DEMO_TOLERANCE)?;
    say!(
        "  tolerance {DEMO_TOLERANCE}: {adaptive} points adaptive vs {uniform} uniform at the same bound ({:.1}x fewer; CPU)",
        uniform as f64 / adaptive as f64
    )?;

    // The last panel: one set of control points, three parameterizations, on the same backend.
    let figure = parameterization_batch();
    let mut compared = Vec::new();
    let mut worst = 0.0f64;
    for (param, _, _) in PARAMS {
        let options = TessellateOptions::DEFAULT.with_parameterization(param).with_samples(64);
        let t = runner.run(&figure, &options).map_err(|e| e.to_string())?;
        worst = worst.max(max_error(&t, &cpu::reference(&figure, &options).map_err(|e| e.to_string())?));
        compared.push(t);
    }
    let figure_extent = figure.coords().iter().fold(1.0f32, |m, v| m.max(v.abs()));
    check_error("parameterization", worst, figure_extent)?;
    say!("  uniform, centripetal and chordal curves through the same points: max error {worst:.3e} vs the reference")?;

    // The adaptive panel: the same curve sampled at PANEL_TOLERANCE, and uniformly with the one S
    // that guarantees the same bound (the largest n_i), on the same backend.
    let tolerance = TessellateOptions::DEFAULT.with_tolerance(PANEL_TOLERANCE);
    let adaptive_panel = runner.run(&adaptive_figure(0), &tolerance).map_err(|e| e.to_string())?;
    let same_bound = TessellateOptions::DEFAULT.with_samples(adaptive_panel.samples());
    let uniform_panel = runner.run(&adaptive_figure(1), &same_bound).map_err(|e| e.to_string())?;
    let counts = adaptive_panel.segment_samples().unwrap_or_default();
    let (least, most) = (counts.iter().min().copied().unwrap_or(1), adaptive_panel.samples());
    say!(
        "  adaptive panel, tolerance {PANEL_TOLERANCE}: {} points (n_i from {least} to {most}) vs {} uniform with \
         S = {most} ({:.1}x fewer)",
        adaptive_panel.len(),
        uniform_panel.len(),
        uniform_panel.len() as f64 / adaptive_panel.len() as f64
    )?;

    // Captions above each copy (as the end modes'), its count inside at the top (kept short: the
    // view is fitted to the anchors, not the text's width).
    let mut labels = Vec::new();
    let column = 2.0 * (PANEL + GAP);
    let captions = [
        (format!("adaptive, T = {PANEL_TOLERANCE}"), format!("{} points", adaptive_panel.len())),
        ("uniform, same bound".to_string(), format!("{} points, S = {most}", uniform_panel.len())),
    ];
    for (row, ((caption, count), color)) in captions.into_iter().zip(ADAPTIVE_COLORS).enumerate() {
        let y = -(row as f32) * (PANEL + GAP);
        labels.push((format!(r#"<tspan fill="{color}">{caption}</tspan>"#), column, y + PANEL + 25.0));
        labels.push((count, column + 60.0, y + 900.0));
    }
    for (m, e) in Ends::ALL.iter().enumerate() {
        let (x, y) = ((m % 2) as f32 * (PANEL + GAP), -((m / 2) as f32) * (PANEL + GAP) + PANEL + 25.0);
        labels.push((e.name().to_string(), x, y));
    }
    let legend_y = -(PANEL + GAP) - GAP + 25.0;
    for (i, (_, name, color)) in PARAMS.iter().enumerate() {
        labels.push((format!(r#"<tspan fill="{color}">{name}</tspan>"#), i as f32 * 560.0, legend_y));
    }
    let mut dots: Vec<Dot> =
        figure.coords().chunks(2).map(|p| Dot { at: [p[0], p[1]], color: "black", small: false }).collect();
    // Every sample of the adaptive panel, as a small dot in its mode's colour.
    for (panel, color) in [&adaptive_panel, &uniform_panel].into_iter().zip(ADAPTIVE_COLORS) {
        dots.extend(panel.positions().chunks(2).map(|p| Dot { at: [p[0], p[1]], color, small: true }));
    }
    let style = |c: usize| {
        let ends = batch.ends()[c];
        (COLORS[ends as usize], ends == Ends::Closed)
    };
    // One closure expression, so the three share a type.
    let styles: Vec<_> = PARAMS.iter().map(|&(_, _, color)| move |_: usize| (color, false)).collect();
    let mut layers = vec![Layer { curves: &picture, style: &style }];
    layers.extend(compared.iter().zip(&styles).map(|(curves, style)| Layer { curves, style }));
    let panel_styles: Vec<_> = ADAPTIVE_COLORS.iter().map(|&color| move |_: usize| (color, false)).collect();
    layers.extend(
        [&adaptive_panel, &uniform_panel].into_iter().zip(&panel_styles).map(|(curves, style)| Layer { curves, style }),
    );
    output_file::write_atomically(svg_path, |w| draw(&layers, &labels, &dots, w))?;
    say!("  wrote {}", svg_path.display())?;
    Ok(())
}

/// One set of 2D curves to draw, with a stroke colour and closedness per curve (a closed curve
/// is drawn back to its start).
struct Layer<'a> {
    curves: &'a Tessellation,
    style: &'a dyn Fn(usize) -> (&'static str, bool),
}

/// A dot to draw: control points are the writer's dots, samples smaller ones (they sit close).
struct Dot {
    at: [f32; 2],
    color: &'static str,
    small: bool,
}

/// The picture, through the shared SVG writer: the layers, `dots` and text `labels` (markup, x,
/// y) anchored at their baseline's start, in a view fitted to all of them.
fn draw(layers: &[Layer<'_>], labels: &[(String, f32, f32)], dots: &[Dot], out: &mut dyn Write) -> io::Result<()> {
    let mut bounds = Bounds::default();
    layers.iter().for_each(|layer| bounds.add_coords(layer.curves.positions()));
    dots.iter().for_each(|d| bounds.add(d.at[0], d.at[1]));
    // Labels sit above their anchor: keep a text line's height above each in view.
    let line = (0.03 * bounds.extent()) as f32;
    for &(_, x, y) in labels {
        bounds.add(x, y);
        bounds.add(x, y + line);
    }
    let view = bounds.fit();
    view.begin(out)?;
    for layer in layers {
        let offsets = layer.curves.curve_offsets();
        for c in 0..layer.curves.curve_count() {
            let (color, closed) = (layer.style)(c);
            let coords = &layer.curves.positions()[2 * offsets[c]..2 * offsets[c + 1]];
            svg::polyline(out, coords, closed, Some(color))?;
        }
    }
    // Half the writer's dot (0.004 of the view): samples a few stroke widths apart stay apart.
    let small = (0.002 * bounds.extent() * 1.04) as f32;
    for d in dots {
        let [x, y] = d.at;
        match d.small {
            false => view.dot(out, x, y, d.color)?,
            // + 0.0: no -0 in the file (as the writer's own dots).
            true => writeln!(
                out,
                r#"<circle cx="{}" cy="{}" r="{small}" fill="{}" stroke="none"/>"#,
                x + 0.0,
                y + 0.0,
                d.color
            )?,
        }
    }
    for (markup, x, y) in labels {
        view.text(out, *x, *y, markup)?;
    }
    View::end(out)
}

/// The check the demo makes: f32 results within 4e-6 of the extent of the f64 reference (the
/// tolerance the tests use); beyond it the demo fails.
fn check_error(what: &str, error: f64, extent: f32) -> Result<(), String> {
    let tolerance = 4e-6 * f64::from(extent);
    if error > tolerance {
        return Err(format!(
            "{what} results differ from the f64 reference by {error:e}, over the tolerance {tolerance:e}"
        ));
    }
    Ok(())
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The meander's runs need one sample a segment and its U-turns several, so adaptive emits
    /// far fewer points than the uniform S = max n_i; both copies count alike.
    #[test]
    fn the_meander_is_sparse_on_its_runs_and_dense_in_its_bends() {
        let options = TessellateOptions::DEFAULT.with_tolerance(PANEL_TOLERANCE);
        let [top, below] = [0, 1].map(|row| cpu::tessellate(&adaptive_figure(row), &options).unwrap());
        assert_eq!(top.segment_samples(), below.segment_samples(), "the copies differ only by a shift");
        let n = top.segment_samples().unwrap();
        assert!(n.iter().filter(|&&n| n == 1).count() >= n.len() / 2, "runs: one sample: {n:?}");
        assert!(top.samples() >= 4, "bends: several: {n:?}");
        let uniform = cpu::tessellate(&adaptive_figure(1), &TessellateOptions::DEFAULT.with_samples(top.samples()));
        assert_eq!(uniform.unwrap().len(), n.len() * top.samples() as usize + 1);
        assert!(3 * top.len() <= 2 * (n.len() * top.samples() as usize + 1), "at least 1.5x fewer points");
        let (adaptive, uniform) = adaptive_points(&adaptive_figure(0), PANEL_TOLERANCE).unwrap();
        assert_eq!((adaptive, uniform), (top.len(), n.len() * top.samples() as usize + 1));
    }
}
