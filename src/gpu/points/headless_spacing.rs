//! Spacing mode on the GPU, for the headless [`GpuTessellator`](super::GpuTessellator): two
//! passes of shaders/points/spacing.wgsl around the host's prefix sums, as [`crate::cpu::spacing`]'s
//! steps (see its module docs):
//!
//! 1. `arc_lengths`: every segment's L_i (and its panels), one per invocation, read back;
//! 2. on the host, [`layout_from_lengths`]: the CPU's own two-float prefix sums and
//!    `first_mark`, giving the layout and each segment's start_i and first mark;
//! 3. `spacing_points`: every output point, one per invocation: r = m D - start_i in two-float,
//!    u by Newton/bisection, then the point (and tangent) at u, read back with its u.
//!
//! Each pass runs in chunks whose bindings fit the device's storage binding size (and the cap of
//! `with_max_chunk_bytes`), each chunk's inputs written into buffers kept between chunks and
//! calls, and read back while the next one runs.

use bytemuck::{Pod, Zeroable};

use crate::cpu::spacing::{
    GAUSS_NODES, GAUSS_WEIGHTS, MAX_PANELS, MAX_STEPS, SegmentStart, TwoFloat, layout_from_lengths, refine_tolerance,
};
use crate::error::{Error, Result};
use crate::gpu::device::chunks::dispatch_size;
use crate::gpu::device::grow_buffer::GrowBuffer;
use crate::gpu::device::readback::map_and_wait;
use crate::gpu::points::headless_spacing_plan::{LENGTH_BYTES, RECORD_BYTES, point_chunks, segment_chunks};
use crate::gpu::points::pipeline::{READ, READ_WRITE, UNIFORM, bind_group, entry};
use crate::gpu_types::FLAG_TANGENTS;
use crate::layout::{Layout, fill_windows, window_starts};
pub use crate::shaders::SPACING_SOURCE;
use crate::spline::{CurveBatch, Dims, TessellateOptions};

/// The uniform of both passes. Keep in sync with `SpacingParams` in shaders/points/spacing.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct SpacingParams {
    /// The Gauss-Legendre nodes and weights, rounded to f32 here (as the CPU's `from_f64`), so
    /// no shader compiler rounds a literal its own way.
    pub nodes: [f32; 4],
    pub weights: [f32; 4],
    pub tension: f32,
    pub alpha: f32,
    pub spacing: f32,
    pub refine: f32,
    /// Invocations that run: segments (arc lengths) or output points.
    pub count: u32,
    pub groups_x: u32,
    /// The chunk's first window point.
    pub point_base: u32,
    /// The batch's output index of the chunk's first point.
    pub out_base: u32,
    pub record_count: u32,
    pub flags: u32,
    /// 0: the shader's barrier against reassociating the two-float sums.
    pub zero: u32,
    pub max_panels: u32,
    pub max_steps: u32,
    /// The embedding engine's passes: the u32 word of segment 0's spacing data in their
    /// segment-data binding (see `gpu::adaptive_spacing`); 0 here.
    pub info_base: u32,
    pub _pad: [u32; 2],
}

/// The points of a batch in spacing mode, as read back.
pub struct SpacedPoints {
    pub layout: Layout,
    pub positions: Vec<f32>,
    pub tangents: Option<Vec<f32>>,
    /// Every point's u.
    pub u: Vec<f32>,
    /// The arc length at the end of the last curve (where a following piece starts).
    pub end: TwoFloat,
}

/// The passes' pipelines (per dimension) and the buffers they reuse.
#[derive(Debug)]
pub struct SpacingEngine {
    group_layout: wgpu::BindGroupLayout,
    pipeline_layout: wgpu::PipelineLayout,
    module: wgpu::ShaderModule,
    /// `arc_lengths` and `spacing_points` per dimension (2, 3, 4), compiled with its first batch.
    pipelines: [Option<[wgpu::ComputePipeline; 2]>; 3],
    params: wgpu::Buffer,
    points: GrowBuffer,
    records: GrowBuffer,
    out: GrowBuffer,
    tangents: GrowBuffer,
    /// One per chunk in flight.
    staging: [GrowBuffer; 2],
    /// Bound as the tangents when none are written.
    no_tangents: wgpu::Buffer,
    /// The most bytes of one binding: the device's limit, or less (`with_max_chunk_bytes`).
    cap: u64,
    created: u64,
}

/// One chunk of a pass: what its inputs hold, and what comes back.
struct Job {
    windows: Vec<f32>,
    records: Vec<u32>,
    params: SpacingParams,
    /// Bytes of its outputs, and of its tangents (0 without).
    out_bytes: u64,
    tangent_bytes: u64,
}

/// A submitted chunk: its staging slot and its bytes.
struct Flight {
    slot: usize,
    out_bytes: u64,
    tangent_bytes: u64,
    index: usize,
}

impl SpacingEngine {
    /// Compiles the passes on `device`; bindings are capped at `max_chunk_bytes` below its limits.
    pub fn new(device: &wgpu::Device, max_chunk_bytes: u64) -> Self {
        let group_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("cardinal-tess spacing bind group layout"),
            entries: &[entry(0, UNIFORM), entry(1, READ), entry(2, READ), entry(3, READ_WRITE), entry(4, READ_WRITE)],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("cardinal-tess spacing layout"),
            bind_group_layouts: &[Some(&group_layout)],
            immediate_size: 0,
        });
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("cardinal-tess spacing shader"),
            source: wgpu::ShaderSource::Wgsl(SPACING_SOURCE.into()),
        });
        let buffer = |label, size, usage| {
            device.create_buffer(&wgpu::BufferDescriptor { label: Some(label), size, usage, mapped_at_creation: false })
        };
        use wgpu::BufferUsages as U;
        let params =
            buffer("cardinal-tess spacing params", size_of::<SpacingParams>() as u64, U::UNIFORM | U::COPY_DST);
        let limits = device.limits();
        let max_binding = limits.max_storage_buffer_binding_size.min(limits.max_buffer_size).min(u64::from(u32::MAX));
        SpacingEngine {
            group_layout,
            pipeline_layout,
            module,
            pipelines: [None, None, None],
            params,
            points: GrowBuffer::new("cardinal-tess spacing points", U::STORAGE | U::COPY_DST),
            records: GrowBuffer::new("cardinal-tess spacing records", U::STORAGE | U::COPY_DST),
            out: GrowBuffer::new("cardinal-tess spacing output", U::STORAGE | U::COPY_SRC),
            tangents: GrowBuffer::new("cardinal-tess spacing tangents", U::STORAGE | U::COPY_SRC),
            staging: [0, 1].map(|_| GrowBuffer::new("cardinal-tess spacing readback", U::MAP_READ | U::COPY_DST)),
            no_tangents: buffer("cardinal-tess spacing no tangents", 16, U::STORAGE),
            cap: (max_binding.min(max_chunk_bytes) / 4 * 4).max(4),
            created: 0,
        }
    }

    /// `arc_lengths` and `spacing_points` for `dims`, compiled on first use.
    fn pipelines(&mut self, device: &wgpu::Device, dims: Dims) -> [wgpu::ComputePipeline; 2] {
        let (layout, module) = (&self.pipeline_layout, &self.module);
        self.pipelines[dims.count() - 2]
            .get_or_insert_with(|| {
                ["arc_lengths", "spacing_points"].map(|entry_point| {
                    device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                        label: Some(&format!("cardinal-tess {entry_point} {}D", dims.count())),
                        layout: Some(layout),
                        module,
                        entry_point: Some(entry_point),
                        compilation_options: wgpu::PipelineCompilationOptions {
                            constants: &[("DIMS", dims.count() as f64)],
                            ..Default::default()
                        },
                        cache: None,
                    })
                })
            })
            .clone()
    }

    /// Spacing mode's points of `batch` (not empty of segments), the first curve starting at arc
    /// length `start`.
    pub fn run(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        batch: &CurveBatch,
        options: &TessellateOptions,
        start: Option<TwoFloat>,
    ) -> Result<SpacedPoints> {
        let (lengths, log2) = self.lengths(device, queue, batch, options)?;
        let (layout, starts, end) = layout_from_lengths(batch, options, &lengths, start)?;
        let d = batch.dims().count();
        let points = layout.point_count();
        let mut positions = vec![0.0f32; points * d];
        let mut tangents = options.tangents.then(|| vec![0.0f32; points * d]);
        let mut u = vec![0.0f32; points];
        self.points(device, queue, batch, options, (&layout, &starts, &log2), |out, words, tangent_words| {
            let n = out.len();
            positions[out.start * d..out.end * d].copy_from_slice(bytemuck::cast_slice(&words[..n * d * 4]));
            u[out.clone()].copy_from_slice(bytemuck::cast_slice(&words[n * d * 4..n * (d + 1) * 4]));
            if let (Some(t), Some(words)) = (tangents.as_mut(), tangent_words) {
                t[out.start * d..out.end * d].copy_from_slice(bytemuck::cast_slice(words));
            }
        })?;
        Ok(SpacedPoints { layout, positions, tangents, u, end })
    }

    /// Step 1 on the GPU: every segment's L_i and the log2 of its panels, curve after curve.
    fn lengths(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        batch: &CurveBatch,
        options: &TessellateOptions,
    ) -> Result<(Vec<f32>, Vec<u32>)> {
        let d = batch.dims().count();
        let starts = window_starts(batch.offsets(), batch.ends());
        // The records hold u32 window indices (the layout refuses the same batch later).
        let window_points = *starts.last().unwrap_or(&0) as u64;
        if window_points > u64::from(u32::MAX) {
            return Err(Error::BatchTooLarge { points: window_points, max: u64::from(u32::MAX) });
        }
        let mut first_points = Vec::new();
        for (c, &ends) in batch.ends().iter().enumerate() {
            let k = ends.segments(batch.offsets()[c + 1] - batch.offsets()[c]);
            first_points.extend((0..k).map(|i| (starts[c] + i) as u32));
        }
        let chunks = segment_chunks(&first_points, d, self.cap);
        let (mut lengths, mut log2) = (vec![0.0f32; first_points.len()], vec![0u32; first_points.len()]);
        let windows = (batch.coords(), batch.offsets(), batch.ends(), starts.as_slice());
        let job = |i: usize| {
            let segments = chunks[i].clone();
            let points = first_points[segments.start] as usize..first_points[segments.end - 1] as usize + 4;
            let n = segments.len() as u32;
            let params = SpacingParams { count: n, point_base: points.start as u32, ..base_params(options, n) };
            Job {
                windows: chunk_windows(windows, d, points),
                records: first_points[segments].to_vec(),
                params,
                out_bytes: u64::from(n) * LENGTH_BYTES,
                tangent_bytes: 0,
            }
        };
        let [pipeline, _] = self.pipelines(device, batch.dims());
        self.run_chunks(device, queue, &pipeline, chunks.len(), job, |i, words, _| {
            let words: &[u32] = bytemuck::cast_slice(words);
            for (g, pair) in chunks[i].clone().zip(words.chunks_exact(2)) {
                lengths[g] = f32::from_bits(pair[0]);
                log2[g] = pair[1];
            }
        })?;
        Ok((lengths, log2))
    }

    /// Step 4 on the GPU over `layout`'s points; `take` gets each chunk's output range, its
    /// positions then u (as bytes), and its tangents.
    fn points(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        batch: &CurveBatch,
        options: &TessellateOptions,
        (layout, starts, log2): (&Layout, &[SegmentStart], &[u32]),
        mut take: impl FnMut(std::ops::Range<usize>, &[u8], Option<&[u8]>),
    ) -> Result<()> {
        let d = batch.dims().count();
        let records = layout.segments();
        let chunks = point_chunks(records, d, self.cap);
        let window_starts = window_starts(batch.offsets(), batch.ends());
        let windows = (batch.coords(), batch.offsets(), batch.ends(), window_starts.as_slice());
        let job = |i: usize| {
            let chunk = &chunks[i];
            let mut words = Vec::with_capacity(chunk.segments.len() * 8);
            for g in chunk.segments.clone() {
                let (r, s) = (&records[g], &starts[g]);
                let (hi, lo) = (s.start.hi.to_bits(), s.start.lo.to_bits());
                words.extend_from_slice(&[r.first_point, r.out_offset, s.marks, s.first_mark, hi, lo, log2[g], 0]);
            }
            let n = chunk.out.len() as u32;
            let params = SpacingParams {
                point_base: chunk.points.start as u32,
                out_base: chunk.out.start as u32,
                record_count: chunk.segments.len() as u32,
                flags: if options.tangents { FLAG_TANGENTS } else { 0 },
                ..base_params(options, n)
            };
            let point_bytes = u64::from(n) * (d * 4) as u64;
            Job {
                windows: chunk_windows(windows, d, chunk.points.clone()),
                records: words,
                params,
                out_bytes: point_bytes + u64::from(n) * 4,
                tangent_bytes: if options.tangents { point_bytes } else { 0 },
            }
        };
        debug_assert!(chunks.iter().all(|c| c.segments.len() as u64 * RECORD_BYTES <= self.cap.max(RECORD_BYTES)));
        let [_, pipeline] = self.pipelines(device, batch.dims());
        self.run_chunks(device, queue, &pipeline, chunks.len(), job, |i, words, tangents| {
            take(chunks[i].out.clone(), words, tangents)
        })
    }

    /// Runs `count` chunks of `pipeline`, `job` making each one's inputs, and hands each one's
    /// outputs to `take` in order: chunk i + 1 is submitted before chunk i is read back.
    fn run_chunks(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        pipeline: &wgpu::ComputePipeline,
        count: usize,
        job: impl Fn(usize) -> Job,
        mut take: impl FnMut(usize, &[u8], Option<&[u8]>),
    ) -> Result<()> {
        let mut in_flight: Option<Flight> = None;
        for i in 0..count {
            let flight = self.submit(device, queue, pipeline, i, job(i))?;
            if let Some(done) = in_flight.replace(flight) {
                self.read(device, done, &mut take)?;
            }
        }
        if let Some(done) = in_flight {
            self.read(device, done, &mut take)?;
        }
        Ok(())
    }

    /// Writes chunk `index`'s inputs, records its dispatch and the copy of its outputs into a
    /// staging slot, and submits. The inputs and outputs are reused by the next chunk: the
    /// queue runs its writes and work after this chunk's.
    fn submit(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        pipeline: &wgpu::ComputePipeline,
        index: usize,
        job: Job,
    ) -> Result<Flight> {
        let window_bytes = (job.windows.len() * 4) as u64;
        let record_bytes = (job.records.len() * 4) as u64;
        let created = &mut self.created;
        self.points.ensure(device, window_bytes, created)?;
        self.records.ensure(device, record_bytes, created)?;
        self.out.ensure(device, job.out_bytes, created)?;
        let tangent_offset = job.out_bytes.next_multiple_of(wgpu::COPY_BUFFER_ALIGNMENT);
        let slot = index % 2;
        self.staging[slot].ensure(device, tangent_offset + job.tangent_bytes, created)?;
        let (tangents, tangents_size) = if job.tangent_bytes > 0 {
            self.tangents.ensure(device, job.tangent_bytes, created)?;
            (self.tangents.get(), job.tangent_bytes)
        } else {
            (&self.no_tangents, 16)
        };
        queue.write_buffer(self.points.get(), 0, bytemuck::cast_slice(&job.windows));
        queue.write_buffer(self.records.get(), 0, bytemuck::cast_slice(&job.records));
        let [x, _, z] = dispatch_size(u64::from(job.params.count), 1);
        let params = SpacingParams { groups_x: x, ..job.params };
        queue.write_buffer(&self.params, 0, bytemuck::bytes_of(&params));
        let entries = [
            (&self.params, 0, size_of::<SpacingParams>() as u64),
            (self.points.get(), 0, window_bytes),
            (self.records.get(), 0, record_bytes),
            (self.out.get(), 0, job.out_bytes),
            (tangents, 0, tangents_size),
        ];
        let group = bind_group(device, "cardinal-tess spacing chunk", &self.group_layout, &entries);
        let mut encoder =
            device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("cardinal-tess spacing") });
        {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor::default());
            pass.set_pipeline(pipeline);
            pass.set_bind_group(0, &group, &[]);
            pass.dispatch_workgroups(x, z, 1);
        }
        let staging = self.staging[slot].get();
        encoder.copy_buffer_to_buffer(self.out.get(), 0, staging, 0, job.out_bytes);
        if job.tangent_bytes > 0 {
            encoder.copy_buffer_to_buffer(self.tangents.get(), 0, staging, tangent_offset, job.tangent_bytes);
        }
        queue.submit([encoder.finish()]);
        Ok(Flight { slot, out_bytes: job.out_bytes, tangent_bytes: job.tangent_bytes, index })
    }

    /// Waits for a submitted chunk and hands its outputs to `take`.
    fn read(
        &self,
        device: &wgpu::Device,
        done: Flight,
        take: &mut impl FnMut(usize, &[u8], Option<&[u8]>),
    ) -> Result<()> {
        let tangent_offset = done.out_bytes.next_multiple_of(wgpu::COPY_BUFFER_ALIGNMENT);
        let buffer = self.staging[done.slot].get();
        let slice = buffer.slice(..tangent_offset + done.tangent_bytes);
        map_and_wait(device, &slice)?;
        {
            let view = slice.get_mapped_range().map_err(|e| Error::Readback(e.to_string()))?;
            let (words, tangents) = view.split_at(tangent_offset as usize);
            take(done.index, &words[..done.out_bytes as usize], (done.tangent_bytes > 0).then_some(tangents));
        }
        buffer.unmap();
        Ok(())
    }
}

/// Both passes' parameters from `options`, for `count` invocations (the embedding engine's
/// spacing passes start from them too).
pub(crate) fn base_params(options: &TessellateOptions, count: u32) -> SpacingParams {
    SpacingParams {
        nodes: GAUSS_NODES.map(|x| x as f32),
        weights: GAUSS_WEIGHTS.map(|w| w as f32),
        tension: options.tension,
        alpha: options.alpha,
        spacing: options.spacing.expect("spacing mode"),
        refine: refine_tolerance::<f32>(),
        count,
        max_panels: MAX_PANELS as u32,
        max_steps: MAX_STEPS,
        ..SpacingParams::default()
    }
}

/// The batch's window points `range` in f32, as the CPU builds them (bit for bit).
fn chunk_windows(
    (coords, offsets, ends, starts): (&[f32], &[usize], &[crate::spline::Ends], &[usize]),
    d: usize,
    range: std::ops::Range<usize>,
) -> Vec<f32> {
    let mut out = vec![0.0f32; range.len() * d];
    fill_windows(coords, d, (offsets, ends, starts), range, &mut out);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use wgpu::naga;

    #[test]
    fn the_shader_validates_and_its_params_match_rust() {
        let module = naga::front::wgsl::parse_str(SPACING_SOURCE).unwrap_or_else(|e| panic!("{e}"));
        naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::all())
            .validate(&module)
            .unwrap_or_else(|e| panic!("{}", e.emit_to_string(SPACING_SOURCE)));
        let names: Vec<_> = module.entry_points.iter().map(|e| e.name.as_str()).collect();
        assert_eq!(names, ["arc_lengths", "spacing_points"]);
        let mut layouter = naga::proc::Layouter::default();
        layouter.update(module.to_ctx()).unwrap();
        let (handle, ty) = module.types.iter().find(|(_, t)| t.name.as_deref() == Some("SpacingParams")).unwrap();
        assert_eq!(layouter[handle].size as usize, size_of::<SpacingParams>());
        let naga::TypeInner::Struct { members, .. } = &ty.inner else { panic!("a struct") };
        let offsets: Vec<u32> = members.iter().map(|m| m.offset).collect();
        let expected = [
            std::mem::offset_of!(SpacingParams, nodes),
            std::mem::offset_of!(SpacingParams, weights),
            std::mem::offset_of!(SpacingParams, tension),
            std::mem::offset_of!(SpacingParams, alpha),
            std::mem::offset_of!(SpacingParams, spacing),
            std::mem::offset_of!(SpacingParams, refine),
            std::mem::offset_of!(SpacingParams, count),
            std::mem::offset_of!(SpacingParams, groups_x),
            std::mem::offset_of!(SpacingParams, point_base),
            std::mem::offset_of!(SpacingParams, out_base),
            std::mem::offset_of!(SpacingParams, record_count),
            std::mem::offset_of!(SpacingParams, flags),
            std::mem::offset_of!(SpacingParams, zero),
            std::mem::offset_of!(SpacingParams, max_panels),
            std::mem::offset_of!(SpacingParams, max_steps),
            std::mem::offset_of!(SpacingParams, info_base),
        ];
        assert_eq!(offsets[..expected.len()], expected.map(|o| o as u32));
    }
}
