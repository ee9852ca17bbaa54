//! The pipelines of tolerance mode with GPU-made counts (adaptive batches): count, scan,
//! evaluate, indices and the small status and argument passes. Compiled on the first adaptive
//! batch a tessellator prepares, so embedders that never use tolerance mode never pay for them.

use crate::error::Result;
use crate::gpu::device::errors::{Probe, scoped};
use crate::gpu::points::pipeline::{READ, READ_WRITE, UNIFORM, compute_pipeline, entry, pipeline_layout, wgsl_module};
pub use crate::shaders::{COUNT_SOURCE, DRAW_SOURCE, EVALUATE_SOURCE, INDICES_SOURCE, SCAN_SOURCE};
use crate::spline::Dims;

/// Bind group layouts and pipelines of adaptive batches. Group 0 of count, evaluate and indices
/// is the engine's inputs layout (params, window points, records).
#[derive(Debug)]
pub struct AdaptivePipelines {
    /// Group 1 of `count_samples`: segment point counts, status.
    pub count_layout: wgpu::BindGroupLayout,
    /// Group 1 of `evaluate` and `write_indices`: offsets, the written buffer, its uniform.
    pub target_layout: wgpu::BindGroupLayout,
    /// Group 0 of adaptive_draw.wgsl: params, offsets, a table, status, arguments.
    pub draw_layout: wgpu::BindGroupLayout,
    /// Group 0 of scan.wgsl: params, data, tile sums.
    pub scan_layout: wgpu::BindGroupLayout,
    /// Per dimension (2, 3, 4).
    count: [wgpu::ComputePipeline; 3],
    /// Per output (points, tangents), per dimension.
    evaluate: [[wgpu::ComputePipeline; 3]; 2],
    pub indices: wgpu::ComputePipeline,
    pub clear_status: wgpu::ComputePipeline,
    pub dispatch_args: wgpu::ComputePipeline,
    pub finish: wgpu::ComputePipeline,
    pub reduce_tiles: wgpu::ComputePipeline,
    pub scan_tile_sums: wgpu::ComputePipeline,
    pub add_tile_sums: wgpu::ComputePipeline,
}

impl AdaptivePipelines {
    /// Compiles them on `device`; `inputs_layout` is the engine's group 0 layout.
    pub fn new(device: &wgpu::Device, inputs_layout: &wgpu::BindGroupLayout) -> Result<Self> {
        scoped(device, Probe::Always, || {
            let layout = |label, entries: &[wgpu::BindGroupLayoutEntry]| {
                device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: Some(label), entries })
            };
            let count_layout = layout("cardinal-tess count layout", &[entry(0, READ_WRITE), entry(1, READ_WRITE)]);
            let target_layout = layout(
                "cardinal-tess adaptive target layout",
                &[entry(0, READ), entry(1, READ_WRITE), entry(2, UNIFORM)],
            );
            let draw_layout = layout(
                "cardinal-tess adaptive draw layout",
                &[entry(0, UNIFORM), entry(1, READ), entry(2, READ), entry(3, READ_WRITE), entry(4, READ_WRITE)],
            );
            let scan_layout =
                layout("cardinal-tess scan layout", &[entry(0, UNIFORM), entry(1, READ_WRITE), entry(2, READ_WRITE)]);
            let module = |label, source| wgsl_module(device, label, source);
            let pipeline_layout = |groups: &[_]| pipeline_layout(device, "cardinal-tess adaptive layout", groups);
            let pipeline = |layout, module, entry_point, constants: &[_]| {
                compute_pipeline(device, layout, module, entry_point, constants)
            };
            let dims = |d: Dims| d.count() as f64;
            let all_dims = [Dims::D2, Dims::D3, Dims::D4];

            let count_module = module("cardinal-tess count shader", COUNT_SOURCE);
            let count_pipeline_layout = pipeline_layout(&[Some(inputs_layout), Some(&count_layout)]);
            let count = all_dims
                .map(|d| pipeline(&count_pipeline_layout, &count_module, "count_samples", &[("DIMS", dims(d))]));

            let target_pipeline_layout = pipeline_layout(&[Some(inputs_layout), Some(&target_layout)]);
            let evaluate_module = module("cardinal-tess evaluate shader", EVALUATE_SOURCE);
            let evaluate = [false, true].map(|tangents| {
                all_dims.map(|d| {
                    let constants = [("DIMS", dims(d)), ("WRITE_TANGENTS", f64::from(u8::from(tangents)))];
                    pipeline(&target_pipeline_layout, &evaluate_module, "evaluate", &constants)
                })
            });
            let indices_module = module("cardinal-tess indices shader", INDICES_SOURCE);
            let indices = pipeline(&target_pipeline_layout, &indices_module, "write_indices", &[]);

            let draw_module = module("cardinal-tess adaptive draw shader", DRAW_SOURCE);
            let draw_pipeline_layout = pipeline_layout(&[Some(&draw_layout)]);
            let draw = |entry_point| pipeline(&draw_pipeline_layout, &draw_module, entry_point, &[]);
            let scan_module = module("cardinal-tess scan shader", SCAN_SOURCE);
            let scan_pipeline_layout = pipeline_layout(&[Some(&scan_layout)]);
            let scan = |entry_point| pipeline(&scan_pipeline_layout, &scan_module, entry_point, &[]);
            Ok(AdaptivePipelines {
                count,
                evaluate,
                indices,
                clear_status: draw("clear_status"),
                dispatch_args: draw("write_dispatch_args"),
                finish: draw("finish"),
                reduce_tiles: scan("reduce_tiles"),
                scan_tile_sums: scan("scan_tile_sums"),
                add_tile_sums: scan("add_tile_sums"),
                count_layout,
                target_layout,
                draw_layout,
                scan_layout,
            })
        })
    }

    /// The count pass for `dims`-component points.
    pub fn count(&self, dims: Dims) -> &wgpu::ComputePipeline {
        &self.count[dims.count() - 2]
    }

    /// The evaluate pass writing points, or with `tangents` dF/du.
    pub fn evaluate(&self, dims: Dims, tangents: bool) -> &wgpu::ComputePipeline {
        &self.evaluate[usize::from(tangents)][dims.count() - 2]
    }
}
