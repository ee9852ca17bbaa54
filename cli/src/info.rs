//! `cardinal-tess info`: the adapters, the one chosen and its limits.

use crate::stdout::say;
use cardinal_tess::gpu::{
    AUTO_MIN_CONTROL_POINTS, AUTO_MIN_INPUT_BYTES, AutoChoice, GpuContext, JobSize, adapter_candidates,
    create_instance, preferred_backends,
};

pub fn run() -> Result<(), String> {
    let instance = create_instance();
    let all = pollster::block_on(instance.enumerate_adapters(preferred_backends()));
    say!("backends: {:?}", preferred_backends())?;
    if let Ok(name) = std::env::var("WGPU_ADAPTER_NAME") {
        say!("WGPU_ADAPTER_NAME: {name:?}")?;
    }
    say!("adapters:")?;
    for adapter in &all {
        let info = adapter.get_info();
        say!(
            "  {} ({:?}, {:?}, driver {} {})",
            info.name,
            info.backend,
            info.device_type,
            info.driver,
            info.driver_info
        )?;
    }
    if all.is_empty() {
        say!("  (none)")?;
    }
    let Some(chosen) = adapter_candidates(&instance).into_iter().next() else {
        // The library's error says why (no driver, or WGPU_ADAPTER_NAME matches nothing) and
        // gives the install hint once; the CLI adds only what it does about it.
        let reason = GpuContext::new().err().map_or("no usable GPU adapter".to_string(), |e| e.to_string());
        return Err(format!("{reason}; tessellate --backend auto runs on the CPU"));
    };
    let info = chosen.get_info();
    let limits = chosen.limits();
    say!("chosen: {} ({:?}, {:?})", info.name, info.backend, info.device_type)?;
    match AutoChoice::for_job(JobSize::Unknown) {
        AutoChoice::Gpu(adapter) => say!(
            "auto: the GPU {} for jobs from {AUTO_MIN_CONTROL_POINTS} control points ({} KiB of input), the CPU below",
            adapter.get_info().name,
            AUTO_MIN_INPUT_BYTES >> 10
        )?,
        AutoChoice::Cpu(why) => say!("auto: the CPU ({why}; --backend gpu uses the chosen one)")?,
    }
    say!("limits:")?;
    say!("  max_storage_buffer_binding_size: {}", limits.max_storage_buffer_binding_size)?;
    say!("  max_buffer_size: {}", limits.max_buffer_size)?;
    say!("  max_compute_workgroups_per_dimension: {}", limits.max_compute_workgroups_per_dimension)?;
    say!("  max_compute_invocations_per_workgroup: {}", limits.max_compute_invocations_per_workgroup)?;
    say!("  max_compute_workgroup_size_x: {}", limits.max_compute_workgroup_size_x)?;
    say!("  min_storage_buffer_offset_alignment: {}", limits.min_storage_buffer_offset_alignment)?;
    say!("features: {:?}", chosen.features())?;
    Ok(())
}
