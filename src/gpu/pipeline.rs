//! The compute pipelines, compiled once per device.

use crate::error::Result;
use crate::gpu::errors::scoped;
use crate::spline::Dims;

/// The WGSL the pipelines are built from: shared helpers, then the entry point.
pub const SHADER_SOURCE: &str =
    concat!(include_str!("../../shaders/cardinal.wgsl"), "\n", include_str!("../../shaders/tessellate.wgsl"));

/// The bind group layout and one `tessellate` pipeline per dimension.
#[derive(Debug)]
pub struct TessellatePipelines {
    bind_group_layout: wgpu::BindGroupLayout,
    by_dims: [wgpu::ComputePipeline; 3],
}

impl TessellatePipelines {
    /// Compiles the shader and pipelines on `device`; shader or pipeline errors come back as errors.
    pub fn new(device: &wgpu::Device) -> Result<Self> {
        scoped(device, || {
            let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some("cardinal-tess tessellate shader"),
                source: wgpu::ShaderSource::Wgsl(SHADER_SOURCE.into()),
            });
            let storage = |binding, read_only| wgpu::BindGroupLayoutEntry {
                binding,
                visibility: wgpu::ShaderStages::COMPUTE,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Storage { read_only },
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            };
            let bind_group_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("cardinal-tess tessellate bind group layout"),
                entries: &[
                    wgpu::BindGroupLayoutEntry {
                        binding: 0,
                        visibility: wgpu::ShaderStages::COMPUTE,
                        ty: wgpu::BindingType::Buffer {
                            ty: wgpu::BufferBindingType::Uniform,
                            has_dynamic_offset: false,
                            min_binding_size: None,
                        },
                        count: None,
                    },
                    storage(1, true),
                    storage(2, true),
                    storage(3, false),
                ],
            });
            let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("cardinal-tess tessellate pipeline layout"),
                bind_group_layouts: &[Some(&bind_group_layout)],
                immediate_size: 0,
            });
            let pipeline = |dims: Dims| {
                device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                    label: Some(&format!("cardinal-tess tessellate {}D", dims.count())),
                    layout: Some(&layout),
                    module: &module,
                    entry_point: Some("tessellate"),
                    compilation_options: wgpu::PipelineCompilationOptions {
                        constants: &[("DIMS", dims.count() as f64)],
                        ..Default::default()
                    },
                    cache: None,
                })
            };
            let by_dims = [pipeline(Dims::D2), pipeline(Dims::D3), pipeline(Dims::D4)];
            Ok(TessellatePipelines { bind_group_layout, by_dims })
        })
    }

    /// The layout of the bind group every pipeline takes.
    pub fn bind_group_layout(&self) -> &wgpu::BindGroupLayout {
        &self.bind_group_layout
    }

    /// The pipeline for `dims`-component points.
    pub fn pipeline(&self, dims: Dims) -> &wgpu::ComputePipeline {
        &self.by_dims[dims.count() - 2]
    }
}
