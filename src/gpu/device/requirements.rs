//! What [`Tessellator`](crate::gpu::Tessellator) needs of a device, for embedders to request and
//! for `Tessellator::new` to check: compute shaders with four storage buffers per stage (points,
//! records, output, tangents), two bind groups, two uniform buffers, 64-invocation workgroups,
//! and dispatches of 65535 workgroups a dimension; drawing needs indirect execution. No optional
//! feature is used.

use crate::error::{Error, Result};
use crate::gpu_types::WORKGROUP_SIZE;

/// The smallest storage binding the chunks need: one segment at 65536 samples of 4D points and
/// tangents is 1 MiB each, plus alignment.
const MIN_STORAGE_BINDING: u64 = 2 << 20;

/// The downlevel capabilities the tessellator needs: compute shaders, and indirect execution
/// for every product's `draw` and its indirect arguments.
pub const REQUIRED_DOWNLEVEL_FLAGS: wgpu::DownlevelFlags =
    wgpu::DownlevelFlags::COMPUTE_SHADERS.union(wgpu::DownlevelFlags::INDIRECT_EXECUTION);

/// The limits the tessellator needs, on top of WebGL2's (`wgpu::Limits::downlevel_webgl2_defaults`,
/// which has no compute): request these, or any limits at least as high (`downlevel_defaults`
/// and `defaults` both are).
pub fn required_limits() -> wgpu::Limits {
    wgpu::Limits {
        max_bind_groups: 2,
        max_storage_buffers_per_shader_stage: 4,
        max_uniform_buffers_per_shader_stage: 2,
        max_storage_buffer_binding_size: MIN_STORAGE_BINDING,
        max_compute_workgroup_size_x: WORKGROUP_SIZE,
        max_compute_workgroup_size_y: 1,
        max_compute_workgroup_size_z: 1,
        max_compute_invocations_per_workgroup: WORKGROUP_SIZE,
        max_compute_workgroups_per_dimension: 65535,
        ..wgpu::Limits::downlevel_webgl2_defaults()
    }
}

/// Checks the limits `device` was created with against [`required_limits`], naming the first
/// that falls short.
pub fn check_limits(limits: &wgpu::Limits) -> Result<()> {
    let needed = required_limits();
    // (name, needed, available) of every limit the tessellator depends on.
    macro_rules! pairs {
        ($($field:ident),*) => {
            [$((stringify!($field), u64::from(needed.$field), u64::from(limits.$field))),*]
        };
    }
    let pairs = pairs!(
        max_bind_groups,
        max_storage_buffers_per_shader_stage,
        max_uniform_buffers_per_shader_stage,
        max_storage_buffer_binding_size,
        max_compute_workgroup_size_x,
        max_compute_workgroup_size_y,
        max_compute_workgroup_size_z,
        max_compute_invocations_per_workgroup,
        max_compute_workgroups_per_dimension
    );
    match pairs.into_iter().find(|&(_, needed, available)| available < needed) {
        Some((limit, needed, available)) => Err(Error::DeviceTooLimited { limit, needed, available }),
        None => Ok(()),
    }
}

/// Checks an adapter before a device is made from it: its downlevel capabilities
/// ([`REQUIRED_DOWNLEVEL_FLAGS`]) and its limits.
pub fn check_adapter(adapter: &wgpu::Adapter) -> Result<()> {
    let missing = REQUIRED_DOWNLEVEL_FLAGS - adapter.get_downlevel_capabilities().flags;
    if !missing.is_empty() {
        return Err(Error::MissingDownlevelFlags(missing));
    }
    check_limits(&adapter.limits())
}
