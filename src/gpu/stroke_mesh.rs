//! The stroke mesh made on the GPU: [`GpuStroker`] prepares a batch of cubic Bézier segments
//! (the crate's exact [`Beziers`] of the curves) and [`PreparedStroke::record`] writes their
//! stroke into a [`GpuStrokeMesh`] inside the caller's encoder, with no submit, poll or readback.
//!
//! One compute pass, one Bézier segment per invocation (shaders/stroke_mesh.wgsl):
//! 1. `count_stroke`: each segment's vertex and index counts;
//! 2. the scan of both (shaders/scan.wgsl, reduce-then-scan) into offsets;
//! 3. `write_stroke`: each segment's block, in the CPU mesh's order: the join before it, its
//!    ribbon (two vertices per sample, halved like the CPU's), and for a curve's last stroked
//!    segment its closing join or both caps;
//! 4. `finish_stroke`: the status and `DrawIndexedIndirectArgs` over the whole curves that fit.
//!
//! The walk mirrors [`crate::stroke::Stroker`] operation for operation with the same f32
//! constants, so the mesh is the CPU's ([`crate::stroke::stroke_beziers`]) vertex for vertex:
//! every join, cap, cusp and closed-curve rule. Sample counts can differ only where a tangent
//! test lands within f32 noise of its threshold (the GPU's sqrt, atan2, sin and cos are not the
//! CPU's bit for bit); tests/gpu_stroke.rs checks exact counts on its curves.
//!
//! The Béziers come from the control points on the CPU ([`crate::bezier::to_bezier`], in f64,
//! as the CPU mesh's do): the GPU strokes from there.
//!
//! Limits: the segments (48 bytes each), the offsets (two tables of one u32 per segment) and the
//! output each bind whole, so each must fit one storage binding; at most 65535 scan tiles of
//! 1024 segments. One invocation walks a whole segment, and lavapipe leaves an invocation's loops
//! after 65535 iterations: a segment of more than some 30 000 vertices is then cut short, which
//! the pass detects and reports as `vertices_needed == u32::MAX` (its curve and the later ones
//! not drawn) rather than draw a short mesh.

use crate::bezier::{Beziers, to_bezier};
use crate::error::{Error, Result};
use crate::gpu::adaptive_pipelines::SCAN_SOURCE;
use crate::gpu::chunks::dispatch_size;
use crate::gpu::errors::{Probe, scoped};
use crate::gpu::pipeline::{READ, READ_WRITE, UNIFORM, bind_group, entry};
use crate::gpu::stroke_output::{DRAW_BYTES, GpuStrokeMesh};
use crate::gpu_types::{SCAN_TILE, ScanParams};
use crate::spline::{CurveBatch, Dims, Ends, TessellateOptions};
use crate::stroke::{LineCap, LineJoin, StrokeOptions, Stroker};

/// The WGSL of the stroke passes.
pub const STROKE_SOURCE: &str = include_str!("../../shaders/stroke_mesh.wgsl");

const MAX_SCAN_TILES: u64 = 65535;

/// `StrokeParams` of shaders/stroke_mesh.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, bytemuck::Pod, bytemuck::Zeroable)]
struct StrokeParams {
    h: f32,
    wang_scale: f32,
    cos_half_turn: f32,
    round_step: f32,
    join_sine: f32,
    miter_limit: f32,
    join: u32,
    start_cap: u32,
    end_cap: u32,
    segments: u32,
    index_table: u32,
    groups_x: u32,
    vertex_capacity: u32,
    index_capacity: u32,
    _pad: [u32; 2],
}

/// `Segment` of shaders/stroke_mesh.wgsl: B0..B3, then curve, first, last, flags.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, bytemuck::Pod, bytemuck::Zeroable)]
struct GpuSegment {
    points: [f32; 8],
    curve: u32,
    first: u32,
    last: u32,
    flags: u32,
}

const CLOSED: u32 = 1;

/// The stroke pipelines, compiled once per device.
#[derive(Debug)]
pub struct GpuStroker {
    layout: wgpu::BindGroupLayout,
    finish_layout: wgpu::BindGroupLayout,
    scan_layout: wgpu::BindGroupLayout,
    count: wgpu::ComputePipeline,
    write: wgpu::ComputePipeline,
    finish: wgpu::ComputePipeline,
    reduce_tiles: wgpu::ComputePipeline,
    scan_tile_sums: wgpu::ComputePipeline,
    add_tile_sums: wgpu::ComputePipeline,
}

/// A prepared stroke batch: its buffers and bind groups; [`PreparedStroke::record`] runs it.
#[derive(Debug)]
pub struct PreparedStroke {
    pipelines: [wgpu::ComputePipeline; 6],
    main: wgpu::BindGroup,
    finish: wgpu::BindGroup,
    scans: [wgpu::BindGroup; 2],
    groups: [u32; 3],
    tiles: u32,
    segments: u32,
    // Kept alive with the bind groups.
    _buffers: [wgpu::Buffer; 4],
}

impl GpuStroker {
    /// Compiles the stroke and scan pipelines on `device`.
    pub fn new(device: &wgpu::Device) -> Result<Self> {
        scoped(device, Probe::Always, || {
            let layout = |label, entries: &[wgpu::BindGroupLayoutEntry]| {
                device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: Some(label), entries })
            };
            // Four storage buffers per stage at most: count and write, finish apart.
            let main_layout = layout(
                "cardinal-tess stroke layout",
                &[entry(0, UNIFORM), entry(1, READ), entry(2, READ_WRITE), entry(3, READ_WRITE), entry(4, READ_WRITE)],
            );
            let finish_layout = layout(
                "cardinal-tess stroke finish layout",
                &[entry(0, UNIFORM), entry(1, READ), entry(2, READ_WRITE), entry(5, READ_WRITE)],
            );
            let scan_layout = layout(
                "cardinal-tess stroke scan layout",
                &[entry(0, UNIFORM), entry(1, READ_WRITE), entry(2, READ_WRITE)],
            );
            let module = |label, source: &'static str| {
                device.create_shader_module(wgpu::ShaderModuleDescriptor {
                    label: Some(label),
                    source: wgpu::ShaderSource::Wgsl(source.into()),
                })
            };
            let stroke_module = module("cardinal-tess stroke shader", STROKE_SOURCE);
            let scan_module = module("cardinal-tess stroke scan shader", SCAN_SOURCE);
            let pipeline = |layout: &wgpu::BindGroupLayout, module: &wgpu::ShaderModule, entry_point: &str| {
                let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                    label: Some("cardinal-tess stroke pipeline layout"),
                    bind_group_layouts: &[Some(layout)],
                    immediate_size: 0,
                });
                device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                    label: Some(&format!("cardinal-tess {entry_point}")),
                    layout: Some(&pipeline_layout),
                    module,
                    entry_point: Some(entry_point),
                    compilation_options: Default::default(),
                    cache: None,
                })
            };
            Ok(GpuStroker {
                count: pipeline(&main_layout, &stroke_module, "count_stroke"),
                write: pipeline(&main_layout, &stroke_module, "write_stroke"),
                finish: pipeline(&finish_layout, &stroke_module, "finish_stroke"),
                reduce_tiles: pipeline(&scan_layout, &scan_module, "reduce_tiles"),
                scan_tile_sums: pipeline(&scan_layout, &scan_module, "scan_tile_sums"),
                add_tile_sums: pipeline(&scan_layout, &scan_module, "add_tile_sums"),
                layout: main_layout,
                finish_layout,
                scan_layout,
            })
        })
    }

    /// Prepares the stroke of a 2D `batch` (shaped by `options`' tension, alpha and end modes)
    /// into `output`: the Béziers are made on the CPU ([`to_bezier`]), the rest on the GPU.
    pub fn prepare_batch(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        batch: &CurveBatch,
        options: &TessellateOptions,
        stroke: &StrokeOptions,
        output: &GpuStrokeMesh,
    ) -> Result<PreparedStroke> {
        if batch.dims() != Dims::D2 {
            return Err(Error::StrokeNeeds2d(batch.dims().count()));
        }
        stroke.validate()?;
        let beziers = to_bezier(batch, options)?;
        let closed: Vec<bool> = batch.ends().iter().map(|&e| e == Ends::Closed).collect();
        self.prepare(device, queue, &beziers, &closed, stroke, output)
    }

    /// Prepares the stroke of 2D `beziers` (`closed[c]`: curve `c` is closed, as for
    /// [`crate::stroke::stroke_beziers`]) into `output`, uploading through `queue`.
    pub fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        beziers: &Beziers,
        closed: &[bool],
        stroke: &StrokeOptions,
        output: &GpuStrokeMesh,
    ) -> Result<PreparedStroke> {
        if beziers.dims() != Dims::D2 {
            return Err(Error::StrokeNeeds2d(beziers.dims().count()));
        }
        let constants = Stroker::new(stroke)?.constants();
        let limits = device.limits();
        let max = limits.max_storage_buffer_binding_size;
        let too_large =
            |what, bytes: u64| if bytes > max { Err(Error::StrokeTooLarge { what, bytes, max }) } else { Ok(()) };
        let n = beziers.len() as u64;
        too_large("segments", n * size_of::<GpuSegment>() as u64)?;
        let tiles = n.div_ceil(u64::from(SCAN_TILE)).max(1);
        if tiles > MAX_SCAN_TILES {
            return Err(Error::StrokeTooLarge { what: "segments", bytes: n * 4, max: MAX_SCAN_TILES * 4096 });
        }
        // Two tables of n + 1 counts, the second at a 256-byte boundary.
        let align = u64::from(limits.min_storage_buffer_offset_alignment) / 4;
        let index_table = (n + 1).next_multiple_of(align.max(1));
        let table_bytes = (n + 1) * 4;
        too_large("offsets", (index_table + n + 1) * 4)?;

        let mut segments = Vec::with_capacity(n as usize);
        let offsets = beziers.curve_segments();
        for c in 0..beziers.curve_count() {
            let (first, last) = (offsets[c] as u32, offsets[c + 1].saturating_sub(1) as u32);
            let flags = if closed.get(c).copied().unwrap_or(false) { CLOSED } else { 0 };
            for s in offsets[c]..offsets[c + 1] {
                let b = beziers.segment(s).expect("segment in range");
                let points = std::array::from_fn(|i| b[i / 2][i % 2]);
                segments.push(GpuSegment { points, curve: c as u32, first, last, flags });
            }
        }
        let groups = dispatch_size(n, 1);
        let params = StrokeParams {
            h: constants[0],
            wang_scale: constants[1],
            cos_half_turn: constants[2],
            round_step: constants[3],
            join_sine: constants[4],
            miter_limit: stroke.miter_limit,
            join: match stroke.join {
                LineJoin::Miter => 0,
                LineJoin::Bevel => 1,
                LineJoin::Round => 2,
            },
            start_cap: cap_code(stroke.start_cap),
            end_cap: cap_code(stroke.end_cap),
            segments: n as u32,
            index_table: index_table as u32,
            groups_x: groups[0],
            vertex_capacity: output.vertex_capacity(),
            index_capacity: output.index_capacity(),
            _pad: [0; 2],
        };
        let scan = ScanParams { n: n as u32, tile_base: 0, _pad: [0; 2] };

        scoped(device, Probe::Always, || {
            use wgpu::BufferUsages as U;
            let buffer = |label, size: u64, usage| {
                device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some(label),
                    size: size.max(16),
                    usage,
                    mapped_at_creation: false,
                })
            };
            let uniforms = buffer("cardinal-tess stroke params", 256 + 16, U::UNIFORM | U::COPY_DST);
            // At least one segment's bytes: the binding of an empty batch holds one struct.
            let segment_bytes = (n.max(1)) * size_of::<GpuSegment>() as u64;
            let segment_buffer = buffer("cardinal-tess stroke segments", segment_bytes, U::STORAGE | U::COPY_DST);
            let offset_buffer =
                buffer("cardinal-tess stroke offsets", (index_table + n + 1) * 4, U::STORAGE | U::COPY_DST);
            let sums = buffer("cardinal-tess stroke tile sums", tiles * 4, U::STORAGE);
            queue.write_buffer(&uniforms, 0, bytemuck::bytes_of(&params));
            queue.write_buffer(&uniforms, 256, bytemuck::bytes_of(&scan));
            queue.write_buffer(&segment_buffer, 0, bytemuck::cast_slice(&segments));
            // The totals of an empty batch (the scan writes them otherwise).
            queue.write_buffer(&offset_buffer, 0, &0u32.to_le_bytes());
            queue.write_buffer(&offset_buffer, index_table * 4, &0u32.to_le_bytes());

            let offset_bytes = (index_table + n + 1) * 4;
            let params_bytes = size_of::<StrokeParams>() as u64;
            let main = bind_group(
                device,
                "cardinal-tess stroke",
                &self.layout,
                &[
                    (&uniforms, 0, params_bytes),
                    (&segment_buffer, 0, segment_bytes),
                    (&offset_buffer, 0, offset_bytes),
                    (&output.vertices, 0, output.vertices.size()),
                    (&output.indices, 0, output.indices.size()),
                ],
            );
            let finish = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("cardinal-tess stroke finish"),
                layout: &self.finish_layout,
                entries: &[
                    binding(0, &uniforms, 0, params_bytes),
                    binding(1, &segment_buffer, 0, segment_bytes),
                    binding(2, &offset_buffer, 0, offset_bytes),
                    binding(5, &output.draw, 0, DRAW_BYTES),
                ],
            });
            let scan_group = |table: u64| {
                bind_group(
                    device,
                    "cardinal-tess stroke scan",
                    &self.scan_layout,
                    &[(&uniforms, 256, 16), (&offset_buffer, table * 4, table_bytes), (&sums, 0, tiles * 4)],
                )
            };
            let scans = [scan_group(0), scan_group(index_table)];
            Ok(PreparedStroke {
                pipelines: [
                    self.count.clone(),
                    self.reduce_tiles.clone(),
                    self.scan_tile_sums.clone(),
                    self.add_tile_sums.clone(),
                    self.write.clone(),
                    self.finish.clone(),
                ],
                main,
                finish,
                scans,
                groups,
                tiles: tiles as u32,
                segments: n as u32,
                _buffers: [uniforms, segment_buffer, offset_buffer, sums],
            })
        })
    }
}

fn binding(binding: u32, buffer: &wgpu::Buffer, offset: u64, size: u64) -> wgpu::BindGroupEntry<'_> {
    wgpu::BindGroupEntry {
        binding,
        resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
            buffer,
            offset,
            size: wgpu::BufferSize::new(size),
        }),
    }
}

fn cap_code(cap: LineCap) -> u32 {
    match cap {
        LineCap::Butt => 0,
        LineCap::Square => 1,
        LineCap::Round => 2,
    }
}

impl PreparedStroke {
    /// Records the stroke passes into `encoder` (one compute pass); submitting is the caller's.
    pub fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("cardinal-tess stroke"),
            timestamp_writes: None,
        });
        self.record_in_pass(&mut pass);
    }

    /// Records the stroke's dispatches into a compute pass the caller has open (sharing it
    /// with other work); it leaves the pass's pipeline and bind group 0 changed.
    pub fn record_in_pass(&self, pass: &mut wgpu::ComputePass<'_>) {
        let [count, reduce, scan_sums, add, write, finish] = &self.pipelines;
        if self.segments > 0 {
            let [x, _, z] = self.groups;
            pass.set_pipeline(count);
            pass.set_bind_group(0, &self.main, &[]);
            pass.dispatch_workgroups(x, 1, z);
            // The scan of one table runs whole before the next reuses the tile sums.
            for group in &self.scans {
                pass.set_bind_group(0, group, &[]);
                pass.set_pipeline(reduce);
                pass.dispatch_workgroups(self.tiles, 1, 1);
                pass.set_pipeline(scan_sums);
                pass.dispatch_workgroups(1, 1, 1);
                pass.set_pipeline(add);
                pass.dispatch_workgroups(self.tiles, 1, 1);
            }
            pass.set_pipeline(write);
            pass.set_bind_group(0, &self.main, &[]);
            pass.dispatch_workgroups(x, 1, z);
        }
        pass.set_pipeline(finish);
        pass.set_bind_group(0, &self.finish, &[]);
        pass.dispatch_workgroups(1, 1, 1);
    }

    /// Segments in the batch.
    pub fn segment_count(&self) -> u32 {
        self.segments
    }
}
