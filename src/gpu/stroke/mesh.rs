//! The stroke mesh made on the GPU: a [`PreparedStroke`] holds a batch of cubic Bézier segments
//! and [`PreparedStroke::record`] writes their stroke into a [`GpuStrokeMesh`] inside the caller's
//! encoder, with no submit, poll or readback.
//!
//! Where the Béziers come from:
//! - the engine, [`Tessellator::prepare_stroke`](crate::gpu::Tessellator::prepare_stroke): from
//!   the control points, on the GPU at each record (shaders/stroke/controls.wgsl, one segment per
//!   invocation, in f32; see `gpu::stroke::engine`), so moving points only writes them;
//! - [`GpuStroker::prepare`]: the caller's own Béziers (such as [`crate::bezier::to_bezier`]'s,
//!   or ones mapped to pixels), uploaded once.
//!
//! Then one compute pass, one Bézier segment per invocation (shaders/stroke/mesh.wgsl):
//! 1. `count_stroke`: each segment's vertex and index counts;
//! 2. the scan of both (shaders/shared/scan.wgsl, reduce-then-scan) into offsets;
//! 3. `write_stroke`: each segment's block, in the CPU mesh's order: the join before it, its
//!    ribbon (two vertices per sample, halved like the CPU's), and for a curve's last stroked
//!    segment its closing join or both caps;
//! 4. `finish_stroke`: the status and `DrawIndexedIndirectArgs` over the whole curves that fit.
//!
//! The walk mirrors [`crate::stroke::Stroker`] operation for operation with the same f32
//! constants, so the mesh is the CPU's ([`crate::stroke::stroke_beziers`]) vertex for vertex:
//! every join, cap, cusp and closed-curve rule. Sample counts can differ only where a tangent
//! test lands within f32 noise of its threshold (the GPU's sqrt, atan2, sin and cos are not the
//! CPU's bit for bit, nor its f32 Béziers the CPU's f64 ones rounded); tests/gpu_stroke.rs checks
//! exact counts on its curves.
//!
//! Limits: the segments (48 bytes each), the window points, the offsets (two tables of one u32
//! per segment) and the output each bind whole, so each must fit one storage binding; at most
//! 65535 scan tiles of 1024 segments. One invocation walks a whole segment, and lavapipe leaves
//! an invocation's loops after 65535 iterations: a segment of more than some 30 000 vertices is
//! then cut short, which the pass detects and reports as `vertices_needed == u32::MAX` (its curve
//! and the later ones not drawn) rather than draw a short mesh.

use crate::bezier::Beziers;
use crate::error::{Error, Result};
use crate::gpu::device::chunks::dispatch_size;
use crate::gpu::device::errors::{Probe, scoped};
use crate::gpu::device::grow_buffer::GrowBuffer;
use crate::gpu::device::mesh_buffers::{DRAW_BYTES, MeshBuffers, mesh_product_methods};
use crate::gpu::device::readback::read_prefix;
use crate::gpu::points::adaptive_pipelines::SCAN_SOURCE;
use crate::gpu::points::pipeline::{
    READ, READ_WRITE, UNIFORM, bind_group, compute_pipeline, entry, pipeline_layout, wgsl_module,
};
use crate::gpu::stroke::engine::ControlTopology;
use crate::gpu::stroke::output::GpuStrokeMesh;
use crate::gpu::stroke::types::{ControlParams, SEGMENT_CLOSED, StrokeParams, StrokeSegment};
use crate::gpu::tessellator::Tessellator;
use crate::gpu_types::{MAX_SCAN_TILES, SCAN_TILE, ScanParams};
pub use crate::shaders::{STROKE_CONTROLS_SOURCE, STROKE_SOURCE};
use crate::spline::{Dims, TessellateOptions};
use crate::stroke::{LineCap, LineJoin, StrokeOptions, Stroker};

/// Where the uniforms sit in the params buffer: 256 bytes apart, a multiple of every device's
/// uniform offset alignment.
const SCAN_PARAMS_AT: u64 = 256;
const CONTROL_PARAMS_AT: u64 = 512;
const UNIFORM_BYTES: u64 = CONTROL_PARAMS_AT + size_of::<ControlParams>() as u64;

/// The pipelines, in the order a record runs them.
const CONTROLS: usize = 0;
const COUNT: usize = 1;
const REDUCE: usize = 2;
const SCAN_SUMS: usize = 3;
const ADD: usize = 4;
const WRITE: usize = 5;
const FINISH: usize = 6;

/// The stroke pipelines, compiled once per device. The engine keeps one
/// ([`Tessellator::prepare_stroke`](crate::gpu::Tessellator::prepare_stroke)); make one yourself
/// to stroke Béziers of your own ([`GpuStroker::prepare`]).
#[derive(Debug)]
pub struct GpuStroker {
    layout: wgpu::BindGroupLayout,
    finish_layout: wgpu::BindGroupLayout,
    scan_layout: wgpu::BindGroupLayout,
    controls_layout: wgpu::BindGroupLayout,
    pipelines: [wgpu::ComputePipeline; 7],
}

/// A prepared stroke batch: its buffers and bind groups, bound to one [`GpuStrokeMesh`];
/// [`PreparedStroke::record`] runs it.
#[derive(Debug)]
pub struct PreparedStroke {
    pipelines: [wgpu::ComputePipeline; 7],
    /// The engine that made it from control points (`None`: Béziers of the caller's).
    pub(super) engine: Option<Tessellator>,
    pub(super) buffers: StrokeBuffers,
    buffers_created: u64,
    /// `None` until a rebuild completes (records refuse it).
    bound: Option<Bound>,
    /// Made by the engine from control points: their topology, for moving them.
    pub(super) controls: Option<ControlTopology>,
}

/// The buffers a prepared stroke keeps between updates (they grow and never shrink).
#[derive(Debug)]
pub(super) struct StrokeBuffers {
    uniforms: GrowBuffer,
    segments: GrowBuffer,
    offsets: GrowBuffer,
    sums: GrowBuffer,
    /// The window points (engine strokes only).
    pub(super) points: GrowBuffer,
}

/// What a record dispatches, over the buffers of one topology and one output.
#[derive(Debug)]
struct Bound {
    controls: Option<wgpu::BindGroup>,
    main: wgpu::BindGroup,
    finish: wgpu::BindGroup,
    scans: [wgpu::BindGroup; 2],
    groups: [u32; 3],
    tiles: u32,
    segments: u32,
    /// Where the index counts start in the offsets, in u32s.
    index_table: u64,
    /// The output bound (its buffers shared).
    output: MeshBuffers,
}

impl GpuStroker {
    /// Compiles the stroke, control-point and scan pipelines on `device`.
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
            let controls_layout = layout(
                "cardinal-tess stroke controls layout",
                &[entry(0, UNIFORM), entry(1, READ), entry(2, READ_WRITE)],
            );
            let stroke_module = wgsl_module(device, "cardinal-tess stroke shader", STROKE_SOURCE);
            let scan_module = wgsl_module(device, "cardinal-tess stroke scan shader", SCAN_SOURCE);
            let controls_module = wgsl_module(device, "cardinal-tess stroke controls shader", STROKE_CONTROLS_SOURCE);
            let pipeline = |layout: &wgpu::BindGroupLayout, module: &wgpu::ShaderModule, entry_point: &str| {
                let pipeline_layout = pipeline_layout(device, "cardinal-tess stroke pipeline layout", &[Some(layout)]);
                compute_pipeline(device, &pipeline_layout, module, entry_point, &[])
            };
            Ok(GpuStroker {
                pipelines: [
                    pipeline(&controls_layout, &controls_module, "stroke_controls"),
                    pipeline(&main_layout, &stroke_module, "count_stroke"),
                    pipeline(&scan_layout, &scan_module, "reduce_tiles"),
                    pipeline(&scan_layout, &scan_module, "scan_tile_sums"),
                    pipeline(&scan_layout, &scan_module, "add_tile_sums"),
                    pipeline(&main_layout, &stroke_module, "write_stroke"),
                    pipeline(&finish_layout, &stroke_module, "finish_stroke"),
                ],
                layout: main_layout,
                finish_layout,
                scan_layout,
                controls_layout,
            })
        })
    }

    /// Prepares the stroke of 2D `beziers` (`closed[c]`: curve `c` is closed, as for
    /// [`crate::stroke::stroke_beziers`]) into `output`, uploading through `queue`. For strokes
    /// of control points, [`Tessellator::prepare_stroke`](crate::gpu::Tessellator::prepare_stroke)
    /// makes the Béziers on the GPU and moves them cheaply.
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
        stroke.validate()?;
        crate::stroke::check_closed_flags(beziers, closed)?;
        let offsets = beziers.curve_segments();
        let segments = segment_topology(
            offsets,
            |c| closed[c],
            |s| {
                let b = beziers.segment(s).expect("segment in range");
                std::array::from_fn(|i| b[i / 2][i % 2])
            },
        );
        let mut prepared = self.empty(None);
        self.rebuild(device, queue, &mut prepared, &segments, None, output)?;
        prepared.write_params(queue, stroke, None)?;
        Ok(prepared)
    }

    /// A stroke with no topology yet.
    pub(crate) fn empty(&self, engine: Option<Tessellator>) -> PreparedStroke {
        use wgpu::BufferUsages as U;
        PreparedStroke {
            pipelines: self.pipelines.clone(),
            engine,
            buffers: StrokeBuffers {
                uniforms: GrowBuffer::new("cardinal-tess stroke params", U::UNIFORM | U::COPY_DST),
                segments: GrowBuffer::new("cardinal-tess stroke segments", U::STORAGE | U::COPY_DST | U::COPY_SRC),
                offsets: GrowBuffer::new("cardinal-tess stroke offsets", U::STORAGE | U::COPY_DST),
                sums: GrowBuffer::new("cardinal-tess stroke tile sums", U::STORAGE),
                points: GrowBuffer::new("cardinal-tess stroke window points", U::STORAGE | U::COPY_DST),
            },
            buffers_created: 0,
            bound: None,
            controls: None,
        }
    }

    /// Uploads a new topology: `segments` (their Béziers, or zeros that the controls pass
    /// fills from `window_points` window points), sized buffers (grown only when too small) and
    /// every bind group over them and `output`. Parameters are the caller's to write next.
    pub(super) fn rebuild(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        prepared: &mut PreparedStroke,
        segments: &[StrokeSegment],
        window_points: Option<usize>,
        output: &GpuStrokeMesh,
    ) -> Result<()> {
        let limits = device.limits();
        let max = limits.max_storage_buffer_binding_size;
        let too_large =
            |what, bytes: u64| if bytes > max { Err(Error::StrokeTooLarge { what, bytes, max }) } else { Ok(()) };
        let n = segments.len() as u64;
        // At least one segment's bytes: the binding of an empty batch holds one struct.
        let segment_bytes = n.max(1) * size_of::<StrokeSegment>() as u64;
        too_large("segments", segment_bytes)?;
        let point_bytes = window_points.map(|w| (w.max(2) * 2 * 4) as u64);
        too_large("window points", point_bytes.unwrap_or(0))?;
        let tiles = n.div_ceil(u64::from(SCAN_TILE)).max(1);
        if tiles > u64::from(MAX_SCAN_TILES) {
            return Err(Error::StrokeTooLarge {
                what: "segments",
                bytes: n * 4,
                max: u64::from(MAX_SCAN_TILES) * 4096,
            });
        }
        // Two tables of n + 1 counts, the second at a storage offset boundary.
        let align = u64::from(limits.min_storage_buffer_offset_alignment) / 4;
        let index_table = (n + 1).next_multiple_of(align.max(1));
        let offset_bytes = (index_table + n + 1) * 4;
        too_large("offsets", offset_bytes)?;

        // Until the rebuild completes the stroke records nothing.
        prepared.bound = None;
        prepared.pipelines = self.pipelines.clone();
        let bound = scoped(device, Probe::Always, || {
            let (b, created) = (&mut prepared.buffers, &mut prepared.buffers_created);
            b.uniforms.ensure(device, UNIFORM_BYTES, created)?;
            b.segments.ensure(device, segment_bytes, created)?;
            b.offsets.ensure(device, offset_bytes, created)?;
            b.sums.ensure(device, tiles * 4, created)?;
            if let Some(bytes) = point_bytes {
                b.points.ensure(device, bytes, created)?;
            }
            queue.write_buffer(b.segments.get(), 0, bytemuck::cast_slice(segments));
            // The totals of an empty batch (the scan writes them otherwise).
            queue.write_buffer(b.offsets.get(), 0, &0u32.to_le_bytes());
            queue.write_buffer(b.offsets.get(), index_table * 4, &0u32.to_le_bytes());
            let scan = ScanParams { n: n as u32, tile_base: 0, _pad: [0; 2] };
            queue.write_buffer(b.uniforms.get(), SCAN_PARAMS_AT, bytemuck::bytes_of(&scan));

            let table_bytes = (n + 1) * 4;
            let scan_group = |table: u64| {
                let entries = [
                    (b.uniforms.get(), SCAN_PARAMS_AT, 16),
                    (b.offsets.get(), table * 4, table_bytes),
                    (b.sums.get(), 0, tiles * 4),
                ];
                bind_group(device, "cardinal-tess stroke scan", &self.scan_layout, &entries)
            };
            let controls = point_bytes.map(|bytes| {
                let entries = [
                    (b.uniforms.get(), CONTROL_PARAMS_AT, size_of::<ControlParams>() as u64),
                    (b.points.get(), 0, bytes),
                    (b.segments.get(), 0, segment_bytes),
                ];
                bind_group(device, "cardinal-tess stroke controls", &self.controls_layout, &entries)
            });
            let [main, finish] = self.output_groups(device, b, n, index_table, output);
            Ok(Bound {
                controls,
                main,
                finish,
                scans: [scan_group(0), scan_group(index_table)],
                groups: dispatch_size(n, 1),
                tiles: tiles as u32,
                segments: n as u32,
                index_table,
                output: output.buffers.clone(),
            })
        })?;
        prepared.bound = Some(bound);
        Ok(())
    }

    /// Binds `prepared` (as prepared) to `output` when it is another output than its own:
    /// two bind groups, no buffer. Its parameters are the caller's to write next.
    pub(super) fn bind_output(
        &self,
        device: &wgpu::Device,
        prepared: &mut PreparedStroke,
        output: &GpuStrokeMesh,
    ) -> Result<()> {
        let Some(bound) = prepared.bound.as_mut() else { return Err(NEVER_PREPARED) };
        if bound.output.draw == output.buffers.draw {
            return Ok(());
        }
        let (n, index_table, buffers) = (u64::from(bound.segments), bound.index_table, &prepared.buffers);
        let [main, finish] =
            scoped(device, Probe::Always, || Ok(self.output_groups(device, buffers, n, index_table, output)))?;
        prepared.pipelines = self.pipelines.clone();
        bound.main = main;
        bound.finish = finish;
        bound.output = output.buffers.clone();
        Ok(())
    }

    /// The count/write and finish bind groups over the batch's buffers and `output`.
    fn output_groups(
        &self,
        device: &wgpu::Device,
        b: &StrokeBuffers,
        n: u64,
        index_table: u64,
        output: &GpuStrokeMesh,
    ) -> [wgpu::BindGroup; 2] {
        let params_bytes = size_of::<StrokeParams>() as u64;
        let segment_bytes = n.max(1) * size_of::<StrokeSegment>() as u64;
        let offset_bytes = (index_table + n + 1) * 4;
        let main = bind_group(
            device,
            "cardinal-tess stroke",
            &self.layout,
            &[
                (b.uniforms.get(), 0, params_bytes),
                (b.segments.get(), 0, segment_bytes),
                (b.offsets.get(), 0, offset_bytes),
                output.buffers.vertex_binding(),
                output.buffers.index_binding(),
            ],
        );
        // Bindings 0, 1, 2 and 5: not bind_group's consecutive numbers.
        let finish = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("cardinal-tess stroke finish"),
            layout: &self.finish_layout,
            entries: &[
                binding(0, b.uniforms.get(), 0, params_bytes),
                binding(1, b.segments.get(), 0, segment_bytes),
                binding(2, b.offsets.get(), 0, offset_bytes),
                binding(5, &output.buffers.draw, 0, DRAW_BYTES),
            ],
        });
        [main, finish]
    }
}

/// What a record or move of a stroke that is not ready says.
pub(super) const NEVER_PREPARED: Error =
    Error::OutputMismatch("the stroke was never prepared, or its last rebuild failed");

/// The segments of curves with segment offsets `offsets` (curve `c` owns
/// `offsets[c]..offsets[c + 1]`), `closed(c)` saying which are closed, each with the points
/// `points(s)` (B0..B3 as (x, y) pairs).
pub(super) fn segment_topology(
    offsets: &[usize],
    closed: impl Fn(usize) -> bool,
    points: impl Fn(usize) -> [f32; 8],
) -> Vec<StrokeSegment> {
    let mut segments = Vec::with_capacity(offsets.last().copied().unwrap_or(0));
    for c in 0..offsets.len().saturating_sub(1) {
        let (first, last) = (offsets[c] as u32, offsets[c + 1].saturating_sub(1) as u32);
        let flags = if closed(c) { SEGMENT_CLOSED } else { 0 };
        segments.extend((offsets[c]..offsets[c + 1]).map(|s| StrokeSegment {
            points: points(s),
            curve: c as u32,
            first,
            last,
            flags,
        }));
    }
    segments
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
    /// Writes the stroke's parameters for `stroke` and, for an engine stroke, the spline shape
    /// of `options` (tension and alpha): one queue write each, no GPU object.
    pub(super) fn write_params(
        &self,
        queue: &wgpu::Queue,
        stroke: &StrokeOptions,
        options: Option<&TessellateOptions>,
    ) -> Result<()> {
        let bound = self.bound.as_ref().ok_or(NEVER_PREPARED)?;
        let constants = Stroker::new(stroke)?.constants();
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
            segments: bound.segments,
            index_table: bound.index_table as u32,
            groups_x: bound.groups[0],
            vertex_capacity: bound.output.vertex_capacity,
            index_capacity: bound.output.index_capacity,
            _pad: [0; 2],
        };
        let uniforms = self.buffers.uniforms.get();
        queue.write_buffer(uniforms, 0, bytemuck::bytes_of(&params));
        if let Some(options) = options {
            let shape = ControlParams {
                tension: options.tension,
                alpha: options.alpha,
                segments: bound.segments,
                groups_x: bound.groups[0],
            };
            queue.write_buffer(uniforms, CONTROL_PARAMS_AT, bytemuck::bytes_of(&shape));
        }
        Ok(())
    }

    /// Records the stroke passes into `encoder` (one compute pass); submitting is the caller's.
    /// Only records: no submit, poll or queue write. An error only when the stroke is not
    /// ready (never prepared, or its last rebuild failed).
    pub fn record(&self, encoder: &mut wgpu::CommandEncoder) -> Result<()> {
        let bound = self.bound.as_ref().ok_or(NEVER_PREPARED)?;
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("cardinal-tess stroke"),
            timestamp_writes: None,
        });
        self.record_bound(&mut pass, bound);
        Ok(())
    }

    /// Records the stroke's dispatches into a compute pass the caller has open (sharing it
    /// with other work); it leaves the pass's pipeline and bind group 0 changed.
    pub fn record_in_pass(&self, pass: &mut wgpu::ComputePass<'_>) -> Result<()> {
        let bound = self.bound.as_ref().ok_or(NEVER_PREPARED)?;
        self.record_bound(pass, bound);
        Ok(())
    }

    /// The output bound, once prepared.
    fn mesh(&self) -> Result<&MeshBuffers> {
        Ok(&self.bound.as_ref().ok_or(NEVER_PREPARED)?.output)
    }

    mesh_product_methods!(layout: "stroke");

    fn record_bound(&self, pass: &mut wgpu::ComputePass<'_>, bound: &Bound) {
        let p = &self.pipelines;
        if bound.segments > 0 {
            let [x, _, z] = bound.groups;
            // An engine stroke: the Béziers from the control points first.
            if let Some(controls) = &bound.controls {
                pass.set_pipeline(&p[CONTROLS]);
                pass.set_bind_group(0, controls, &[]);
                pass.dispatch_workgroups(x, 1, z);
            }
            pass.set_pipeline(&p[COUNT]);
            pass.set_bind_group(0, &bound.main, &[]);
            pass.dispatch_workgroups(x, 1, z);
            // The scan of one table runs whole before the next reuses the tile sums.
            for group in &bound.scans {
                pass.set_bind_group(0, group, &[]);
                pass.set_pipeline(&p[REDUCE]);
                pass.dispatch_workgroups(bound.tiles, 1, 1);
                pass.set_pipeline(&p[SCAN_SUMS]);
                pass.dispatch_workgroups(1, 1, 1);
                pass.set_pipeline(&p[ADD]);
                pass.dispatch_workgroups(bound.tiles, 1, 1);
            }
            pass.set_pipeline(&p[WRITE]);
            pass.set_bind_group(0, &bound.main, &[]);
            pass.dispatch_workgroups(x, 1, z);
        }
        pass.set_pipeline(&p[FINISH]);
        pass.set_bind_group(0, &bound.finish, &[]);
        pass.dispatch_workgroups(1, 1, 1);
    }

    /// Whether a rebuild completed (records run).
    pub(super) fn is_ready(&self) -> bool {
        self.bound.is_some()
    }

    /// Segments in the batch (0 while not ready).
    pub fn segment_count(&self) -> u32 {
        self.bound.as_ref().map_or(0, |b| b.segments)
    }

    /// GPU buffers created for this stroke so far (unchanged by updates that fit its buffers).
    pub fn buffers_created(&self) -> u64 {
        self.buffers_created
    }

    /// Whether the Béziers are made from control points on the GPU (the engine's strokes).
    pub fn is_from_control_points(&self) -> bool {
        self.controls.is_some()
    }

    /// The Béziers the last record stroked, B0..B3 per segment, read back (blocking): what the
    /// controls pass made, for tests.
    #[doc(hidden)]
    pub fn read_segments(&self, device: &wgpu::Device, queue: &wgpu::Queue) -> Result<Vec<[[f32; 2]; 4]>> {
        let n = u64::from(self.segment_count());
        let Some(buffer) = self.buffers.segments.buffer() else { return Ok(Vec::new()) };
        let segments: Vec<StrokeSegment> = read_prefix(device, queue, buffer, n * size_of::<StrokeSegment>() as u64)?;
        Ok(segments.iter().map(|s| std::array::from_fn(|b| [s.points[2 * b], s.points[2 * b + 1]])).collect())
    }
}
