//! The tube section of `cardinal-tess bench` (issue 14): tube mesh vertices per second on the GPU
//! (Tessellator::prepare_tube's record: a whole record, submit to done, and its compute pass's
//! kernel time) and the CPU (tube::tessellate_into: the centre line on all cores, the sweep on
//! one thread), from the same control points into a reused output. The plain Frenet sweep
//! (three.js's way) is compared in `cargo bench --bench tube`.

use std::time::Instant;

use cardinal_tess::gpu::GpuTubeMesh;
use cardinal_tess::tube::{self, TubeMesh, TubeOptions};
use cardinal_tess::{Dims, TessellateOptions};

use super::adaptive::random_walks;
use super::mesh_row::{MeshRow, header, over_max_points};
use super::{Gpu, KernelTimer, median, timed};
use crate::stdout::say;

/// Random-walk 3D batches (curves of WALK_POINTS points); the first is always timed, the rest
/// when their mesh's vertices fit `--max-points` (the quick CI run stays quick) and the GPU's
/// storage binding (lavapipe's 128 MiB holds 4 million vertices).
const CURVES: [usize; 3] = [100, 1000, 10_000];
const WALK_POINTS: usize = 40;
const SAMPLES: u32 = 4;
const SEED: u64 = 0x9e37_79b9_7f4a_7c15;
const TUBE: TubeOptions = TubeOptions::DEFAULT.with_radius(0.05).with_radial_segments(16);

/// Runs the section; returns its rows for the JSON.
pub(super) fn run(max_points: usize, mut gpu: Option<&mut Gpu>) -> Result<Vec<MeshRow>, String> {
    let err = |e: cardinal_tess::Error| e.to_string();
    say!(
        "tubes: 3D random walks of {WALK_POINTS} points, {SAMPLES} samples a segment, radius 0.05, 16 radial, no caps; \
         M vertices/s (GPU: a whole record, submit to done, and its kernel; CPU: tube::tessellate_into)"
    )?;
    say!("{}", header(&["GPU record", "GPU kernel", "CPU"]))?;
    let options = TessellateOptions::DEFAULT.with_samples(SAMPLES);
    let mut rows = Vec::new();
    for (i, curves) in CURVES.into_iter().enumerate() {
        // Walks of one length: the mesh grows with the curves. A batch predicted past
        // --max-points is not even made (10 000 tubes' mesh alone took 1.9 GB).
        if let Some(skip) = over_max_points(&rows, curves, max_points) {
            say!("{skip}")?;
            break;
        }
        let batch = random_walks(Dims::D3, curves, WALK_POINTS, SEED);
        let mut mesh = TubeMesh::new();
        tube::tessellate_into(&batch, &options, &TUBE, &mut mesh).map_err(err)?;
        let (vertices, indices) = (mesh.vertex_count(), mesh.indices.len());
        let cpu_s = median(|| Ok(timed(|| tube::tessellate_into(&batch, &options, &TUBE, &mut mesh))))?;
        // Freed before the GPU's turn: one mesh in memory at a time.
        drop(mesh);
        let (mut gpu_record_s, mut gpu_kernel_s) = (None, None);
        if let Some(Gpu { context, tessellator, .. }) = gpu.as_deref_mut() {
            let (device, queue) = (context.device(), context.queue());
            let output = match GpuTubeMesh::new(device, vertices as u32, indices as u32) {
                Err(e @ cardinal_tess::Error::GpuTubeTooLarge { .. }) if i > 0 => {
                    say!("{curves:>7} {vertices:>10} not timed ({e}), nor the larger")?;
                    break;
                }
                output => output.map_err(err)?,
            };
            let prepared = tessellator.prepare_tube(device, queue, &batch, &options, &TUBE, &output).map_err(err)?;
            gpu_record_s = Some(median(|| {
                let start = Instant::now();
                let mut encoder = device.create_command_encoder(&Default::default());
                prepared.record(&mut encoder).map_err(err)?;
                queue.submit([encoder.finish()]);
                device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| e.to_string())?;
                Ok(start.elapsed())
            })?);
            let timer = KernelTimer::new(device);
            gpu_kernel_s = Some(median(|| timer.measure(context, |pass| prepared.record_in_pass(pass).map_err(err)))?);
            // The mesh it made is the CPU's size, all drawn (the timed work is the real one).
            let status = prepared.read_status(device, queue).map_err(err)?;
            if status.vertices_drawn as usize != vertices || status.indices_drawn as usize != indices {
                return Err(format!("the GPU tube drew {} vertices, the CPU made {vertices}", status.vertices_drawn));
            }
        }
        let seconds =
            vec![("tube_gpu_record_s", gpu_record_s), ("tube_gpu_kernel_s", gpu_kernel_s), ("tube_cpu_s", Some(cpu_s))];
        let row = MeshRow { curves, vertices, triangles: indices / 3, seconds };
        say!("{}", row.line())?;
        rows.push(row);
    }
    Ok(rows)
}
