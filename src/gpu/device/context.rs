//! Choosing an adapter (Vulkan first, then GL; WGPU_BACKEND and WGPU_ADAPTER_NAME honoured) and
//! making a device whose errors come back as values instead of panics.

use std::sync::{Arc, Mutex};

use crate::error::{Error, Result};
use crate::gpu::device::errors::from_wgpu;

/// Backends to try: `WGPU_BACKEND` (e.g. `vulkan`, `gl`) when set, else Vulkan and GL.
pub fn preferred_backends() -> wgpu::Backends {
    wgpu::Backends::from_env().unwrap_or(wgpu::Backends::VULKAN | wgpu::Backends::GL)
}

/// An instance over [`preferred_backends`], without a display.
///
/// Unless `NODEVICE_SELECT` is set already, this sets it to 1 for the process first (once):
/// Mesa's device-select Vulkan layer otherwise prints "error: XDG_RUNTIME_DIR is invalid or not
/// set" on stderr (it looks for a Wayland compositor) and picks nothing this crate uses, as it
/// ranks adapters itself. An embedder that makes its own instance can do the same at start-up,
/// before other threads run (or set `VK_LOADER_LAYERS_DISABLE=*device_select*`).
pub fn create_instance() -> wgpu::Instance {
    quiet_device_select();
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
    desc.backends = preferred_backends();
    wgpu::Instance::new(desc)
}

/// Turns Mesa's device-select layer off for this process, once, unless the user chose.
fn quiet_device_select() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        if std::env::var_os("NODEVICE_SELECT").is_none() {
            // SAFETY: environment writes race reads on other threads; this one happens once,
            // before the Vulkan loader (the reader that matters) starts, and adds a variable
            // that nothing else in a process using this crate is expected to write.
            unsafe { std::env::set_var("NODEVICE_SELECT", "1") };
        }
    });
}

/// Rank of an adapter: Vulkan before GL, then real GPUs before software ones.
fn preference(info: &wgpu::AdapterInfo) -> (u8, u8) {
    let backend = match info.backend {
        wgpu::Backend::Vulkan => 0,
        wgpu::Backend::Gl => 1,
        _ => 2,
    };
    let device = match info.device_type {
        wgpu::DeviceType::DiscreteGpu => 0,
        wgpu::DeviceType::IntegratedGpu => 1,
        wgpu::DeviceType::VirtualGpu => 2,
        wgpu::DeviceType::Cpu => 3,
        wgpu::DeviceType::Other => 4,
    };
    (backend, device)
}

/// Every adapter of `instance`, best first, that can run compute shaders and that matches
/// `WGPU_ADAPTER_NAME` (a case-insensitive substring) when it is set.
pub fn adapter_candidates(instance: &wgpu::Instance) -> Vec<wgpu::Adapter> {
    let wanted = std::env::var("WGPU_ADAPTER_NAME").ok().map(|n| n.to_lowercase());
    let mut adapters: Vec<wgpu::Adapter> = pollster::block_on(instance.enumerate_adapters(preferred_backends()))
        .into_iter()
        .filter(|a| a.get_downlevel_capabilities().flags.contains(wgpu::DownlevelFlags::COMPUTE_SHADERS))
        .filter(|a| wanted.as_ref().is_none_or(|w| a.get_info().name.to_lowercase().contains(w)))
        .collect();
    adapters.sort_by_key(|a| preference(&a.get_info()));
    adapters
}

/// An adapter, its device and queue, with errors and device loss captured instead of panicking.
///
/// Cloning is cheap and shares the device. Embedders who own a device use
/// [`GpuContext::from_device`].
#[derive(Clone, Debug)]
pub struct GpuContext {
    info: wgpu::AdapterInfo,
    device: wgpu::Device,
    queue: wgpu::Queue,
    faults: Arc<Faults>,
}

/// What the device's callbacks reported: its loss (for good) and the latest uncaptured error.
#[derive(Debug, Default)]
struct Faults {
    lost: Mutex<Option<String>>,
    uncaptured: Mutex<Option<Error>>,
}

impl GpuContext {
    /// Picks the best adapter (see [`adapter_candidates`]) and creates a device on it.
    pub fn new() -> Result<Self> {
        let instance = create_instance();
        let adapter = adapter_candidates(&instance).into_iter().next().ok_or_else(no_adapter_reason)?;
        Self::from_adapter(&adapter)
    }

    /// Creates a device on `adapter` with the adapter's own limits, and installs callbacks that
    /// record device loss and uncaptured errors (reported by the next call) instead of panicking.
    pub fn from_adapter(adapter: &wgpu::Adapter) -> Result<Self> {
        let desc = wgpu::DeviceDescriptor {
            label: Some("cardinal-tess device"),
            required_limits: adapter.limits(),
            // Timestamps for the benchmark; mappable storage to skip a staging copy on readback.
            required_features: adapter.features()
                & (wgpu::Features::TIMESTAMP_QUERY | wgpu::Features::MAPPABLE_PRIMARY_BUFFERS),
            ..Default::default()
        };
        let (device, queue) =
            pollster::block_on(adapter.request_device(&desc)).map_err(|e| Error::RequestDevice(e.to_string()))?;
        let context = Self::from_device(adapter.get_info(), device, queue);
        let faults = context.faults.clone();
        context.device.set_device_lost_callback(move |reason, message| {
            if let Ok(mut lost) = faults.lost.lock() {
                *lost = Some(format!("{reason:?}: {message}"));
            }
        });
        let faults = context.faults.clone();
        context.device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            if let Ok(mut slot) = faults.uncaptured.lock() {
                *slot = Some(from_wgpu(e));
            }
        }));
        Ok(context)
    }

    /// Wraps a device the caller made. Its callbacks stay the caller's: errors are still caught
    /// by error scopes around this crate's work, but loss shows only as failed calls.
    pub fn from_device(info: wgpu::AdapterInfo, device: wgpu::Device, queue: wgpu::Queue) -> Self {
        GpuContext { info, device, queue, faults: Arc::default() }
    }

    /// The adapter the device runs on.
    pub fn adapter_info(&self) -> &wgpu::AdapterInfo {
        &self.info
    }
    /// The device.
    pub fn device(&self) -> &wgpu::Device {
        &self.device
    }
    /// The queue.
    pub fn queue(&self) -> &wgpu::Queue {
        &self.queue
    }

    /// `Err(DeviceLost)` once the device is lost; else the uncaptured error seen since the last
    /// check, if any.
    pub fn check(&self) -> Result<()> {
        if let Some(reason) = self.faults.lost.lock().ok().and_then(|lost| lost.clone()) {
            return Err(Error::DeviceLost(reason));
        }
        match self.faults.uncaptured.lock().ok().and_then(|mut slot| slot.take()) {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }
}

/// Why no adapter was found, with the fix.
pub(crate) fn no_adapter_reason() -> Error {
    let name = std::env::var("WGPU_ADAPTER_NAME").ok();
    let backends = preferred_backends();
    if !backends.intersects(wgpu::Backends::VULKAN | wgpu::Backends::GL) {
        let value = std::env::var("WGPU_BACKEND").unwrap_or_default();
        return Error::NoAdapter(format!(
            "WGPU_BACKEND={value:?} names no backend this build runs: use vulkan, gl, or both (vulkan,gl)"
        ));
    }
    Error::NoAdapter(match name {
        Some(n) => format!("no adapter on backends {backends:?} matches WGPU_ADAPTER_NAME={n:?}"),
        None => format!(
            "no Vulkan or GL adapter with compute shaders on backends {backends:?} \
             (for a software Vulkan driver: apt-get install mesa-vulkan-drivers)"
        ),
    })
}

/// Makes the [`PRIMITIVE_RESTART`](crate::gpu::PRIMITIVE_RESTART) index end a line strip on a
/// GL device, as it already does on Vulkan.
///
/// wgpu's GL backend (wgpu-hal 30 `src/gles`) never enables primitive restart (its Vulkan backend
/// sets `primitive_restart_enable` from `strip_index_format`), and in a GL context restart is off
/// by default. wgpu makes a desktop GL context whenever EGL offers one (Mesa's llvmpipe does), so
/// the restart index was drawn as a vertex: out of bounds, read as (0, 0), spokes from every curve
/// end to the origin. The capability belongs to the context and wgpu never turns it off, so once
/// per device is enough. Other backends: nothing to do. A desktop GL below 4.3 without
/// `GL_ARB_ES3_compatibility` has no fixed-index restart; strips stay joined there.
pub(crate) fn enable_strip_restart(device: &wgpu::Device) {
    #[cfg(not(target_family = "wasm"))]
    {
        use glow::HasContext;
        // SAFETY: only reads the hal device and sets one GL capability that wgpu never touches;
        // no wgpu resource is used or destroyed.
        let Some(hal) = (unsafe { device.as_hal::<wgpu::hal::api::Gles>() }) else { return };
        let gl = hal.context().lock();
        let version = gl.version();
        // Fixed-index restart (u32::MAX for Uint32) is core in GL ES 3.0 and GL 4.3.
        if version.is_embedded
            || (version.major, version.minor) >= (4, 3)
            || gl.supported_extensions().contains("GL_ARB_ES3_compatibility")
        {
            // SAFETY: a valid capability on these versions, with the context current (the lock).
            unsafe { gl.enable(glow::PRIMITIVE_RESTART_FIXED_INDEX) };
        }
    }
    #[cfg(target_family = "wasm")]
    let _ = device; // WebGL 2 always restarts strips at the fixed index.
}
