//! The benchmark's store-limit kernel: the tessellate kernel's output bytes in its layout
//! (contiguous 16-byte vectors), written with no arithmetic, in a shape of the caller's choice.
//! The bench's own (store_limit.wgsl beside it): no embedder needs it, so the library has none.

/// The kernel's WGSL (self-contained: it imports nothing of the library's shaders).
const STORE_LIMIT_SOURCE: &str = include_str!("store_limit.wgsl");

/// The pipeline for one shape: invocations per workgroup and vectors per invocation.
#[derive(Debug)]
pub struct StoreLimit {
    pipeline: wgpu::ComputePipeline,
    layout: wgpu::BindGroupLayout,
    workgroup_size: u32,
    vectors_per_invocation: u32,
}

/// A store-limit run bound to an output buffer: one dispatch per binding-sized piece, as the
/// tessellate kernel splits a large output into chunks.
#[derive(Debug)]
pub struct StoreLimitRun {
    pieces: Vec<(wgpu::BindGroup, [u32; 2])>,
    _params: wgpu::Buffer,
}

impl StoreLimit {
    /// Compiles the kernel with `workgroup_size` invocations per workgroup, each writing
    /// `vectors_per_invocation` consecutive vectors.
    pub fn new(device: &wgpu::Device, workgroup_size: u32, vectors_per_invocation: u32) -> Result<Self, String> {
        let validation = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let made = {
            let entry = |binding, ty| wgpu::BindGroupLayoutEntry {
                binding,
                visibility: wgpu::ShaderStages::COMPUTE,
                ty: wgpu::BindingType::Buffer { ty, has_dynamic_offset: false, min_binding_size: None },
                count: None,
            };
            let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("cardinal-tess store limit layout"),
                entries: &[
                    entry(0, wgpu::BufferBindingType::Uniform),
                    entry(1, wgpu::BufferBindingType::Storage { read_only: false }),
                ],
            });
            let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some("cardinal-tess store limit shader"),
                source: wgpu::ShaderSource::Wgsl(STORE_LIMIT_SOURCE.into()),
            });
            let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some("cardinal-tess store limit"),
                layout: Some(&device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                    label: Some("cardinal-tess store limit pipeline layout"),
                    bind_group_layouts: &[Some(&layout)],
                    immediate_size: 0,
                })),
                module: &module,
                entry_point: Some("store_limit"),
                compilation_options: wgpu::PipelineCompilationOptions {
                    constants: &[
                        ("WORKGROUP_SIZE", f64::from(workgroup_size)),
                        ("VECTORS_PER_INVOCATION", f64::from(vectors_per_invocation)),
                    ],
                    ..Default::default()
                },
                cache: None,
            });
            StoreLimit { pipeline, layout, workgroup_size, vectors_per_invocation }
        };
        match pollster::block_on(validation.pop()) {
            Some(e) => Err(format!("the store-limit kernel: {e}")),
            None => Ok(made),
        }
    }

    /// The dispatches writing the first `bytes` (rounded up to whole vectors) of `buffer`.
    pub fn bind(&self, device: &wgpu::Device, queue: &wgpu::Queue, buffer: &wgpu::Buffer, bytes: u64) -> StoreLimitRun {
        let limits = device.limits();
        let align = u64::from(limits.min_storage_buffer_offset_alignment).max(16);
        let max_piece = (limits.max_storage_buffer_binding_size / align * align).max(align);
        let total = bytes.div_ceil(16) * 16;
        let stride = 256u64.max(u64::from(limits.min_uniform_buffer_offset_alignment));
        let count = total.div_ceil(max_piece).max(1);
        let params = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("cardinal-tess store limit params"),
            size: count * stride,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let pieces = (0..count)
            .map(|i| {
                let start = i * max_piece;
                let size = max_piece.min(total - start).max(16);
                let vectors = size / 16;
                let invocations = vectors.div_ceil(u64::from(self.vectors_per_invocation));
                let workgroups = invocations.div_ceil(u64::from(self.workgroup_size)).max(1);
                let x = workgroups.min(65535);
                let groups = [x as u32, workgroups.div_ceil(x) as u32];
                let words = [vectors as u32, groups[0] * self.workgroup_size, 0, 0];
                queue.write_buffer(&params, i * stride, bytemuck::cast_slice(&words));
                let binding = |binding, buffer, offset, size| wgpu::BindGroupEntry {
                    binding,
                    resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                        buffer,
                        offset,
                        size: wgpu::BufferSize::new(size),
                    }),
                };
                let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("cardinal-tess store limit"),
                    layout: &self.layout,
                    entries: &[binding(0, &params, i * stride, 16), binding(1, buffer, start, size)],
                });
                (group, groups)
            })
            .collect();
        StoreLimitRun { pieces, _params: params }
    }

    /// Records `run` into `pass`.
    pub fn record(&self, pass: &mut wgpu::ComputePass<'_>, run: &StoreLimitRun) {
        pass.set_pipeline(&self.pipeline);
        for (group, [x, y]) in &run.pieces {
            pass.set_bind_group(0, group, &[]);
            pass.dispatch_workgroups(*x, *y, 1);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_kernel_validates_with_its_one_entry_point() {
        let module = wgpu::naga::front::wgsl::parse_str(STORE_LIMIT_SOURCE).expect("parses");
        wgpu::naga::valid::Validator::new(
            wgpu::naga::valid::ValidationFlags::all(),
            wgpu::naga::valid::Capabilities::all(),
        )
        .validate(&module)
        .expect("validates");
        let entries: Vec<&str> = module.entry_points.iter().map(|e| e.name.as_str()).collect();
        assert_eq!(entries, ["store_limit"]);
    }
}
