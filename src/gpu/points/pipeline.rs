//! The compute pipelines and their bind group layouts, compiled once per device.

use crate::error::Result;
use crate::gpu::device::errors::{Probe, scoped};
pub use crate::shaders::{DRAW_ARGS_SOURCE, SCALAR_STORES_SHADER_SOURCE, SHADER_SOURCE};
use crate::spline::Dims;

/// How a chunk's kernel stores its output: 16-byte vectors (the fast path) or f32s.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stores {
    /// Whole 16-byte vectors: the output binding covers every vector the points touch.
    Vectors,
    /// One f32 at a time: the buffer ends inside the last vector.
    Scalars,
}

/// Bind group layouts and pipelines: `tessellate` per dimension and store width, and
/// `write_draw_args`.
#[derive(Debug)]
pub struct TessellatePipelines {
    /// Group 0 of `tessellate`: params, window points, the chunk's segment records.
    pub inputs_layout: wgpu::BindGroupLayout,
    /// Group 1 of `tessellate`: the output positions, where the chunk goes in them, the tangents.
    pub output_layout: wgpu::BindGroupLayout,
    /// Group 0 of `write_draw_args`: counts and the indirect buffer.
    pub draw_args_layout: wgpu::BindGroupLayout,
    /// Per [`Stores`] (vectors, scalars), per kernel (whole blocks, point by point), per
    /// dimension (2, 3, 4).
    by_dims: [[[wgpu::ComputePipeline; 3]; 2]; 2],
    draw_args: wgpu::ComputePipeline,
    /// Bound as the tangents output when a batch asks for none (the shader never writes it).
    pub no_tangents: wgpu::Buffer,
}

pub(crate) fn entry(binding: u32, ty: wgpu::BufferBindingType) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer { ty, has_dynamic_offset: false, min_binding_size: None },
        count: None,
    }
}

pub(crate) const UNIFORM: wgpu::BufferBindingType = wgpu::BufferBindingType::Uniform;
pub(crate) const READ: wgpu::BufferBindingType = wgpu::BufferBindingType::Storage { read_only: true };
pub(crate) const READ_WRITE: wgpu::BufferBindingType = wgpu::BufferBindingType::Storage { read_only: false };

impl TessellatePipelines {
    /// Compiles the shaders and pipelines on `device`; their errors come back as errors.
    pub fn new(device: &wgpu::Device) -> Result<Self> {
        scoped(device, Probe::Always, || {
            let layout = |label, entries: &[wgpu::BindGroupLayoutEntry]| {
                device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: Some(label), entries })
            };
            let inputs_layout =
                layout("cardinal-tess inputs bind group layout", &[entry(0, UNIFORM), entry(1, READ), entry(2, READ)]);
            let output_layout = layout(
                "cardinal-tess output bind group layout",
                &[entry(0, READ_WRITE), entry(1, UNIFORM), entry(2, READ_WRITE)],
            );
            let draw_args_layout =
                layout("cardinal-tess draw args bind group layout", &[entry(0, UNIFORM), entry(1, READ_WRITE)]);

            let module = |label, source: &'static str| {
                device.create_shader_module(wgpu::ShaderModuleDescriptor {
                    label: Some(label),
                    source: wgpu::ShaderSource::Wgsl(source.into()),
                })
            };
            let pipeline_layout = |label, groups: &[Option<&wgpu::BindGroupLayout>]| {
                device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                    label: Some(label),
                    bind_group_layouts: groups,
                    immediate_size: 0,
                })
            };
            let vector_module = module("cardinal-tess tessellate shader", SHADER_SOURCE);
            let scalar_module = module("cardinal-tess tessellate shader, f32 stores", SCALAR_STORES_SHADER_SOURCE);
            let tessellate_layout =
                pipeline_layout("cardinal-tess tessellate layout", &[Some(&inputs_layout), Some(&output_layout)]);
            let pipeline = |module: &wgpu::ShaderModule, whole: bool, dims: Dims| {
                device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                    label: Some(&format!("cardinal-tess tessellate {}D", dims.count())),
                    layout: Some(&tessellate_layout),
                    module,
                    entry_point: Some("tessellate"),
                    compilation_options: wgpu::PipelineCompilationOptions {
                        constants: &[("DIMS", dims.count() as f64), ("WHOLE_BLOCKS", f64::from(u8::from(whole)))],
                        ..Default::default()
                    },
                    cache: None,
                })
            };
            let by_dims = [&vector_module, &scalar_module].map(|module| {
                [true, false].map(|whole| [Dims::D2, Dims::D3, Dims::D4].map(|dims| pipeline(module, whole, dims)))
            });
            let draw_args = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some("cardinal-tess write_draw_args"),
                layout: Some(&pipeline_layout("cardinal-tess draw args layout", &[Some(&draw_args_layout)])),
                module: &module("cardinal-tess draw args shader", DRAW_ARGS_SOURCE),
                entry_point: Some("write_draw_args"),
                compilation_options: Default::default(),
                cache: None,
            });
            let no_tangents = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("cardinal-tess no tangents"),
                size: 16,
                usage: wgpu::BufferUsages::STORAGE,
                mapped_at_creation: false,
            });
            Ok(TessellatePipelines { inputs_layout, output_layout, draw_args_layout, by_dims, draw_args, no_tangents })
        })
    }

    /// The `tessellate` pipeline for `dims`-component points stored as `stores` says, for whole
    /// blocks or point by point.
    pub fn tessellate(&self, dims: Dims, stores: Stores, whole: bool) -> &wgpu::ComputePipeline {
        &self.by_dims[usize::from(stores == Stores::Scalars)][usize::from(!whole)][dims.count() - 2]
    }

    /// The `write_draw_args` pipeline.
    pub fn draw_args(&self) -> &wgpu::ComputePipeline {
        &self.draw_args
    }
}

/// A WGSL shader module.
pub(crate) fn wgsl_module(device: &wgpu::Device, label: &str, source: &'static str) -> wgpu::ShaderModule {
    device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    })
}

/// A pipeline layout of `groups`, no immediates.
pub(crate) fn pipeline_layout(
    device: &wgpu::Device,
    label: &str,
    groups: &[Option<&wgpu::BindGroupLayout>],
) -> wgpu::PipelineLayout {
    device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(label),
        bind_group_layouts: groups,
        immediate_size: 0,
    })
}

/// The compute pipeline of `entry_point` in `module` with override `constants`.
pub(crate) fn compute_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    module: &wgpu::ShaderModule,
    entry_point: &str,
    constants: &[(&str, f64)],
) -> wgpu::ComputePipeline {
    device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some(&format!("cardinal-tess {entry_point}")),
        layout: Some(layout),
        module,
        entry_point: Some(entry_point),
        compilation_options: wgpu::PipelineCompilationOptions { constants, ..Default::default() },
        cache: None,
    })
}

/// A bind group over whole or partial buffers, `(buffer, offset, size)` per binding in order.
pub fn bind_group(
    device: &wgpu::Device,
    label: &str,
    layout: &wgpu::BindGroupLayout,
    buffers: &[(&wgpu::Buffer, u64, u64)],
) -> wgpu::BindGroup {
    let numbered: Vec<_> =
        buffers.iter().enumerate().map(|(i, &(b, offset, size))| (i as u32, b, offset, size)).collect();
    bind_group_at(device, label, layout, &numbered)
}

/// A bind group over `(binding, buffer, offset, size)`s: bindings numbered as the layout's.
pub(crate) fn bind_group_at(
    device: &wgpu::Device,
    label: &str,
    layout: &wgpu::BindGroupLayout,
    buffers: &[(u32, &wgpu::Buffer, u64, u64)],
) -> wgpu::BindGroup {
    let entries: Vec<wgpu::BindGroupEntry> = buffers
        .iter()
        .map(|&(binding, buffer, offset, size)| wgpu::BindGroupEntry {
            binding,
            resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                buffer,
                offset,
                size: wgpu::BufferSize::new(size),
            }),
        })
        .collect();
    device.create_bind_group(&wgpu::BindGroupDescriptor { label: Some(label), layout, entries: &entries })
}

/// A compute bind group layout of `entries`.
/// A draw pipeline's one uniform (its view), at group 0 binding 0 of the vertex and fragment
/// stages: the layout, a buffer of `size` bytes (written by the queue) and its bind group,
/// labelled `cardinal-tess {what} ...`.
pub(crate) fn view_uniform(
    device: &wgpu::Device,
    what: &str,
    size: u64,
) -> (wgpu::BindGroupLayout, wgpu::Buffer, wgpu::BindGroup) {
    let entry = wgpu::BindGroupLayoutEntry { visibility: wgpu::ShaderStages::VERTEX_FRAGMENT, ..entry(0, UNIFORM) };
    let layout = bind_group_layout(device, &format!("cardinal-tess {what} bind group layout"), &[entry]);
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(&format!("cardinal-tess {what} view")),
        size,
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(&format!("cardinal-tess {what} bind group")),
        layout: &layout,
        entries: &[wgpu::BindGroupEntry { binding: 0, resource: buffer.as_entire_binding() }],
    });
    (layout, buffer, bind_group)
}

pub(crate) fn bind_group_layout(
    device: &wgpu::Device,
    label: &str,
    entries: &[wgpu::BindGroupLayoutEntry],
) -> wgpu::BindGroupLayout {
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: Some(label), entries })
}
