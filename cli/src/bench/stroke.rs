//! The stroke section of `cardinal-tess bench` (issue 13): stroke mesh vertices per second on the
//! GPU (the engine's stroke record, gpu::Tessellator::prepare_stroke: Béziers from the control
//! points, count, scan, write, finish) and the CPU (stroke::tessellate's work: to_bezier then
//! stroke_beziers, one thread), both from the same control points into a reused output. lyon's StrokeTessellator, a
//! dev-dependency only, is compared in `cargo bench --bench stroke`.

use cardinal_tess::bezier::to_bezier;
use cardinal_tess::gpu::GpuStrokeMesh;
use cardinal_tess::stroke::{self, LineCap, LineJoin, StrokeMesh, StrokeOptions};
use cardinal_tess::{Dims, TessellateOptions};

use super::adaptive::random_walks;
use super::mesh_row::{MeshRow, header, over_max_points};
use super::{Gpu, KernelTimer, median, timed};
use crate::stdout::say;

/// Random-walk batches (curves of WALK_POINTS points); the first is always timed, the rest when
/// their mesh's vertices fit `--max-points` (the quick CI run stays quick).
const CURVES: [usize; 3] = [100, 1000, 10_000];
const WALK_POINTS: usize = 32;
const SEED: u64 = 0x2545_f491_4f6c_dd1d;
const STROKE: StrokeOptions =
    StrokeOptions::DEFAULT.with_width(1.0).with_join(LineJoin::Round).with_caps(LineCap::Round).with_tolerance(0.05);

/// Runs the section; returns its rows for the JSON.
pub(super) fn run(max_points: usize, mut gpu: Option<&mut Gpu>) -> Result<Vec<MeshRow>, String> {
    let err = |e: cardinal_tess::Error| e.to_string();
    say!(
        "strokes: random walks of {WALK_POINTS} points, width 1, round joins and caps, tolerance 0.05; M vertices/s \
         of the mesh from the same control points (GPU: the engine's stroke record, Béziers included; CPU: to_bezier \
         and stroke_beziers, 1 thread)"
    )?;
    say!("{}", header(&["GPU kernel", "CPU 1 thread"]))?;
    let mut rows = Vec::new();
    for curves in CURVES {
        // Walks of one length: the mesh grows with the curves. A batch predicted past
        // --max-points is not even made (10 000 tubes' mesh alone took 1.9 GB).
        if let Some(skip) = over_max_points(&rows, curves, max_points) {
            say!("{skip}")?;
            break;
        }
        let batch = random_walks(Dims::D2, curves, WALK_POINTS, SEED);
        let beziers = to_bezier(&batch, &TessellateOptions::DEFAULT).map_err(err)?;
        let closed = vec![false; batch.len()];
        let mut mesh = StrokeMesh::new();
        stroke::stroke_beziers(&beziers, &closed, &STROKE, &mut mesh).map_err(err)?;
        let (vertices, indices) = (mesh.vertices.len(), mesh.indices.len());
        let cpu_1t_s = median(|| {
            Ok(timed(|| {
                mesh.clear();
                let beziers = to_bezier(&batch, &TessellateOptions::DEFAULT)?;
                stroke::stroke_beziers(&beziers, &closed, &STROKE, &mut mesh)
            }))
        })?;
        // Freed before the GPU's turn: one mesh in memory at a time.
        drop((mesh, beziers));
        let mut gpu_kernel_s = None;
        if let Some(Gpu { context, tessellator, .. }) = gpu.as_deref_mut() {
            let (device, queue) = (context.device(), context.queue());
            let output = GpuStrokeMesh::new(device, vertices as u32, indices as u32).map_err(err)?;
            let options = TessellateOptions::DEFAULT;
            let prepared =
                tessellator.prepare_stroke(device, queue, &batch, &options, &STROKE, &output).map_err(err)?;
            let timer = KernelTimer::new(device);
            gpu_kernel_s = Some(median(|| timer.measure(context, |pass| prepared.record_in_pass(pass).map_err(err)))?);
            // The mesh it made is the CPU's size (a cheap check that the timed work is the real one).
            let status = prepared.read_status(device, queue).map_err(err)?;
            if status.vertices_needed as usize != vertices {
                return Err(format!("the GPU stroke made {} vertices, the CPU {vertices}", status.vertices_needed));
            }
        }
        let seconds = vec![("stroke_gpu_kernel_s", gpu_kernel_s), ("stroke_cpu_1t_s", Some(cpu_1t_s))];
        let row = MeshRow { curves, vertices, triangles: indices / 3, seconds };
        say!("{}", row.line())?;
        rows.push(row);
    }
    Ok(rows)
}
